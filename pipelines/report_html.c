/* SPDX-License-Identifier: MIT
 * `regolith report` report.html: one self-contained page per body (inline style, no network, the
 * two PNG figures beside it) with the disruption set used and its status, the computed verdict,
 * Figure 13 and the rise-time chart, and four tables: body parameters with sources, v_c at each
 * grain size, v_s at each impact speed, rise-time estimates. A small inline script replaces a
 * figure that fails to load with a visible notice and records the count in <body data-figures>. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "pipeline_util.h"
#include "report.h"

/* Write text with &, <, >, " escaped. */
void report_html_escape(FILE *f, const char *s)
{
    for (; *s; s++)
        switch (*s) {
        case '&':
            fputs("&amp;", f);
            break;
        case '<':
            fputs("&lt;", f);
            break;
        case '>':
            fputs("&gt;", f);
            break;
        case '"':
            fputs("&quot;", f);
            break;
        default:
            fputc(*s, f);
        }
}

static const char *speed(double v, char *buf, size_t len)
{
    seismic_format_speed(v, buf, len);
    return buf;
}

static const char *length(double x, char *buf, size_t len)
{
    seismic_format_length(x, buf, len);
    return buf;
}

static const char *duration(double t, char *buf, size_t len)
{
    seismic_format_time(t, buf, len);
    return buf;
}

const char report_html_style[] =
    "body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;max-width:1150px;margin:2em auto;"
    "padding:0 1em;color:#222;line-height:1.45}"
    "h1{font-size:1.6em;margin-bottom:.2em}h2{font-size:1.25em;margin-top:1.6em;"
    "border-bottom:1px solid #ccc}"
    "table{border-collapse:collapse;margin:.6em 0 1em}td,th{border:1px solid #bbb;"
    "padding:.25em .6em;text-align:left;vertical-align:top}th{background:#f0f0f0}"
    "td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}"
    ".set{border:2px solid #d62728;background:#fff4f0;padding:.6em 1em;margin:1em 0}"
    ".set.ok{border-color:#2ca02c;background:#f2fbf2}"
    ".verdict{background:#f6f8fb;border-left:5px solid #1f77b4;padding:.7em 1em}"
    "figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}"
    "figcaption{font-size:.9em;color:#444}.missing{color:#d62728;font-weight:bold}"
    ".meta{font-size:.85em;color:#555}code{background:#f3f3f3;padding:0 .2em}";

const char report_html_script[] =
    "(function(){var imgs=document.images,ok=0,done=0;function fin(){done++;"
    "if(done===imgs.length)document.body.setAttribute('data-figures','loaded '+ok+'/'+"
    "imgs.length);}for(var i=0;i<imgs.length;i++){(function(im){function good(){"
    "if(im.naturalWidth>0){ok++;}else{bad();return;}fin();}function bad(){var p="
    "document.createElement('p');p.className='missing';p.textContent='Figure file missing or "
    "unreadable: '+im.getAttribute('src');im.parentNode.insertBefore(p,im);fin();}"
    "if(im.complete){if(im.naturalWidth>0){ok++;fin();}else bad();}else{"
    "im.addEventListener('load',good);im.addEventListener('error',bad);}})(imgs[i]);}"
    "if(imgs.length===0)document.body.setAttribute('data-figures','loaded 0/0');})();";

