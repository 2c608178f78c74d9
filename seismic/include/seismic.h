/* SPDX-License-Identifier: MIT
 * seismic: does impact shaking on a small body reach the Brazil-nut regime? (M14 §3.5)
 *
 * Matsumura, Richardson, Michel, Schwartz & Ballouz 2014, MNRAS ("M14"), §3.5, eqs. 2-8:
 *   critical BNE speeds      v ≳ sqrt(d_s a_g)   (ṽ_osc ≳ 1)   and   v ≳ sqrt(A a_g)   (Γ̃ ≳ 1)
 *   upper bound              v < v_esc = sqrt(2 G M / R),  so  A < A_max = v_esc² / a_g
 *   impact energy            E_i = (2π/3) ρ_p R_p³ v_p²            (= ½ m_p v_p²)
 *   seismic energy           E_s = (2π/3) ρ_t R_t³ v_s²,  E_s = η E_i   (Richardson et al. 2005)
 *   specific impact energy   Q_s = ½ (ρ_p/ρ_t)(R_p/R_t)³ v_p²,   v_s = sqrt(2 η Q_s)
 *   disruption threshold     Q*_D = Q0 (R/cm)^α + B ρ (R/cm)^β    (Benz & Asphaug 1999 form,
 *                            used with the Jutzi et al. 2010 porous constants by M14)
 *   rise time                t = depth / rise speed (M14 §3.5 estimates)
 *
 * Radius convention: M14's escape speeds (16.5 cm/s Itokawa, 9.71 m/s Eros) are reproduced by the
 * mean of the three semi-axes, R = (a+b+c)/6 with a, b, c the full axis lengths
 * (physics.md §10.5); that rule is SEISMIC_RADIUS_MEAN_SEMIAXES, the default for a body with axes.
 *
 * Units: CGS throughout (cm, g, s, erg); every field says its unit. Bodies and disruption-threshold
 * sets are data (data/bodies.csv, data/disruption_thresholds.csv); nothing here is hard-coded.
 * Errors: fallible functions return enum seismic_status and write the detail into the caller's
 * struct dem_error (dem_error.h; may be NULL). Nothing here prints or exits. Depends only on libm
 * and core/error. */
#ifndef SEISMIC_H
#define SEISMIC_H

#include <stddef.h>

#include "dem_error.h"

/* ------------------------------------------------------------------------------------------ */
/* Status codes and error detail                                                              */
/* ------------------------------------------------------------------------------------------ */

#define SEISMIC_STATUS_LIST(X)                                                                 \
    X(SEISMIC_OK, "ok")                                                                        \
    X(SEISMIC_ERR_INVALID, "invalid argument")                                                 \
    X(SEISMIC_ERR_PARSE, "malformed input")                                                    \
    X(SEISMIC_ERR_IO, "cannot read file")                                                      \
    X(SEISMIC_ERR_NOT_FOUND, "not found")                                                      \
    X(SEISMIC_ERR_NO_CONSTANTS, "disruption set has no constants")                             \
    X(SEISMIC_ERR_NOMEM, "out of memory")

enum seismic_status {
#define X(code, text) code,
    SEISMIC_STATUS_LIST(X)
#undef X
};

/* A short fixed text for a status code (never NULL). */
const char *seismic_status_str(enum seismic_status status);

/* Room for a message fragment (a list of known names, a detail) inside a struct dem_error's
 * message (DEM_ERROR_LEN). */
#define SEISMIC_ERR_LEN 1024

/* The detail of the last failure, e.g. "data/bodies.csv:4: column 8 (mass_g): expected a number,
 * got '3.5e1x'", goes into the caller's struct dem_error (core/error's dem_error.h; may be
 * NULL); a function that succeeds leaves it untouched. */

/* ------------------------------------------------------------------------------------------ */
/* Physical constant                                                                          */
/* ------------------------------------------------------------------------------------------ */

#define SEISMIC_G_CGS 6.6743e-8 /* Newton's constant [cm³ g⁻¹ s⁻²], CODATA 2018 */

