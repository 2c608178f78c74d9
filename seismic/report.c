/* SPDX-License-Identifier: MIT
 * seismic: every number of one body's asteroid report, and the verdict computed from them.
 *
 * For a body (R, a_g = GM/R², v_esc = sqrt(2GM/R)) and a disruption-threshold set, each impact
 * speed v_imp of the set gives the disruption-level seismic speed
 *   v_s = sqrt(2 η Q*_D(R, ρ))                                     (M14 §3.5 eqs. 7-8)
 * which is compared with the Brazil-nut conditions (M14 eqs. 2-3)
 *   v ≳ sqrt(d_s a_g)  for each grain size,   v ≳ sqrt(A a_g) (so A ≲ v²/a_g),   v < v_esc.
 * Impacts below the disruption level give any smaller v_s, so the BNE window for grain size d_s
 * is open when sqrt(d_s a_g) < min(v_s, v_esc). Rise times are depth / rise speed (M14's
 * estimates, and any rise law the caller supplies). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "seismic_internal.h"

/* Radius [cm] above which the verdict flags Q*_D as an extrapolation (100 km: a judgment, the
 * fits' own upper limits are not in the data tables). */
#define SEISMIC_QSTAR_FLAG_RADIUS 1e7

void seismic_report_options_init(struct seismic_report_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->eta = 1e-4; /* M14 §3.5 after Richardson et al. 2005 */
    opt->n_grains = 3;
    opt->grains[0] = 1.0;
    opt->grains[1] = 10.0;
    opt->grains[2] = 100.0;
}

SEISMIC_PRINTF(3, 4)
static void append(char *buf, size_t len, const char *fmt, ...)
{
    size_t used = strlen(buf);
    if (used + 1 >= len)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + used, len - used, fmt, ap);
    va_end(ap);
}

static enum seismic_status add_rise(struct seismic_report *rep, double depth, double speed,
                                    double quoted, const char *quoted_text, const char *label,
                                    struct dem_error *err)
{
    if (rep->n_rise == SEISMIC_MAX_RISE)
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "too many rise-time estimates (at most %d depths x speeds)",
                            SEISMIC_MAX_RISE);
    struct seismic_report_rise *r = &rep->rise[rep->n_rise];
    memset(r, 0, sizeof *r);
    enum seismic_status st = seismic_rise_time(depth, speed, &r->time, err);
    if (st != SEISMIC_OK)
        return st;
    r->depth = depth;
    r->speed = speed;
    r->quoted = quoted;
    seismic_copy(r->quoted_text, sizeof r->quoted_text, quoted_text);
    seismic_copy(r->label, sizeof r->label, label);
    rep->n_rise++;
    return SEISMIC_OK;
}