static void set_banner(FILE *f, const struct seismic_report *rep, const struct report_meta *m)
{
    int confirmed = !strcmp(rep->set_status, "CONFIRMED");
    fprintf(f, "<div class=\"set%s\" id=\"disruption-set\"><b>Disruption-threshold set used:</b> "
               "<code>",
            confirmed && !rep->set.stands_in_for[0] ? " ok" : "");
    report_html_escape(f, rep->set.name);
    fputs("</code> (", f);
    report_html_escape(f, rep->set.source);
    fputs(", ", f);
    report_html_escape(f, rep->set.target);
    fprintf(f, "), status <b>%s</b>.", rep->set_status);
    if (m->standin) {
        fputs(" It is a <b>stand-in</b> for <code>", f);
        report_html_escape(f, m->standin->name);
        fputs("</code> (", f);
        report_html_escape(f, m->standin->source);
        fprintf(f, ", the set M14 used), whose constants are <b>%s</b>%s.",
                seismic_threshold_set_status(m->standin),
                seismic_threshold_set_usable(m->standin) ? "" : " and not yet available");
    }
    if (rep->set.note[0]) {
        fputs(" <i>Note:</i> ", f);
        report_html_escape(f, rep->set.note);
    }
    fputs("</div>\n", f);
}

static void body_table(FILE *f, const struct seismic_report *rep)
{
    const struct seismic_body *b = &rep->body;
    char s1[64], s2[64], s3[64];
    fputs("<h2>Body parameters</h2>\n<table id=\"body\"><tr><th>quantity</th><th>value</th>"
          "<th>CGS</th><th>how</th></tr>\n",
          f);
    if (b->a > 0)
        fprintf(f, "<tr><td>axes a &times; b &times; c</td><td class=n>%s &times; %s &times; "
                   "%s</td><td class=n>%.6g, %.6g, %.6g cm</td><td>data</td></tr>\n",
                length(b->a, s1, sizeof s1), length(b->b, s2, sizeof s2),
                length(b->c, s3, sizeof s3), b->a, b->b, b->c);
    fprintf(f, "<tr><td>radius R</td><td class=n>%s</td><td class=n>%.6g cm</td><td>%s</td>"
               "</tr>\n",
            length(rep->radius, s1, sizeof s1), rep->radius,
            b->rule == SEISMIC_RADIUS_MEAN_SEMIAXES
                ? "R = (a+b+c)/6, mean of the semi-axes: the convention that reproduces M14's "
                  "escape speeds"
            : b->rule == SEISMIC_RADIUS_VOLUME_EQUIVALENT
                ? "R = (abc)<sup>1/3</sup>/2, volume-equivalent radius of the ellipsoid"
                : "given");
    fprintf(f, "<tr><td>mass M</td><td class=n>%.4g kg</td><td class=n>%.6g g</td><td>data"
               "</td></tr>\n",
            b->mass / 1e3, b->mass);
    fprintf(f, "<tr><td>bulk density &rho;</td><td class=n>%.3g g/cm<sup>3</sup></td>"
               "<td class=n>%.6g g/cm<sup>3</sup></td><td>data (target density in Q*<sub>D</sub>)"
               "</td></tr>\n",
            b->density, b->density);
    fprintf(f, "<tr><td>surface gravity a<sub>g</sub></td><td class=n>%.3g cm/s<sup>2</sup></td>"
               "<td class=n>%.6g cm/s<sup>2</sup></td><td>G M / R<sup>2</sup></td></tr>\n",
            rep->gravity, rep->gravity);
    fprintf(f, "<tr><td>escape speed v<sub>esc</sub></td><td class=n>%s</td><td class=n>%.6g "
               "cm/s</td><td>(2 G M / R)<sup>1/2</sup></td></tr>\n",
            speed(rep->escape_speed, s1, sizeof s1), rep->escape_speed);
    fprintf(f, "<tr><td>largest amplitude below escape A<sub>max</sub></td><td class=n>%s</td>"
               "<td class=n>%.6g cm</td><td>v<sub>esc</sub><sup>2</sup> / a<sub>g</sub></td>"
               "</tr>\n",
            length(rep->amplitude_max, s1, sizeof s1), rep->amplitude_max);
    fputs("<tr><td>status</td><td colspan=3>", f);
    report_html_escape(f, b->status);
    fputs("</td></tr>\n<tr><td>sources</td><td colspan=3>", f);
    report_html_escape(f, b->source);
    fputs("</td></tr>\n", f);
    if (b->note[0]) {
        fputs("<tr><td>note</td><td colspan=3>", f);
        report_html_escape(f, b->note);
        fputs("</td></tr>\n", f);
    }
    fputs("</table>\n", f);
}