/* ------------------------------------------------------------------------------------------ */
/* Bodies                                                                                     */
/* ------------------------------------------------------------------------------------------ */

enum seismic_radius_rule {
    SEISMIC_RADIUS_MEAN_SEMIAXES,    /* R = (a+b+c)/6: reproduces M14's escape speeds */
    SEISMIC_RADIUS_VOLUME_EQUIVALENT, /* R = (abc)^(1/3)/2: sphere of the same volume */
    SEISMIC_RADIUS_GIVEN,            /* R = radius field as given */
};

/* "mean_semiaxes", "volume_equivalent", "given". */
const char *seismic_radius_rule_name(enum seismic_radius_rule rule);
enum seismic_status seismic_radius_rule_parse(const char *text, enum seismic_radius_rule *rule,
                                              struct dem_error *err);

#define SEISMIC_KEY_LEN 32
#define SEISMIC_NAME_LEN 64
#define SEISMIC_TEXT_LEN 512

/* One body: plain data, copying is safe. Axes are full lengths (not semi-axes). A body is valid
 * when it has a positive mass and density and either three positive axes or a positive radius. */
struct seismic_body {
    char key[SEISMIC_KEY_LEN];        /* lower-case name used on the command line, e.g. "itokawa" */
    char name[SEISMIC_NAME_LEN];      /* display name, e.g. "25143 Itokawa" */
    double a, b, c;                   /* full axis lengths [cm]; 0 when not known */
    double radius;                    /* radius [cm] for SEISMIC_RADIUS_GIVEN; 0 otherwise */
    enum seismic_radius_rule rule;    /* how the radius used for g and v_esc is obtained */
    double mass;                      /* [g] */
    double density;                   /* bulk density [g cm⁻³], the target density ρ_t in Q*_D */
    char status[SEISMIC_KEY_LEN];     /* CONFIRMED, INFERRED or UNCONFIRMED */
    char source[SEISMIC_TEXT_LEN];    /* where the numbers come from */
    char note[SEISMIC_TEXT_LEN];      /* caveats (e.g. where M14's text disagrees), may be "" */
};

/* A loaded table of bodies; owns its array. Zero-initialise before the first load. */
struct seismic_bodies {
    size_t n_bodies;
    size_t cap_bodies;
    struct seismic_body *bodies;
};

/* Load bodies from a CSV file (columns: key,name,a_cm,b_cm,c_cm,radius_cm,radius_rule,mass_g,
 * density_g_cm3,status,source and optionally note; empty numeric cells mean "not known") and
 * append them to `table`.
 * Every row is validated; the first problem is reported as "FILE:LINE: column N (NAME): ...".
 * Returns SEISMIC_ERR_IO, SEISMIC_ERR_PARSE or SEISMIC_ERR_INVALID on failure (table unchanged). */
enum seismic_status seismic_bodies_load(struct seismic_bodies *table, const char *path,
                                        struct dem_error *err);

/* Append one body (validated with seismic_body_validate). A key already present is an error. */
enum seismic_status seismic_bodies_add(struct seismic_bodies *table,
                                       const struct seismic_body *body, struct dem_error *err);

/* Find a body by key or display name (case-insensitive). On failure the message lists the known
 * keys. The returned pointer is borrowed: it is invalidated by the next add/load/free. */
enum seismic_status seismic_bodies_find(const struct seismic_bodies *table, const char *name,
                                        const struct seismic_body **body, struct dem_error *err);

/* Release the table's array (a zeroed or freed table is a no-op). */
void seismic_bodies_free(struct seismic_bodies *table);

/* Parse a user body from "key=val,key=val,...". Keys: name (required), a/b/c/radius with a unit
 * suffix _cm, _m or _km, mass_g or mass_kg, density_g_cm3, rule (radius rule). A missing mass or
 * density is derived from the other and the volume (ellipsoid π abc/6, or sphere). Example:
 * "name=Dimorphos,a_m=177,b_m=174,c_m=116,density_g_cm3=2.4". */