static enum seismic_status compute_rise(const struct seismic_report_options *opt,
                                        const struct seismic_rise_cases *cases,
                                        struct seismic_report *rep, struct dem_error *err)
{
    enum seismic_status st;
    double depths[SEISMIC_MAX_RISE];
    size_t n_depths = 0;
    if (cases)
        for (size_t i = 0; i < cases->n_cases; i++) {
            const struct seismic_rise_case *c = &cases->cases[i];
            if (!seismic_streq_ci(c->body, rep->body.key))
                continue;
            char label[SEISMIC_TEXT_LEN];
            seismic_format(label, sizeof label, "M14 estimate (quoted %s; %s)", c->quoted_text,
                     c->source);
            if ((st = add_rise(rep, c->depth, c->speed, c->quoted, c->quoted_text, label, err)))
                return st;
            size_t k;
            for (k = 0; k < n_depths && depths[k] != c->depth; k++)
                ;
            if (k == n_depths && n_depths < SEISMIC_MAX_RISE)
                depths[n_depths++] = c->depth;
        }
    if (opt->n_depths) {
        n_depths = opt->n_depths;
        memcpy(depths, opt->depths, n_depths * sizeof depths[0]);
    } else if (n_depths == 0) {
        depths[n_depths++] = 1e4; /* 100 m, M14's Itokawa depth */
    }
    for (size_t l = 0; l < opt->n_laws; l++) {
        const struct seismic_rise_law *law = &opt->laws[l];
        size_t n_osc = law->kind == SEISMIC_RISE_FRACTION ? rep->n_impacts : 1;
        for (size_t i = 0; i < n_osc; i++) {
            double v_osc = law->kind == SEISMIC_RISE_FRACTION ? rep->impacts[i].v_s : 0.0;
            double speed;
            if ((st = seismic_rise_speed(law, rep->gravity, v_osc, &speed, err)))
                return st;
            char label[SEISMIC_TEXT_LEN];
            switch (law->kind) {
            case SEISMIC_RISE_GIVEN:
                seismic_format(label, sizeof label, "given rise speed");
                break;
            case SEISMIC_RISE_FRACTION:
                seismic_format(label, sizeof label, "%g x v_s of a disruption-level impact at %g km/s",
                         law->fraction, rep->impacts[i].v_imp / 1e5);
                break;
            case SEISMIC_RISE_POWER:
                seismic_format(label, sizeof label, "rise law %g * a_g^%g (a_g in cm/s^2)",
                         law->coeff, law->exponent);
                break;
            }
            for (size_t d = 0; d < n_depths; d++)
                if ((st = add_rise(rep, depths[d], speed, 0.0, "", label, err)))
                    return st;
        }
    }
    if (rep->n_rise == 0) {
        /* Nothing known for this body and no law given: reference speeds spanning M14's
         * estimates (0.1 to 100 cm/s), labelled as such. */
        static const double ref[] = {0.1, 1.0, 10.0, 100.0};
        for (size_t k = 0; k < sizeof ref / sizeof ref[0]; k++)
            for (size_t d = 0; d < n_depths; d++)
                if ((st = add_rise(rep, depths[d], ref[k], 0.0, "",
                                   "reference speed (M14's estimates span 0.1 to 100 cm/s)",
                                   err)))
                    return st;
    }
    return SEISMIC_OK;
}