static void grain_table(FILE *f, const struct seismic_report *rep)
{
    char s1[64], s2[64];
    fputs("<h2>Critical oscillation speed for each grain size</h2>\n<table id=\"grains\"><tr>"
          "<th>grain diameter d<sub>s</sub></th><th>v<sub>c</sub> = (d<sub>s</sub> "
          "a<sub>g</sub>)<sup>1/2</sup></th>",
          f);
    for (size_t i = 0; i < rep->n_impacts; i++)
        fprintf(f, "<th>v<sub>s</sub>/v<sub>c</sub> at %g km/s</th>", rep->impacts[i].v_imp / 1e5);
    fputs("</tr>\n", f);
    for (size_t g = 0; g < rep->n_grains; g++) {
        fprintf(f, "<tr><td class=n>%s</td><td class=n>%s (%.4g cm/s)</td>",
                length(rep->grains[g], s1, sizeof s1), speed(rep->vc_grain[g], s2, sizeof s2),
                rep->vc_grain[g]);
        for (size_t i = 0; i < rep->n_impacts; i++)
            fprintf(f, "<td class=n>%.3g</td>", rep->impacts[i].margin_grain[g]);
        fputs("</tr>\n", f);
    }
    fprintf(f, "</table>\n<p>For comparison, the floor-speed threshold of Tancredi et al. 2012, "
               "v = 1.12 a<sub>g</sub><sup>0.42</sup> (SI units), is %s here.</p>\n",
            speed(rep->vc_tancredi, s1, sizeof s1));
}

static void impact_table(FILE *f, const struct seismic_report *rep)
{
    char s1[64], s2[64];
    fprintf(f, "<h2>Seismic speed of disruption-level impacts</h2>\n<p>Q<sub>s</sub> = "
               "Q*<sub>D</sub>(R, &rho;) = Q<sub>0</sub> (R/cm)<sup>&alpha;</sup> + B &rho; "
               "(R/cm)<sup>&beta;</sup>, v<sub>s</sub> = (2 &eta; Q*<sub>D</sub>)<sup>1/2</sup> "
               "with &eta; = %g.</p>\n",
            rep->eta);
    fputs("<table id=\"impacts\"><tr><th>impact speed</th><th>Q<sub>0</sub> [erg/g]</th>"
          "<th>&alpha;</th><th>B [erg cm<sup>3</sup>/g<sup>2</sup>]</th><th>&beta;</th>"
          "<th>row status</th><th>Q*<sub>D</sub> [erg/g]</th><th>v<sub>s</sub></th>"
          "<th>v<sub>s</sub>/v<sub>esc</sub></th><th>A with &Gamma;&#771; &ge; 1 up to</th></tr>\n",
          f);
    for (size_t i = 0; i < rep->n_impacts; i++) {
        const struct seismic_report_impact *im = &rep->impacts[i];
        const struct seismic_threshold *r = &rep->set.rows[i];
        fprintf(f, "<tr><td class=n>%g km/s</td><td class=n>%.3g</td><td class=n>%g</td>"
                   "<td class=n>%g</td><td class=n>%g</td><td>%s</td><td class=n>%.4g</td>"
                   "<td class=n>%s (%.4g cm/s)</td><td class=n>%.3g%s</td><td class=n>%s</td>"
                   "</tr>\n",
                im->v_imp / 1e5, r->q0, r->alpha, r->b, r->beta, im->status, im->qstar,
                speed(im->v_s, s1, sizeof s1), im->v_s, im->escape_ratio,
                im->escape_ratio < 1 ? " (below escape)" : " (above escape)",
                length(im->amplitude_max, s2, sizeof s2));
    }
    fputs("</table>\n", f);
}