enum seismic_status seismic_body_parse(const char *spec, struct seismic_body *body,
                                       struct dem_error *err);

/* Check a body's fields (finite, positive, rule consistent with axes/radius). */
enum seismic_status seismic_body_validate(const struct seismic_body *body, struct dem_error *err);

/* Derived quantities of a valid body (results undefined for an invalid one). */
double seismic_body_radius(const struct seismic_body *body);         /* [cm], per body->rule */
double seismic_body_volume(const struct seismic_body *body);         /* [cm³] */
double seismic_body_gravity(const struct seismic_body *body);        /* a_g = G M / R² [cm s⁻²] */
double seismic_body_escape_speed(const struct seismic_body *body);   /* sqrt(2GM/R) [cm s⁻¹] */
double seismic_body_shortest_semiaxis(const struct seismic_body *body); /* c/2 or R [cm] */

/* ------------------------------------------------------------------------------------------ */
/* Disruption-threshold sets: Q*_D = Q0 (R/cm)^α + B ρ (R/cm)^β                               */
/* ------------------------------------------------------------------------------------------ */

#define SEISMIC_MAX_SET_ROWS 8

/* One impact speed of a set. has_constants is 0 when the constants are not known (the Jutzi
 * 2010 rows, UNCONFIRMED): such a row is listed but cannot be evaluated. */
struct seismic_threshold {
    double v_imp;                  /* impact speed [cm s⁻¹] (the CSV gives km/s) */
    int has_constants;             /* 1 when Q0, alpha, B, beta are known */
    double q0;                     /* Q0 [erg g⁻¹] */
    double alpha;                  /* strength-regime exponent [-] */
    double b;                      /* B [erg cm³ g⁻²] */
    double beta;                   /* gravity-regime exponent [-] */
    char status[SEISMIC_KEY_LEN];  /* CONFIRMED, INFERRED or UNCONFIRMED */
    char note[SEISMIC_TEXT_LEN];   /* caveats for this row, may be empty */
};

/* A named set: all rows of the CSV with the same `set` value, in file order. */
struct seismic_threshold_set {
    char name[SEISMIC_NAME_LEN];           /* e.g. "ba99-basalt" */
    char target[SEISMIC_NAME_LEN];         /* target material, e.g. "basalt" */
    char source[SEISMIC_TEXT_LEN];         /* reference */
    char stands_in_for[SEISMIC_NAME_LEN];  /* set this one replaces while that one lacks constants */
    char note[SEISMIC_TEXT_LEN];           /* caveats, first non-empty note of the rows */
    size_t n_rows;
    struct seismic_threshold rows[SEISMIC_MAX_SET_ROWS];
};

struct seismic_threshold_sets {
    size_t n_sets;
    size_t cap_sets;
    struct seismic_threshold_set *sets;
};

/* Load sets from a CSV (columns: set,target,v_imp_km_s,Q0_erg_g,alpha,B_erg_cm3_g2,beta,status,
 * stands_in_for,source,note). A row's four constants are all given or all empty; empty is allowed
 * only with status UNCONFIRMED. Errors name file, line and column. */
enum seismic_status seismic_threshold_sets_load(struct seismic_threshold_sets *table,
                                                const char *path, struct dem_error *err);

/* Find a usable set by name (case-insensitive). A set without constants gives
 * SEISMIC_ERR_NO_CONSTANTS naming its status and the usable sets; an unknown name lists them.
 * name == NULL picks the default: the first set in file order whose rows all have constants (so
 * filling in the Jutzi rows, listed first, makes them the default with no code change). */
enum seismic_status seismic_threshold_sets_find(const struct seismic_threshold_sets *table,
                                                const char *name,
                                                const struct seismic_threshold_set **set,
                                                struct dem_error *err);

/* Find any set by name, usable or not (NULL when absent). */
const struct seismic_threshold_set *
seismic_threshold_sets_get(const struct seismic_threshold_sets *table, const char *name);