static void write_verdict(struct seismic_report *rep)
{
    char *v = rep->verdict;
    size_t len = sizeof rep->verdict;
    char s1[32], s2[32], s3[32];
    v[0] = '\0';

    seismic_format_speed(rep->escape_speed, s1, sizeof s1);
    append(v, len, "On %s (a_g = %.3g cm/s^2, v_esc = %s), ", rep->body.name, rep->gravity, s1);
    append(v, len, "disruption-level impacts shake the surface at v_s =");
    for (size_t i = 0; i < rep->n_impacts; i++) {
        seismic_format_speed(rep->impacts[i].v_s, s1, sizeof s1);
        append(v, len, "%s %s (%g km/s)",
               i == 0 ? "" : (i + 1 == rep->n_impacts ? " and" : ","), s1,
               rep->impacts[i].v_imp / 1e5);
    }
    append(v, len, " (set %s, %s%s%s%s; eta = %g). ", rep->set.name, rep->set_status,
           rep->set.stands_in_for[0] ? ", standing in for " : "", rep->set.stands_in_for,
           rep->standin_status[0] ? (strcmp(rep->standin_status, "CONFIRMED") ? " whose constants are "
                                                                             "not confirmed"
                                                                           : "")
                                  : "",
           rep->eta);

    /* Grain-size condition, one clause per d_s. */
    size_t n_open = 0;
    for (size_t g = 0; g < rep->n_grains; g++) {
        double lo = INFINITY, hi = 0;
        size_t n_above = 0, n_open_here = 0;
        for (size_t i = 0; i < rep->n_impacts; i++) {
            double m = rep->impacts[i].margin_grain[g];
            lo = m < lo ? m : lo;
            hi = m > hi ? m : hi;
            n_above += m > 1.0;
            double top = rep->impacts[i].v_s < rep->escape_speed ? rep->impacts[i].v_s
                                                                 : rep->escape_speed;
            n_open_here += top > rep->vc_grain[g];
        }
        n_open += n_open_here > 0;
        seismic_format_length(rep->grains[g], s1, sizeof s1);
        seismic_format_speed(rep->vc_grain[g], s2, sizeof s2);
        char range[64];
        if (rep->n_impacts > 1 && lo != hi)
            snprintf(range, sizeof range, "%.3g to %.3g", lo, hi);
        else
            snprintf(range, sizeof range, "%.3g", lo);
        append(v, len, "%s", g == 0 ? "" : "; ");
        if (n_above == rep->n_impacts)
            append(v, len, "%s d_s = %s (sqrt(d_s a_g) = %s) by a factor of %s",
                   g == 0 ? "This shaking exceeds the grain-size threshold for" : "for", s1, s2, range);
        else if (n_above == 0)
            append(v, len, "%s d_s = %s it falls short of sqrt(d_s a_g) = %s (v_s is %s times it)",
                   g == 0 ? "For" : "for", s1, s2, range);
        else
            append(v, len,
                   "%s d_s = %s (sqrt(d_s a_g) = %s) only the faster impacts exceed it (v_s is "
                   "%s times it)",
                   g == 0 ? "For" : "for", s1, s2, range);
    }
    append(v, len, ". ");

    /* Amplitude condition. */
    append(v, len, "The amplitude condition sqrt(A a_g) < v holds for amplitudes up to ");
    for (size_t i = 0; i < rep->n_impacts; i++) {
        seismic_format_length(rep->impacts[i].amplitude_max, s1, sizeof s1);
        append(v, len, "%s%s (%g km/s)", i ? ", " : "", s1, rep->impacts[i].v_imp / 1e5);
    }
    seismic_format_length(rep->amplitude_max, s3, sizeof s3);
    append(v, len, ", and escape limits any amplitude to A_max = v_esc^2/a_g = %s. ", s3);

    /* Escape. */
    for (size_t i = 0; i < rep->n_impacts; i++) {
        const struct seismic_report_impact *im = &rep->impacts[i];
        double r = im->escape_ratio;
        if (r < 1.0)
            append(v, len, "At %g km/s v_s stays below the escape speed (%.0f%% of it). ",
                   im->v_imp / 1e5, 100.0 * r);
        else
            append(v, len,
                   "At %g km/s v_s exceeds the escape speed by %.0f%%: shaking at that level "
                   "would launch surface grains, so only weaker impacts (v < v_esc) can sort "
                   "them. ",
                   im->v_imp / 1e5, 100.0 * (r - 1.0));
    }

    /* The Q*_D laws are fits to asteroid-sized targets: say so for a larger body. */
    if (rep->radius > SEISMIC_QSTAR_FLAG_RADIUS) {
        seismic_format_length(rep->radius, s1, sizeof s1);
        append(v, len,
               "Caution: R = %s is far larger than the asteroid-sized targets the Q*_D laws were "
               "fitted to, so these v_s are extrapolations. ",
               s1);
    }

    /* Conclusion. */
    if (n_open == rep->n_grains)
        append(v, len,
               "Verdict: impacts up to the disruption level can drive the Brazil-nut effect on "
               "%s for every grain size considered, with v below escape.",
               rep->body.name);
    else if (n_open == 0)
        append(v, len,
               "Verdict: impacts up to the disruption level cannot drive the Brazil-nut effect "
               "on %s for any grain size considered.",
               rep->body.name);
    else {
        append(v, len, "Verdict: impacts up to the disruption level can drive the Brazil-nut "
                       "effect on %s only for d_s =",
               rep->body.name);
        int first = 1;
        for (size_t g = 0; g < rep->n_grains; g++) {
            int open = 0;
            for (size_t i = 0; i < rep->n_impacts; i++) {
                double top = rep->impacts[i].v_s < rep->escape_speed ? rep->impacts[i].v_s
                                                                     : rep->escape_speed;
                open |= top > rep->vc_grain[g];
            }
            if (open) {
                seismic_format_length(rep->grains[g], s1, sizeof s1);
                append(v, len, "%s %s", first ? "" : ",", s1);
                first = 0;
            }
        }
        append(v, len, ".");
    }
}

