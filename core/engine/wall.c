/* SPDX-License-Identifier: MIT
 * Walls and their motion laws. Walls use the particle contact law with infinite mass and
 * radius (S12 Appendix): the contact point Q is the closest point of the wall's surface to the
 * particle centre, the normal points from the centre towards Q, the lever is |Q - x| and the
 * reduced mass is the particle's. The wall's velocity enters the relative velocity. The
 * closest points themselves (plane, cylinder, and the bowl: spherical cap, rim circle and the
 * cylinder above the rim) are computed in contact_law.h (dem_law_wall_distance), the one copy
 * the kernels and the diagnostics share.
 *
 * Motion (S12 Appendix; M14 sec. 2.2): offset(t) = A(t) sin(omega t + phase) d, with
 * A(t) = A min(1, t / (N T)) for an amplitude ramp over N cycles of period T = 2 pi / omega, and
 * velocity = [A'(t) sin(omega t + phase) + A(t) omega cos(omega t + phase)] d.
 */
#include <math.h>

#include "dem_internal.h"

void dem_motion_eval(const struct dem_motion *m, double t, double offset[3], double velocity[3])
{
    double s = 0, ds = 0;
    if (m->kind == DEM_MOTION_SINE) {
        double a = m->amplitude, da = 0;
        if (m->ramp_cycles > 0) {
            double t_ramp = m->ramp_cycles * 2.0 * M_PI / m->omega;
            if (t < t_ramp) {
                a = m->amplitude * (t > 0 ? t / t_ramp : 0);
                da = t > 0 ? m->amplitude / t_ramp : 0;
            }
        }
        double ph = m->omega * t + m->phase;
        s = a * sin(ph);
        ds = da * sin(ph) + a * m->omega * cos(ph);
    }
    for (int k = 0; k < 3; k++) {
        offset[k] = s * m->direction[k];
        velocity[k] = ds * m->direction[k];
    }
}

static int is_unit(const double v[3])
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return fabs(n - 1.0) < 1e-9;
}

enum dem_status dem_wall_validate(const struct dem_wall *wl, size_t index, size_t n_materials,
                                  struct dem_error *err)
{
    if (wl->kind != DEM_WALL_PLANE && wl->kind != DEM_WALL_CYLINDER && wl->kind != DEM_WALL_BOWL)
        return dem_set_error(err, DEM_ERR_INVALID, "walls[%zu]: unknown kind %d", index,
                             (int)wl->kind);
    if (!is_unit(wl->normal))
        return dem_set_error(err, DEM_ERR_INVALID,
                             "walls[%zu]: normal/axis must be a unit vector, got (%g, %g, %g)",
                             index, wl->normal[0], wl->normal[1], wl->normal[2]);
    if (wl->kind != DEM_WALL_PLANE && !(wl->radius > 0))
        return dem_set_error(err, DEM_ERR_INVALID, "walls[%zu]: radius must be > 0, got %g",
                             index, wl->radius);
    if (wl->kind == DEM_WALL_BOWL && !(wl->cap > -wl->radius))
        return dem_set_error(err, DEM_ERR_INVALID,
                             "walls[%zu]: bowl rim height cap must be > -radius (%g), got %g",
                             index, -wl->radius, wl->cap);
    if (wl->material < 0 || (size_t)wl->material >= n_materials)
        return dem_set_error(err, DEM_ERR_INVALID,
                             "walls[%zu]: material %d does not exist (%zu defined)", index,
                             wl->material, n_materials);
    const struct dem_motion *m = &wl->motion;
    if (m->kind == DEM_MOTION_SINE) {
        if (!(m->amplitude >= 0) || !(m->omega > 0) || !isfinite(m->phase) ||
            !(m->ramp_cycles >= 0) || !is_unit(m->direction))
            return dem_set_error(err, DEM_ERR_INVALID,
                                 "walls[%zu]: sinusoidal motion needs amplitude >= 0, omega > 0, "
                                 "ramp_cycles >= 0 and a unit direction (got A = %g, omega = %g, "
                                 "ramp = %g)",
                                 index, m->amplitude, m->omega, m->ramp_cycles);
    } else if (m->kind != DEM_MOTION_STATIC) {
        return dem_set_error(err, DEM_ERR_INVALID, "walls[%zu]: unknown motion kind %d", index,
                             (int)m->kind);
    }
    return DEM_OK;
}