void seismic_threshold_sets_free(struct seismic_threshold_sets *table);

/* Overall status of a set: the weakest of its rows (UNCONFIRMED < INFERRED < CONFIRMED). */
const char *seismic_threshold_set_status(const struct seismic_threshold_set *set);

/* 1 when every row has constants. */
int seismic_threshold_set_usable(const struct seismic_threshold_set *set);

/* Q*_D [erg g⁻¹] of a target of radius R [cm] and density rho [g cm⁻³] for one row. */
enum seismic_status seismic_qstar(const struct seismic_threshold *row, double radius, double rho,
                                  double *qstar, struct dem_error *err);

/* The radius [cm] where Q*_D is smallest (dQ/dR = 0, strength-gravity transition):
 * R* = (-α Q0 / (β B ρ))^(1/(β-α)); requires α < 0 < β. */
enum seismic_status seismic_qstar_min_radius(const struct seismic_threshold *row, double rho,
                                             double *radius, struct dem_error *err);

/* ------------------------------------------------------------------------------------------ */
/* Impact energies and seismic speeds (M14 eqs. 4-7)                                          */
/* ------------------------------------------------------------------------------------------ */

/* E_i = (2π/3) ρ_p R_p³ v_p² [erg] for a projectile of density rho_p [g cm⁻³], radius r_p [cm]
 * and speed v_p [cm s⁻¹]. */
enum seismic_status seismic_impact_energy(double rho_p, double r_p, double v_p, double *energy,
                                          struct dem_error *err);

/* E_s = η E_i [erg], with seismic efficiency eta in (0, 1]. */
enum seismic_status seismic_seismic_energy(double eta, double impact_energy, double *energy,
                                           struct dem_error *err);

/* Q_s = ½ (ρ_p/ρ_t)(R_p/R_t)³ v_p² [erg g⁻¹]: impact energy per unit target mass. */
enum seismic_status seismic_specific_energy(double rho_p, double r_p, double v_p, double rho_t,
                                            double r_t, double *q, struct dem_error *err);

/* v_s = sqrt(2 η Q) [cm s⁻¹] for a specific energy Q [erg g⁻¹] >= 0 and eta in (0, 1]. */
enum seismic_status seismic_speed_from_q(double eta, double q, double *v_s, struct dem_error *err);

/* v_s = sqrt(η (ρ_p/ρ_t)(R_p/R_t)³) v_p [cm s⁻¹] from a projectile (same as via Q_s). */
enum seismic_status seismic_speed_from_projectile(double eta, double rho_p, double r_p, double v_p,
                                                  double rho_t, double r_t, double *v_s,
                                                  struct dem_error *err);

/* ------------------------------------------------------------------------------------------ */
/* Brazil-nut conditions (M14 eqs. 2-3)                                                       */
/* ------------------------------------------------------------------------------------------ */

/* sqrt(d_s a_g) [cm s⁻¹]: grain-size condition (ṽ_osc = 1) for grain diameter d_s [cm]. */
enum seismic_status seismic_vc_grain(double d_s, double a_g, double *v, struct dem_error *err);

/* sqrt(A a_g) [cm s⁻¹]: amplitude condition (Γ̃ = 1) for oscillation amplitude A [cm]. */
enum seismic_status seismic_vc_amplitude(double amplitude, double a_g, double *v,
                                         struct dem_error *err);

/* Tancredi et al. 2012's floor-speed threshold for size segregation, v = 1.12 a_g^0.42 in SI
 * units (m/s with a_g in m/s²; physics.md §8), returned in [cm s⁻¹] for a_g in [cm s⁻²]. M14
 * §3.5 sets it against sqrt(d_s a_g). */
enum seismic_status seismic_vc_tancredi(double a_g, double *v, struct dem_error *err);

/* sqrt(2 G M / R) [cm s⁻¹] for mass [g] and radius [cm]. */
enum seismic_status seismic_escape_speed(double mass, double radius, double *v,
                                         struct dem_error *err);