enum seismic_status seismic_report_compute(const struct seismic_body *body,
                                           const struct seismic_threshold_set *set,
                                           const struct seismic_threshold_sets *sets,
                                           const struct seismic_rise_cases *cases,
                                           const struct seismic_report_options *opt,
                                           struct seismic_report *rep, struct dem_error *err)
{
    enum seismic_status st;
    memset(rep, 0, sizeof *rep);
    if ((st = seismic_body_validate(body, err)))
        return st;
    if (!seismic_threshold_set_usable(set))
        return seismic_fail(err, SEISMIC_ERR_NO_CONSTANTS,
                            "disruption-threshold set '%s' has no constants (status %s)",
                            set->name, seismic_threshold_set_status(set));
    if (!isfinite(opt->eta) || !(opt->eta > 0) || opt->eta > 1)
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "seismic efficiency eta must be in (0, 1], got %g", opt->eta);
    if (opt->n_grains == 0 || opt->n_grains > SEISMIC_MAX_GRAINS)
        return seismic_fail(err, SEISMIC_ERR_INVALID, "give 1 to %d grain sizes",
                            SEISMIC_MAX_GRAINS);
    if (opt->n_depths > SEISMIC_MAX_RISE || opt->n_laws > SEISMIC_MAX_RISE)
        return seismic_fail(err, SEISMIC_ERR_INVALID, "too many depths or rise laws");

    rep->body = *body;
    rep->set = *set;
    seismic_copy(rep->set_status, sizeof rep->set_status, seismic_threshold_set_status(set));
    if (set->stands_in_for[0] && sets) {
        const struct seismic_threshold_set *o = seismic_threshold_sets_get(sets, set->stands_in_for);
        if (o)
            seismic_copy(rep->standin_status, sizeof rep->standin_status,
                         seismic_threshold_set_status(o));
    }
    rep->eta = opt->eta;
    rep->radius = seismic_body_radius(body);
    rep->volume = seismic_body_volume(body);
    rep->gravity = seismic_body_gravity(body);
    if ((st = seismic_escape_speed(body->mass, rep->radius, &rep->escape_speed, err)) ||
        (st = seismic_amplitude_max(rep->escape_speed, rep->gravity, &rep->amplitude_max, err)))
        return st;

    if ((st = seismic_vc_tancredi(rep->gravity, &rep->vc_tancredi, err)))
        return st;
    rep->n_grains = opt->n_grains;
    for (size_t g = 0; g < opt->n_grains; g++) {
        rep->grains[g] = opt->grains[g];
        if ((st = seismic_vc_grain(opt->grains[g], rep->gravity, &rep->vc_grain[g], err)))
            return st;
    }

    rep->n_impacts = set->n_rows;
    for (size_t i = 0; i < set->n_rows; i++) {
        struct seismic_report_impact *im = &rep->impacts[i];
        im->v_imp = set->rows[i].v_imp;
        seismic_copy(im->status, sizeof im->status, set->rows[i].status);
        if ((st = seismic_qstar(&set->rows[i], rep->radius, body->density, &im->qstar, err)) ||
            (st = seismic_speed_from_q(opt->eta, im->qstar, &im->v_s, err)) ||
            (st = seismic_amplitude_max(im->v_s, rep->gravity, &im->amplitude_max, err)))
            return st;
        for (size_t g = 0; g < rep->n_grains; g++)
            im->margin_grain[g] = im->v_s / rep->vc_grain[g];
        im->escape_ratio = im->v_s / rep->escape_speed;
    }

    if ((st = compute_rise(opt, cases, rep, err)))
        return st;
    write_verdict(rep);
    return SEISMIC_OK;
}

void seismic_report_depth_range(const struct seismic_report *rep, double *lo, double *hi)
{
    double a = SEISMIC_RISE_DEPTH_MIN, b = seismic_body_shortest_semiaxis(&rep->body);
    for (size_t i = 0; i < rep->n_rise; i++) {
        a = fmin(a, rep->rise[i].depth);
        b = fmax(b, rep->rise[i].depth);
    }
    *lo = pow(10.0, floor(log10(a)));
    *hi = pow(10.0, ceil(log10(b)));
}

size_t seismic_report_rise_speeds(const struct seismic_report *rep, double *speeds,
                                  const char **labels, size_t cap)
{
    size_t n = 0;
    for (size_t i = 0; i < rep->n_rise; i++) {
        size_t k;
        for (k = 0; k < n && speeds[k] != rep->rise[i].speed; k++)
            ;
        if (k == n && n < cap) {
            speeds[n] = rep->rise[i].speed;
            labels[n] = rep->rise[i].label;
            n++;
        }
    }
    return n;
}