static void rise_table(FILE *f, const struct seismic_report *rep)
{
    char s1[64], s2[64], s3[64];
    fputs("<h2>Rise-time estimates</h2>\n<p>t = depth / v<sub>rise</sub>.</p>\n"
          "<p id=\"rise-basis\"><b>What these rise speeds are based on:</b> the rise speeds given "
          "on the command line (<code>--rise-speed</code>, <code>--rise-fraction</code>, "
          "<code>--rise-law</code>) and M14's own estimates (<code>rise_estimates.csv</code>), as "
          "the last column says for each row. They are <b>not</b> taken from a run of "
          "<code>regolith run</code>, not even one made just before this report. To use a "
          "run's measured rise speed v<sub>lab</sub> = bed depth / (rise cycle &times; 2&pi;/&omega;) "
          "at its gravity a<sub>lab</sub> (<code>regolith info</code> prints the bed depth, the "
          "rise cycle and a<sub>g</sub>), scale it by the gravity law v<sub>rise</sub> "
          "&prop; a<sub>g</sub><sup>1/2</sup> at fixed dimensionless shaking and pass "
          "<code>--rise-law C,0.5</code> with C = v<sub>lab</sub> / a<sub>lab</sub><sup>1/2</sup> "
          "(the derivation: <code>seismic/README.md</code>, section &ldquo;Rise speed at another "
          "gravity&rdquo;).</p>\n"
          "<table id=\"rise\"><tr><th>depth</th><th>rise speed</th><th>rise time</th>"
          "<th>rise time [s]</th><th>M14 quoted</th><th>rise speed from</th></tr>\n",
          f);
    for (size_t i = 0; i < rep->n_rise; i++) {
        const struct seismic_report_rise *r = &rep->rise[i];
        fprintf(f, "<tr><td class=n>%s</td><td class=n>%s</td><td class=n>%s</td>"
                   "<td class=n>%.6g</td><td class=n>%s</td><td>",
                length(r->depth, s1, sizeof s1), speed(r->speed, s2, sizeof s2),
                duration(r->time, s3, sizeof s3), r->time,
                r->quoted_text[0] ? r->quoted_text : "&ndash;");
        report_html_escape(f, r->label);
        fputs("</td></tr>\n", f);
    }
    if (rep->n_rise == 0)
        fputs("<tr><td colspan=6>no rise speed given (see --rise-speed, --rise-fraction, "
              "--rise-law)</td></tr>\n",
              f);
    fputs("</table>\n", f);
}