/* The largest amplitude [cm] at which a shaking speed v [cm s⁻¹] still meets the amplitude
 * condition, v²/a_g. With v = v_esc this is A_max, the largest amplitude below escape. */
enum seismic_status seismic_amplitude_max(double v, double a_g, double *amplitude,
                                          struct dem_error *err);

/* ------------------------------------------------------------------------------------------ */
/* Rise-time estimates                                                                        */
/* ------------------------------------------------------------------------------------------ */

enum seismic_rise_kind {
    SEISMIC_RISE_GIVEN,    /* rise speed given directly: speed */
    SEISMIC_RISE_FRACTION, /* a fraction of the oscillation speed: fraction × v_osc */
    SEISMIC_RISE_POWER,    /* a fitted law, e.g. from the scaling module: coeff × a_g^exponent */
};

/* How the intruder's rise speed is obtained. For SEISMIC_RISE_POWER the law is evaluated with
 * a_g in [cm s⁻²] and gives [cm s⁻¹], so coeff is in [cm^(1-exponent) s^(2 exponent - 1)]
 * (M14: exponent 1/2 at fixed Ã, ω̃). */
struct seismic_rise_law {
    enum seismic_rise_kind kind;
    double speed;    /* [cm s⁻¹], SEISMIC_RISE_GIVEN */
    double fraction; /* (0, 1], SEISMIC_RISE_FRACTION */
    double coeff;    /* > 0, SEISMIC_RISE_POWER */
    double exponent; /* [-], SEISMIC_RISE_POWER */
};

/* The rise speed [cm s⁻¹] for gravity a_g [cm s⁻²] and oscillation speed v_osc [cm s⁻¹]
 * (v_osc is used only by SEISMIC_RISE_FRACTION). */
enum seismic_status seismic_rise_speed(const struct seismic_rise_law *law, double a_g, double v_osc,
                                       double *speed, struct dem_error *err);

/* depth / speed [s] for depth [cm] > 0 and speed [cm s⁻¹] > 0. */
enum seismic_status seismic_rise_time(double depth, double speed, double *time,
                                      struct dem_error *err);

/* M14's rise-time estimates as data (data/rise_estimates.csv: body,depth_cm,rise_speed_cm_s,
 * quoted_value,quoted_unit,source). quoted_* is M14's rounded figure (unit s, min or h). */
struct seismic_rise_case {
    char body[SEISMIC_KEY_LEN];  /* body key */
    double depth;                /* [cm] */
    double speed;                /* [cm s⁻¹] */
    double quoted;               /* M14's value [s], converted from quoted_unit */
    char quoted_text[SEISMIC_KEY_LEN]; /* as printed in M14, e.g. "2.8 h" */
    char source[SEISMIC_TEXT_LEN];
};

struct seismic_rise_cases {
    size_t n_cases;
    size_t cap_cases;
    struct seismic_rise_case *cases;
};

enum seismic_status seismic_rise_cases_load(struct seismic_rise_cases *table, const char *path,
                                            struct dem_error *err);
void seismic_rise_cases_free(struct seismic_rise_cases *table);

/* ------------------------------------------------------------------------------------------ */
/* A body's report: every number the report shows, and the computed verdict                   */
/* ------------------------------------------------------------------------------------------ */

#define SEISMIC_MAX_GRAINS 8
#define SEISMIC_MAX_RISE 32
#define SEISMIC_VERDICT_LEN 4096

/* What to compute. Defaults (seismic_report_options_init): eta 1e-4, grains 1, 10, 100 cm,
 * no extra rise laws or depths. */
struct seismic_report_options {
    double eta;                                   /* seismic efficiency (0, 1], default 1e-4 */
    size_t n_grains;
    double grains[SEISMIC_MAX_GRAINS];            /* grain diameters d_s [cm] */
    size_t n_depths;
    double depths[SEISMIC_MAX_RISE];              /* extra depths [cm] for the model rise laws */
    size_t n_laws;
    struct seismic_rise_law laws[SEISMIC_MAX_RISE]; /* extra rise-speed laws */
};