int report_write_html(const struct seismic_report *rep, const struct report_meta *m,
                      const char *path, struct dem_error *err)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write", path);
        return 1;
    }
    const struct seismic_body *b = &rep->body;
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>", f);
    report_html_escape(f, b->name);
    fprintf(f, ": impact shaking and the Brazil-nut effect</title>\n<style>%s</style>\n"
               "</head>\n<body>\n<h1>",
            report_html_style);
    report_html_escape(f, b->name);
    fputs(": does impact shaking reach the Brazil-nut regime?</h1>\n<p class=meta>Report by "
          "<code>regolith</code> ",
          f);
    report_html_escape(f, m->version);
    fprintf(f, ", generated <time datetime=\"%s\">%s</time>, following Matsumura et al. "
               "2014 (MNRAS, &ldquo;M14&rdquo;) &sect;3.5. Command: <code>",
            m->generated, m->generated);
    report_html_escape(f, m->command);
    fputs("</code>. Tables from <code>", f);
    report_html_escape(f, m->data_dir);
    fputs("</code>. All numbers are also in <a href=\"" REPORT_JSON "\">" REPORT_JSON
          "</a>.</p>\n",
          f);
    set_banner(f, rep, m);
    fputs("<h2>Verdict</h2>\n<p class=\"verdict\" id=\"verdict\">", f);
    report_html_escape(f, rep->verdict);
    fputs("</p>\n", f);

    fputs("<figure><img src=\"" REPORT_FIG13 "\" width=1100 height=680 alt=\"critical "
          "oscillation speed against amplitude\">\n<figcaption>Figure 1 (after M14 Fig. 13). "
          "Critical oscillation speed against amplitude: the Brazil-nut effect needs v above "
          "both the grain-size condition (d<sub>s</sub> a<sub>g</sub>)<sup>1/2</sup> and the "
          "amplitude condition (A a<sub>g</sub>)<sup>1/2</sup> (solid, one colour per grain "
          "size) and below the escape speed. The dash-dot lines are the seismic speeds of "
          "disruption-level impacts; weaker impacts give any smaller speed.</figcaption>"
          "</figure>\n",
          f);
    body_table(f, rep);
    grain_table(f, rep);
    impact_table(f, rep);
    rise_table(f, rep);
    fputs("<figure><img src=\"" REPORT_FIGRISE "\" width=1100 height=620 alt=\"rise time "
          "against depth\">\n<figcaption>Figure 2. Time for an intruder buried at a given depth "
          "to reach the surface, t = depth / v<sub>rise</sub>, for each rise speed of the table; "
          "the points are M14's quoted estimates.</figcaption></figure>\n",
          f);
    fputs("<h2>Formulas</h2>\n<ul>\n"
          "<li>a<sub>g</sub> = G M / R<sup>2</sup>, v<sub>esc</sub> = (2 G M / R)<sup>1/2</sup>, "
          "G = 6.6743&times;10<sup>&minus;8</sup> cm<sup>3</sup> g<sup>&minus;1</sup> "
          "s<sup>&minus;2</sup>.</li>\n"
          "<li>Brazil-nut conditions (M14 eqs. 2&ndash;3): v &gtrsim; (d<sub>s</sub> "
          "a<sub>g</sub>)<sup>1/2</sup> (from v&#771;<sub>osc</sub> &gtrsim; 1) and v &gtrsim; "
          "(A a<sub>g</sub>)<sup>1/2</sup> (from &Gamma;&#771; &gtrsim; 1), with v &lt; "
          "v<sub>esc</sub>, so A &lt; A<sub>max</sub> = v<sub>esc</sub><sup>2</sup>/a<sub>g</sub>."
          "</li>\n"
          "<li>Impact and seismic energy (M14 eqs. 4&ndash;7, after Richardson et al. 2005): "
          "E<sub>i</sub> = (2&pi;/3) &rho;<sub>p</sub> R<sub>p</sub><sup>3</sup> "
          "v<sub>p</sub><sup>2</sup>, E<sub>s</sub> = &eta; E<sub>i</sub> = (2&pi;/3) "
          "&rho;<sub>t</sub> R<sub>t</sub><sup>3</sup> v<sub>s</sub><sup>2</sup>, so v<sub>s</sub> "
          "= (2 &eta; Q<sub>s</sub>)<sup>1/2</sup> with Q<sub>s</sub> = &frac12; "
          "(&rho;<sub>p</sub>/&rho;<sub>t</sub>)(R<sub>p</sub>/R<sub>t</sub>)<sup>3</sup> "
          "v<sub>p</sub><sup>2</sup>.</li>\n"
          "<li>Disruption threshold (M14 eq. 8): Q*<sub>D</sub> = Q<sub>0</sub> "
          "(R/cm)<sup>&alpha;</sup> + B &rho; (R/cm)<sup>&beta;</sup>; the disruption-level "
          "case sets Q<sub>s</sub> = Q*<sub>D</sub>.</li>\n"
          "<li>Rise time: depth / rise speed (M14 &sect;3.5).</li>\n</ul>\n",
          f);
    fprintf(f, "<script>%s</script>\n</body></html>\n", report_html_script);
    if (fclose(f) != 0) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write", path);
        return 1;
    }
    return 0;
}