void seismic_report_options_init(struct seismic_report_options *opt);

/* One disruption-level impact: Q_s = Q*_D(R, ρ) at speed v_imp. */
struct seismic_report_impact {
    double v_imp;                          /* [cm s⁻¹] */
    double qstar;                          /* Q*_D [erg g⁻¹] */
    double v_s;                            /* sqrt(2 η Q*_D) [cm s⁻¹] */
    double amplitude_max;                  /* v_s² / a_g [cm]: largest A meeting Γ̃ ≥ 1 */
    double margin_grain[SEISMIC_MAX_GRAINS]; /* v_s / sqrt(d_s a_g) [-] */
    double escape_ratio;                   /* v_s / v_esc [-] */
    char status[SEISMIC_KEY_LEN];          /* status of the set's row */
};

/* One rise-time estimate. */
struct seismic_report_rise {
    double depth;                 /* [cm] */
    double speed;                 /* rise speed [cm s⁻¹] */
    double time;                  /* depth / speed [s] */
    double quoted;                /* M14's quoted time [s], 0 if not an M14 case */
    char quoted_text[SEISMIC_KEY_LEN]; /* as M14 printed it, e.g. "92 min"; "" if none */
    char label[SEISMIC_TEXT_LEN]; /* where the speed comes from */
};

struct seismic_report {
    struct seismic_body body;
    struct seismic_threshold_set set;      /* the set used */
    char set_status[SEISMIC_KEY_LEN];      /* seismic_threshold_set_status(set) */
    char standin_status[SEISMIC_KEY_LEN];  /* status of the set it stands in for, "" if none */
    double eta;                            /* [-] */
    double radius;                         /* [cm] */
    double volume;                         /* [cm³] */
    double gravity;                        /* a_g [cm s⁻²] */
    double escape_speed;                   /* [cm s⁻¹] */
    double amplitude_max;                  /* A_max = v_esc² / a_g [cm] */
    size_t n_grains;
    double grains[SEISMIC_MAX_GRAINS];     /* d_s [cm] */
    double vc_grain[SEISMIC_MAX_GRAINS];   /* sqrt(d_s a_g) [cm s⁻¹] */
    double vc_tancredi;                    /* 1.12 a_g^0.42 (SI), for comparison [cm s⁻¹] */
    size_t n_impacts;
    struct seismic_report_impact impacts[SEISMIC_MAX_SET_ROWS];
    size_t n_rise;
    struct seismic_report_rise rise[SEISMIC_MAX_RISE];
    char verdict[SEISMIC_VERDICT_LEN];     /* one paragraph, generated from the numbers above */
};

/* Compute a report for one body with one usable set. `cases` (may be NULL) supplies M14's
 * estimates for this body; rise laws in `opt` are evaluated at each impact's v_s (fraction) or
 * at a_g (power/given), for each of opt->depths (or, if none, the M14 depths, else 100 m).
 * With neither an M14 estimate for the body nor a law, reference speeds 0.1, 1, 10, 100 cm/s
 * (the span of M14's estimates) are used, labelled as such.
 * `sets` (may be NULL) is used only to look up the status of the set this one stands in for. */
enum seismic_status seismic_report_compute(const struct seismic_body *body,
                                           const struct seismic_threshold_set *set,
                                           const struct seismic_threshold_sets *sets,
                                           const struct seismic_rise_cases *cases,
                                           const struct seismic_report_options *opt,
                                           struct seismic_report *report, struct dem_error *err);

/* The shallowest depth [cm] of a report's rise-time range: 1 m. */
#define SEISMIC_RISE_DEPTH_MIN 100.0

/* The depth range [cm] of a report's rise times: from SEISMIC_RISE_DEPTH_MIN to the body's
 * shortest semi-axis, widened to hold every depth of the report, each end out to a whole
 * decade (10^floor(log10 lo), 10^ceil(log10 hi)). */
void seismic_report_depth_range(const struct seismic_report *report, double *lo, double *hi);

/* The distinct rise speeds [cm s⁻¹] of a report, in order of first appearance, with the label
 * of the first rise that has each (borrowed from report); at most cap. Returns how many. */
size_t seismic_report_rise_speeds(const struct seismic_report *report, double *speeds,
                                  const char **labels, size_t cap);

/* ------------------------------------------------------------------------------------------ */
/* Formatting helpers shared by the report writers                                            */
/* ------------------------------------------------------------------------------------------ */

/* Write a speed [cm s⁻¹] as "16.5 cm/s" or "9.71 m/s" (3 significant digits). */
void seismic_format_speed(double v, char *buf, size_t len);
/* Write a length [cm] as "1 cm", "82.3 m" or "5.5 km". */
void seismic_format_length(double x, char *buf, size_t len);
/* Write a time [s] as "92 min", "2.78 h", "3.1 d". */
void seismic_format_time(double t, char *buf, size_t len);

/* ------------------------------------------------------------------------------------------ */
/* The CSV reader (RFC 4180 quoting): the tables of data/ and the sweep's committed rows      */
/* ------------------------------------------------------------------------------------------ */

#if defined(__GNUC__) || defined(__clang__)
#define SEISMIC_CSV_PRINTF __attribute__((format(printf, 6, 7)))
#else
#define SEISMIC_CSV_PRINTF
#endif

/* A CSV table read whole into memory: a header naming the columns, then rows. Fields may be
 * quoted with "..." ("" inside a quoted field is one quote). Blank lines and lines starting
 * with '#' are skipped. Each row remembers its line number for error messages. */
struct seismic_csv {
    char path[SEISMIC_TEXT_LEN];
    size_t n_cols;     /* columns in the header */
    char **header;     /* [n_cols] */
    size_t n_rows;
    size_t *row_line;  /* [n_rows] 1-based line of each row in the file */
    char ***rows;      /* [n_rows][n_cols] */
    size_t *col_of;    /* [n_expected] file column of each expected column, SIZE_MAX if absent */
    char *storage;     /* the file text, fields point into it */
};

/* Read `path`; the header must hold the names in `expected` (any order): the first n_required
 * are required, the rest optional (an absent one reads as ""). A missing required or an unknown
 * column is an error naming it. Every row must have n_cols fields. */
enum seismic_status seismic_csv_read(struct seismic_csv *csv, const char *path,
                                     const char *const *expected, size_t n_expected,
                                     size_t n_required, struct dem_error *err);
void seismic_csv_free(struct seismic_csv *csv);

/* The field of row r for expected column e (never NULL; "" when empty). */
const char *seismic_csv_get(const struct seismic_csv *csv, size_t r, size_t e);

/* Parse the field as a finite number. An empty field gives *present = 0 and SEISMIC_OK when
 * allow_empty, else an error. Errors read "FILE:LINE: column N (NAME): ...". */
enum seismic_status seismic_csv_number(const struct seismic_csv *csv, size_t r, size_t e,
                                       int allow_empty, double *value, int *present,
                                       struct dem_error *err);

/* Copy the field as text into dst (size len); an empty field is an error when required, a field
 * longer than len - 1 always is. */
enum seismic_status seismic_csv_text(const struct seismic_csv *csv, size_t r, size_t e, char *dst,
                                     size_t len, int required, struct dem_error *err);

/* Fail with "FILE:LINE: column N (NAME): <message>". */
enum seismic_status seismic_csv_fail(const struct seismic_csv *csv, size_t r, size_t e,
                                     struct dem_error *err, enum seismic_status status,
                                     const char *fmt, ...) SEISMIC_CSV_PRINTF;

/* Parse a whole string as a finite double (no trailing junk). Returns 1 on success. */
int seismic_parse_double(const char *text, double *value);

#endif
