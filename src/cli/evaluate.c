/* evaluate.c: the evaluate command, the paper's section 6. The labelled
 * phonemes of a recording go through the engine with their measured
 * durations; the generated curves (1000 frames a second unless --fps says
 * otherwise) are interpolated linearly at the measured sample times and
 * compared with the measured curves, per parameter present and for the lip
 * opening ULH + LLH:
 *
 *   r      Pearson's correlation coefficient (null when either curve is
 *          constant over the span)
 *   RMSE   root mean square of measured minus generated, in mm
 *   bias   mean of measured minus generated, in mm
 *
 * over the samples of the span: by default from the start of the first
 * phoneme that is not a pause to the end of the last one (--span all: the
 * whole labelled time). The measured curves are first moved by their rest
 * offset (--rest, measured.h), since the generated ones start and end at
 * rest, 0. Results go out as a table (stdout or -o), JSON (--json) and an
 * SVG figure (--svg) in the manner of plot.c and the paper's Figures 5
 * and 6: measured black, generated red, a --compare-with run blue dashed,
 * the segmentation as vertical lines labelled with the phones. */
#define _POSIX_C_SOURCE 200809L
#include "measured.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define EVAL_FPS 1000
#define NCURVES (EMOLIP_NLIPS + 1) /* LO, then the seven parameters */

/* Curve c: 0 is LO, c >= 1 the parameter c - 1. */
static int curve_param(int c) { return c == 0 ? CLI_LO : c - 1; }

static const char *curve_name(int c)
{
    return c == 0 ? "LO" : emolip_lip_name(c - 1);
}

static const char *curve_title(int c)
{
    static const char *const titles[NCURVES] = {
        "LO lip opening (ULH + LLH)", "ULH upper lip height",
        "LLH lower lip height",       "JAW jaw opening",
        "LW lip width",               "UP upper lip protrusion",
        "LP lower lip protrusion",    "LC lip corners"};
    return titles[c];
}

static int curve_present(const cli_curves *m, int c)
{
    return c == 0 ? cli_curves_has_lo(m) : m->v[c - 1] != NULL;
}

/* ---- the generated curves ---- */

typedef struct generated {
    double *v[NCURVES];
    size_t n, cap;
    double fps;
} generated;

static int collect(void *ctx, const emolip_frame *f, size_t n)
{
    generated *g = ctx;
    for (size_t i = 0; i < n; i++) {
        if (g->n == g->cap) {
            g->cap = g->cap ? g->cap * 2 : 4096;
            for (int c = 0; c < NCURVES; c++)
                g->v[c] = cli_xrealloc(g->v[c], g->cap * sizeof *g->v[c]);
        }
        g->v[0][g->n] = f[i].lip[EMOLIP_LIP_ULH] + f[i].lip[EMOLIP_LIP_LLH];
        for (int p = 0; p < EMOLIP_NLIPS; p++)
            g->v[p + 1][g->n] = f[i].lip[p];
        g->n++;
    }
    return CLI_EXIT_OK;
}

static void generated_free(generated *g)
{
    for (int c = 0; c < NCURVES; c++)
        free(g->v[c]);
    memset(g, 0, sizeof *g);
}

static double generated_end(const generated *g)
{
    return g->n ? (double)(g->n - 1) / g->fps : 0;
}

static double generated_at(const generated *g, int c, double t)
{
    double x = t * g->fps;
    if (x <= 0)
        return g->v[c][0];
    size_t k = (size_t)floor(x);
    if (k + 1 >= g->n)
        return g->v[c][g->n - 1];
    double f = x - (double)k;
    return g->v[c][k] + (g->v[c][k + 1] - g->v[c][k]) * f;
}

/* ---- statistics ---- */

typedef struct stats {
    size_t n;
    double r, rmse, bias;
    double mmean, gmean, mmin, mmax, gmin, gmax;
} stats;

typedef struct run_result {
    cli_settings set;
    char label[256];
    char emotion[128];
    generated gen;
    stats st[NCURVES];
} run_result;

static void compute_stats(const cli_curves *m, const generated *g, int c,
                          size_t i0, size_t i1, stats *s)
{
    memset(s, 0, sizeof *s);
    s->r = NAN;
    int p = curve_param(c);
    double sm = 0, sg = 0;
    for (size_t i = i0; i < i1; i++) {
        double a = cli_curves_value(m, p, i), b = generated_at(g, c, m->t[i]);
        if (s->n == 0) {
            s->mmin = s->mmax = a;
            s->gmin = s->gmax = b;
        }
        s->mmin = fmin(s->mmin, a);
        s->mmax = fmax(s->mmax, a);
        s->gmin = fmin(s->gmin, b);
        s->gmax = fmax(s->gmax, b);
        sm += a;
        sg += b;
        s->n++;
    }
    if (s->n == 0) {
        s->rmse = s->bias = s->mmean = s->gmean = NAN;
        return;
    }
    s->mmean = sm / (double)s->n;
    s->gmean = sg / (double)s->n;
    double sxy = 0, sxx = 0, syy = 0, se = 0;
    for (size_t i = i0; i < i1; i++) {
        double a = cli_curves_value(m, p, i) - s->mmean;
        double b = generated_at(g, c, m->t[i]) - s->gmean;
        double e = a + s->mmean - (b + s->gmean);
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
        se += e * e;
    }
    s->rmse = sqrt(se / (double)s->n);
    s->bias = s->mmean - s->gmean;
    double tiny = 1e-12 * (double)s->n;
    if (sxx > tiny && syy > tiny) {
        s->r = sxy / sqrt(sxx * syy);
        if (s->r > 1)
            s->r = 1;
        if (s->r < -1)
            s->r = -1;
    }
}

/* ---- text output ---- */

static const char *fmt(char *buf, double x, int decimals)
{
    if (!isfinite(x))
        return "-";
    return cli_fixed(buf, x, decimals);
}

typedef struct evaluation {
    const cli_opts *o;
    const cli_engine *e;
    const cli_curves *m;
    const cli_segs *segs;
    const cli_utt *utt;
    run_result run[2];
    int nruns;
    double span_start, span_end;
    const char *span_mode;
    size_t i0, i1; /* samples compared: [i0, i1) */
    double offset[EMOLIP_NLIPS];
    char rest_how[512];
    double rest_from, rest_to;
    double duration; /* of the time axis */
} evaluation;

static void write_table(const evaluation *ev, cli_buf *b)
{
    char a1[CLI_NUMBER_MAX], a2[CLI_NUMBER_MAX], a3[CLI_NUMBER_MAX],
        a4[CLI_NUMBER_MAX], a5[CLI_NUMBER_MAX], a6[CLI_NUMBER_MAX],
        a7[CLI_NUMBER_MAX];
    const cli_opts *o = ev->o;
    cli_buf_printf(b, "# emolip evaluate: %s against %s\n",
                   cli_display_name(o->args[0]), cli_display_name(o->args[1]));
    cli_buf_printf(b, "# database %s (%s), language %s\n",
                   emolip_db_name(ev->e->db), ev->e->db_path,
                   emolip_lang_name(ev->e->lang));
    cli_buf_printf(b, "# %zu samples compared, %s to %s s (%s)\n",
                   ev->i1 - ev->i0, fmt(a1, ev->span_start, 3),
                   fmt(a2, ev->span_end, 3), ev->span_mode);
    cli_buf_printf(b, "# rest offset: %s:", ev->rest_how);
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (ev->m->v[p])
            cli_buf_printf(b, " %s %s", emolip_lip_name(p),
                           fmt(a1, ev->offset[p], 3));
    cli_buf_puts(b, " mm\n");
    for (int r = 0; r < ev->nruns; r++) {
        const run_result *rr = &ev->run[r];
        cli_buf_printf(b, "\nrun %d: %s\n", r + 1, rr->label);
        cli_buf_printf(b, "%-6s %7s %8s %9s %9s %19s %19s\n", "param", "n", "r",
                       "RMSE mm", "bias mm", "measured mm", "generated mm");
        for (int c = 0; c < NCURVES; c++) {
            if (!curve_present(ev->m, c))
                continue;
            const stats *s = &rr->st[c];
            char mr[64], gr[64];
            snprintf(mr, sizeof mr, "%s .. %s", fmt(a4, s->mmin, 2),
                     fmt(a5, s->mmax, 2));
            snprintf(gr, sizeof gr, "%s .. %s", fmt(a6, s->gmin, 2),
                     fmt(a7, s->gmax, 2));
            cli_buf_printf(b, "%-6s %7zu %8s %9s %9s %19s %19s\n", curve_name(c),
                           s->n, fmt(a1, s->r, 3), fmt(a2, s->rmse, 3),
                           fmt(a3, s->bias, 3), mr, gr);
        }
    }
}

/* ---- JSON ---- */

static void json_string(cli_buf *b, const char *s)
{
    cli_buf_puts(b, "\"");
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            cli_buf_printf(b, "\\%c", c);
        else if (c < 0x20)
            cli_buf_printf(b, "\\u%04x", c);
        else
            cli_buf_add(b, s, 1);
    }
    cli_buf_puts(b, "\"");
}

static void json_number(cli_buf *b, double x, int decimals)
{
    char num[CLI_NUMBER_MAX];
    cli_buf_puts(b, isfinite(x) ? cli_fixed(num, x, decimals) : "null");
}

static void json_settings(cli_buf *b, const run_result *rr)
{
    const cli_settings *s = &rr->set;
    cli_buf_puts(b, "\"label\": ");
    json_string(b, rr->label);
    cli_buf_puts(b, ", \"emotion\": ");
    json_string(b, rr->emotion);
    cli_buf_puts(b, ", \"tension\": ");
    json_number(b, s->tension, 4);
    cli_buf_puts(b, ", \"articulation\": ");
    json_number(b, s->articulation, 4);
    cli_buf_puts(b, ", \"rate\": ");
    if (s->rate > 0)
        json_number(b, s->rate, 4);
    else
        cli_buf_puts(b, "\"auto\"");
    cli_buf_printf(b, ", \"coarticulation\": %s",
                   s->coarticulation ? "true" : "false");
}

static void write_json(const evaluation *ev, cli_buf *b)
{
    const cli_opts *o = ev->o;
    cli_buf_puts(b, "{\n  \"generator\": ");
    char gen[64];
    snprintf(gen, sizeof gen, "emolip %s evaluate", emolip_version_string());
    json_string(b, gen);
    cli_buf_puts(b, ",\n  \"curves\": ");
    json_string(b, cli_display_name(o->args[0]));
    cli_buf_puts(b, ",\n  \"labels\": ");
    json_string(b, cli_display_name(o->args[1]));
    cli_buf_puts(b, ",\n  \"database\": ");
    json_string(b, emolip_db_name(ev->e->db));
    cli_buf_puts(b, ",\n  \"language\": ");
    json_string(b, emolip_lang_name(ev->e->lang));
    cli_buf_printf(b, ",\n  \"fps\": %d", (int)ev->run[0].gen.fps);
    cli_buf_puts(b, ",\n  \"span\": {\"mode\": ");
    json_string(b, ev->span_mode);
    cli_buf_puts(b, ", \"start\": ");
    json_number(b, ev->span_start, 6);
    cli_buf_puts(b, ", \"end\": ");
    json_number(b, ev->span_end, 6);
    cli_buf_printf(b, ", \"samples\": %zu}", ev->i1 - ev->i0);
    cli_buf_puts(b, ",\n  \"rest\": {\"how\": ");
    json_string(b, ev->rest_how);
    cli_buf_puts(b, ", \"start\": ");
    json_number(b, ev->rest_from, 6);
    cli_buf_puts(b, ", \"end\": ");
    json_number(b, ev->rest_to, 6);
    cli_buf_puts(b, ", \"offset\": {");
    int first = 1;
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (ev->m->v[p]) {
            cli_buf_printf(b, "%s\"%s\": ", first ? "" : ", ", emolip_lip_name(p));
            json_number(b, ev->offset[p], 6);
            first = 0;
        }
    cli_buf_puts(b, "}}");
    cli_buf_puts(b, ",\n  \"parameters\": [");
    first = 1;
    for (int c = 0; c < NCURVES; c++)
        if (curve_present(ev->m, c)) {
            cli_buf_printf(b, "%s\"%s\"", first ? "" : ", ", curve_name(c));
            first = 0;
        }
    cli_buf_puts(b, "],\n  \"runs\": [");
    for (int r = 0; r < ev->nruns; r++) {
        const run_result *rr = &ev->run[r];
        cli_buf_printf(b, "%s\n    {", r ? "," : "");
        json_settings(b, rr);
        cli_buf_puts(b, ",\n     \"results\": {");
        first = 1;
        for (int c = 0; c < NCURVES; c++) {
            if (!curve_present(ev->m, c))
                continue;
            const stats *s = &rr->st[c];
            cli_buf_printf(b, "%s\n       \"%s\": {\"n\": %zu, \"r\": ",
                           first ? "" : ",", curve_name(c), s->n);
            json_number(b, s->r, 6);
            struct {
                const char *key;
                double v;
            } f[] = {{"rmse", s->rmse},          {"bias", s->bias},
                     {"measured_mean", s->mmean}, {"generated_mean", s->gmean},
                     {"measured_min", s->mmin},   {"measured_max", s->mmax},
                     {"generated_min", s->gmin},  {"generated_max", s->gmax}};
            for (size_t k = 0; k < sizeof f / sizeof f[0]; k++) {
                cli_buf_printf(b, ", \"%s\": ", f[k].key);
                json_number(b, f[k].v, 6);
            }
            cli_buf_puts(b, "}");
            first = 0;
        }
        cli_buf_puts(b, "}}");
    }
    cli_buf_puts(b, "\n  ]\n}\n");
}

/* ---- SVG ---- */

enum {
    WIDTH = 960,
    LEFT = 78,
    RIGHT = 24,
    TOP = 110, /* title, legend, phoneme labels */
    PANEL = 130,
    GAP = 30,
    BOTTOM = 52
};

typedef struct axis {
    double lo, hi, step;
} axis;

typedef struct figure {
    cli_buf svg;
    const evaluation *ev;
    int curve[NCURVES]; /* the curves drawn, in panel order */
    int ncurves;
    axis ax[NCURVES];
} figure;

static double nice_step(double range, int n)
{
    double raw = range / n;
    double mag = pow(10.0, floor(log10(raw)));
    double m = raw / mag;
    return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * mag;
}

static int step_decimals(double step)
{
    int d = (int)-floor(log10(step) + 1e-9);
    return d < 0 ? 0 : d;
}

static double x_of(const figure *f, double t)
{
    double d = f->ev->duration;
    return LEFT + (WIDTH - LEFT - RIGHT) * (d > 0 ? t / d : 0);
}

static double panel_top(int k) { return TOP + k * (PANEL + GAP); }

static double y_of(const figure *f, int k, double v)
{
    const axis *a = &f->ax[k];
    return panel_top(k) + PANEL * (a->hi - v) / (a->hi - a->lo);
}

static const char *num(char *buf, double x) { return cli_fixed(buf, x, 2); }


static void draw_text(figure *f, double x, double y, const char *cls,
                      const char *anchor, const char *text)
{
    cli_svg_text(&f->svg, x, y, cls, anchor, text);
}

static void draw_line(figure *f, const char *cls, double x1, double y1,
                      double x2, double y2)
{
    cli_svg_line(&f->svg, cls, x1, y1, x2, y2);
}

static const char *const run_colour[2] = {"#d62728", "#1f77b4"};

/* The value axis of curve c over what is drawn, always showing 0. */
static axis value_axis(const evaluation *ev, int c)
{
    double lo = 0, hi = 0;
    int p = curve_param(c);
    for (size_t i = 0; i < ev->m->n; i++) {
        if (ev->m->t[i] > ev->duration)
            break;
        double v = cli_curves_value(ev->m, p, i);
        lo = fmin(lo, v);
        hi = fmax(hi, v);
    }
    for (int r = 0; r < ev->nruns; r++)
        for (size_t i = 0; i < ev->run[r].gen.n; i++) {
            lo = fmin(lo, ev->run[r].gen.v[c][i]);
            hi = fmax(hi, ev->run[r].gen.v[c][i]);
        }
    if (hi - lo < 1.0) {
        double mid = (hi + lo) / 2;
        lo = mid - 0.5;
        hi = mid + 0.5;
    }
    axis a;
    a.step = nice_step(hi - lo, 4);
    a.lo = floor(lo / a.step) * a.step;
    a.hi = ceil(hi / a.step) * a.step;
    return a;
}

static void draw_header(figure *f, int height, const char *title)
{
    cli_buf_printf(&f->svg,
                   "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                   "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" "
                   "height=\"%d\" viewBox=\"0 0 %d %d\" "
                   "font-family=\"Helvetica, Arial, sans-serif\" "
                   "font-size=\"11\">\n",
                   WIDTH, height, WIDTH, height);
    cli_buf_puts(&f->svg,
                 "<style>\n"
                 ".frame{fill:none;stroke:#444;stroke-width:1}\n"
                 ".grid{stroke:#ddd;stroke-width:0.6}\n"
                 ".zero{stroke:#999;stroke-width:0.8;stroke-dasharray:2 2}\n"
                 ".tick{stroke:#444;stroke-width:1}\n"
                 ".segment{stroke:#bbb;stroke-width:0.8}\n"
                 ".span{fill:#f3f3f3;stroke:none}\n"
                 ".curve{fill:none;stroke-width:1.6;stroke-linejoin:round}\n"
                 ".phoneme{font-size:12px;fill:#222}\n"
                 ".title{font-size:15px;font-weight:bold}\n"
                 ".panel-title{font-size:11px;fill:#333}\n"
                 ".score{font-size:11px;fill:#333}\n"
                 "</style>\n"
                 "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    draw_text(f, WIDTH / 2.0, 22, "title", "middle", title);
}

static void draw_legend(figure *f)
{
    const evaluation *ev = f->ev;
    char a[CLI_NUMBER_MAX], b[CLI_NUMBER_MAX];
    cli_buf_puts(&f->svg, "<g class=\"legend\">\n");
    double x = LEFT;
    char label[800];
    for (int r = -1; r < ev->nruns; r++) {
        const char *colour = r < 0 ? "#000000" : run_colour[r];
        if (r < 0)
            snprintf(label, sizeof label, "measured (minus the rest offset)");
        else
            snprintf(label, sizeof label, "generated: %s", ev->run[r].label);
        cli_buf_printf(&f->svg, "<line x1=\"%s\" y1=\"44\" x2=\"%s\" y2=\"44\" "
                       "stroke=\"%s\" stroke-width=\"1.6\"%s/>\n", num(a, x),
                       num(b, x + 30), colour,
                       r == 1 ? " stroke-dasharray=\"6 4\"" : "");
        draw_text(f, x + 36, 48, "legend-label", "start", label);
        x += 60 + 6.5 * (double)strlen(label);
    }
    char a1[CLI_NUMBER_MAX], a2[CLI_NUMBER_MAX];
    snprintf(label, sizeof label, "shaded: the span compared (%s to %s s); rest "
             "offset: %s", cli_fixed(a1, ev->span_start, 2),
             cli_fixed(a2, ev->span_end, 2), ev->rest_how);
    draw_text(f, LEFT, 64, "legend-note", "start", label);
    cli_buf_puts(&f->svg, "</g>\n");
}

static void draw_segmentation(figure *f)
{
    const cli_utt *u = f->ev->utt;
    double bottom = panel_top(f->ncurves - 1) + PANEL;
    int64_t ticks = 0;
    int row = 0;
    draw_line(f, "segment", x_of(f, 0), TOP - 4, x_of(f, 0), bottom);
    for (size_t i = 0; i < u->n; i++) {
        const cli_phone *ph = &u->phone[i];
        double t0 = (double)ticks / CLI_TICKS_PER_SECOND;
        ticks += ph->ticks;
        double t1 = (double)ticks / CLI_TICKS_PER_SECOND;
        double x0 = x_of(f, t0), x1 = x_of(f, t1);
        draw_line(f, "segment", x1, TOP - 4, x1, bottom);
        row = x1 - x0 < 22 ? !row : 0;
        draw_text(f, (x0 + x1) / 2, TOP - 10 - 14 * row, "phoneme", "middle",
                  *ph->symbol ? ph->symbol : "_");
    }
}

static void draw_panel(figure *f, int k)
{
    const evaluation *ev = f->ev;
    int c = f->curve[k];
    const axis *a = &f->ax[k];
    double top = panel_top(k), x0 = x_of(f, 0), x1 = x_of(f, ev->duration);
    char s1[CLI_NUMBER_MAX], s2[CLI_NUMBER_MAX], s3[CLI_NUMBER_MAX],
        s4[CLI_NUMBER_MAX];
    cli_buf_printf(&f->svg, "<rect class=\"span\" x=\"%s\" y=\"%s\" "
                   "width=\"%s\" height=\"%s\"/>\n",
                   num(s1, x_of(f, ev->span_start)), num(s2, top),
                   num(s3, x_of(f, ev->span_end) - x_of(f, ev->span_start)),
                   num(s4, (double)PANEL));
    int dec = step_decimals(a->step);
    for (double v = a->lo; v <= a->hi + a->step * 1e-6; v += a->step) {
        double y = y_of(f, k, v);
        int zero = fabs(v) < a->step * 1e-6;
        draw_line(f, zero ? "zero" : "grid", x0, y, x1, y);
        draw_line(f, "tick", x0 - 4, y, x0, y);
        draw_text(f, x0 - 7, y + 4, "value", "end",
                  cli_fixed(s1, zero ? 0 : v, dec));
    }
    cli_buf_printf(&f->svg, "<rect class=\"frame\" x=\"%s\" y=\"%s\" "
                   "width=\"%s\" height=\"%s\"/>\n", num(s1, x0), num(s2, top),
                   num(s3, x1 - x0), num(s4, (double)PANEL));
    char title[128];
    snprintf(title, sizeof title, "%s, mm", curve_title(c));
    draw_text(f, x0 + 6, top + 13, "panel-title", "start", title);
    cli_buf score = {0};
    for (int r = 0; r < ev->nruns; r++) {
        const stats *s = &ev->run[r].st[c];
        cli_buf_printf(&score, "%s%s r %s, RMSE %s mm", r ? "; " : "",
                       r ? "dashed" : "generated", fmt(s1, s->r, 3),
                       fmt(s2, s->rmse, 2));
    }
    draw_text(f, x1 - 6, top + 13, "score", "end", score.data ? score.data : "");
    cli_buf_free(&score);
}

/* One polyline of at most about 1000 points (the plot is 858 px wide). */
static void draw_path(figure *f, int k, const char *cls, const char *run,
                      const char *colour, int dashed, const double *t,
                      const double *v, size_t n, double fps,
                      const cli_curves *m, int p)
{
    char a[CLI_NUMBER_MAX], b[CLI_NUMBER_MAX];
    cli_buf_printf(&f->svg, "<path class=\"curve %s\" data-param=\"%s\" "
                   "data-run=\"%s\" stroke=\"%s\"%s d=\"", cls,
                   curve_name(f->curve[k]), run, colour,
                   dashed ? " stroke-dasharray=\"6 4\"" : "");
    size_t step = n > 1000 ? (n + 999) / 1000 : 1;
    int started = 0;
    for (size_t i = 0; i < n; i += step) {
        double ti = t ? t[i] : (double)i / fps;
        if (ti > f->ev->duration)
            break;
        double vi = m ? cli_curves_value(m, p, i) : v[i];
        cli_buf_printf(&f->svg, "%s%s %s", started ? " L" : "M",
                       num(a, x_of(f, ti)), num(b, y_of(f, k, vi)));
        started = 1;
    }
    cli_buf_puts(&f->svg, "\"/>\n");
}

static void draw_time_axis(figure *f)
{
    double d = f->ev->duration;
    double bottom = panel_top(f->ncurves - 1) + PANEL;
    double step = nice_step(d > 0 ? d : 1, 10);
    int dec = step_decimals(step);
    char label[CLI_NUMBER_MAX];
    for (double t = 0; t <= d + step * 1e-6; t += step) {
        double x = x_of(f, t);
        draw_line(f, "tick", x, bottom, x, bottom + 5);
        draw_text(f, x, bottom + 18, "time", "middle", cli_fixed(label, t, dec));
    }
    draw_text(f, (x_of(f, 0) + x_of(f, d)) / 2, bottom + 40, "axis-title",
              "middle", "time (s)");
}

static void write_svg(const evaluation *ev, cli_buf *out)
{
    figure f;
    memset(&f, 0, sizeof f);
    f.ev = ev;
    for (int c = 0; c < NCURVES; c++)
        if (curve_present(ev->m, c))
            f.curve[f.ncurves++] = c;
    for (int k = 0; k < f.ncurves; k++)
        f.ax[k] = value_axis(ev, f.curve[k]);
    int height = TOP + f.ncurves * (PANEL + GAP) - GAP + BOTTOM;
    char title[600];
    if (ev->o->title)
        snprintf(title, sizeof title, "%s", ev->o->title);
    else
        snprintf(title, sizeof title, "Measured and generated: %s, %s",
                 cli_basename(cli_display_name(ev->o->args[0])),
                 cli_basename(cli_display_name(ev->o->args[1])));
    draw_header(&f, height, title);
    draw_legend(&f);
    for (int k = 0; k < f.ncurves; k++)
        draw_panel(&f, k);
    draw_segmentation(&f);
    draw_time_axis(&f);
    for (int k = 0; k < f.ncurves; k++) {
        int c = f.curve[k];
        draw_path(&f, k, "measured", "measured", "#000000", 0, ev->m->t, NULL,
                  ev->m->n, 0, ev->m, curve_param(c));
        for (int r = 0; r < ev->nruns; r++) {
            char run[16];
            snprintf(run, sizeof run, "%d", r + 1);
            const generated *g = &ev->run[r].gen;
            draw_path(&f, k, "generated", run, run_colour[r], r == 1, NULL,
                      g->v[c], g->n, g->fps, NULL, 0);
        }
    }
    cli_buf_puts(&f.svg, "</svg>\n");
    *out = f.svg;
}

/* ---- files ---- */

static int write_text(const char *path, const cli_buf *text)
{
    int to_stdout = !path || strcmp(path, "-") == 0;
    FILE *f = to_stdout ? stdout : fopen(path, "wb");
    if (!f)
        return cli_error(CLI_EXIT_FAIL, "%s: %s", path, strerror(errno));
    int ok = fwrite(text->data, 1, text->len, f) == text->len;
    ok = (to_stdout ? fflush(f) : fclose(f)) == 0 && ok;
    if (!ok) {
        int rc = cli_error(CLI_EXIT_FAIL, "%s: write error: %s",
                           to_stdout ? "<stdout>" : path, strerror(errno));
        if (!to_stdout)
            remove(path);
        return rc;
    }
    return CLI_EXIT_OK;
}

/* ---- the command ---- */

static int generate(const cli_engine *e, run_result *rr, int fps,
                    const cli_utt *u)
{
    cli_run run;
    rr->gen.fps = fps;
    cli_sink sink = {collect, NULL, &rr->gen};
    int rc = cli_run_start(&run, e, &rr->set, fps, sink);
    if (rc != CLI_EXIT_OK)
        return rc;
    snprintf(rr->emotion, sizeof rr->emotion, "%s", cli_run_emotion_name(&run));
    rc = cli_run_push(&run, u);
    if (rc == CLI_EXIT_OK)
        rc = cli_run_finish(&run);
    cli_run_free(&run);
    if (rc == CLI_EXIT_OK && rr->gen.n == 0)
        rc = cli_error(CLI_EXIT_USAGE, "%s: nothing to generate", u->source);
    return rc;
}

static int choose_span(evaluation *ev)
{
    const char *mode = ev->o->span ? ev->o->span : "speech";
    double end = cli_utt_seconds(ev->utt);
    ev->span_start = 0;
    ev->span_end = end;
    if (cli_strcasecmp(mode, "all") == 0) {
        ev->span_mode = "all";
    } else if (cli_strcasecmp(mode, "speech") == 0) {
        ev->span_mode = "speech";
        int found = 0;
        for (size_t i = 0; i < ev->segs->n; i++) {
            const cli_seg *g = &ev->segs->s[i];
            if (g->kind == EMOLIP_KIND_PAUSE)
                continue;
            if (!found)
                ev->span_start = g->start;
            ev->span_end = g->end;
            found = 1;
        }
        if (!found)
            ev->span_mode = "all (no phoneme but pauses)";
    } else {
        return cli_error(CLI_EXIT_USAGE, "--span: '%s' is not speech or all",
                         mode);
    }
    double gen_end = generated_end(&ev->run[0].gen);
    if (ev->span_end > gen_end)
        ev->span_end = gen_end;
    ev->i0 = cli_curves_find(ev->m, ev->span_start);
    ev->i1 = ev->i0;
    while (ev->i1 < ev->m->n && ev->m->t[ev->i1] <= ev->span_end)
        ev->i1++;
    if (ev->i1 - ev->i0 < 2)
        return cli_error(CLI_EXIT_USAGE, "%s: fewer than two samples between "
                         "%.3f and %.3f s (do the labels and the curves share "
                         "their time?)", ev->m->source, ev->span_start,
                         ev->span_end);
    return CLI_EXIT_OK;
}

int cli_cmd_evaluate(const cli_opts *o)
{
    if (o->nargs != 2)
        return cli_error(CLI_EXIT_USAGE, "evaluate: give CURVES LABELS (the "
                         "measured curves and their phone labels); try "
                         "'emolip evaluate --help'");
    cli_rest rest;
    int rc = cli_rest_parse(&rest, o->rest, CLI_REST_AUTO);
    if (rc != CLI_EXIT_OK)
        return rc;
    evaluation *ev = calloc(1, sizeof *ev);
    if (!ev)
        return cli_error(CLI_EXIT_FAIL, "out of memory");
    ev->o = o;
    cli_engine e;
    cli_curves m = {0};
    cli_utt u = {0};
    cli_segs segs = {0};
    rc = cli_engine_open(&e, o);
    if (rc != CLI_EXIT_OK) {
        free(ev);
        return rc;
    }
    ev->e = &e;
    ev->m = &m;
    ev->utt = &u;
    ev->segs = &segs;
    rc = cli_curves_load(&m, o->args[0]);
    if (rc == CLI_EXIT_OK)
        rc = cli_load_phonemes(&u, o->args[1], o->in_format, o->tier);
    if (rc == CLI_EXIT_OK)
        rc = cli_segments(&segs, &u, e.lang, e.db);
    if (rc == CLI_EXIT_OK)
        rc = cli_rest_offsets(&rest, &m, &segs, ev->offset, ev->rest_how,
                              sizeof ev->rest_how, &ev->rest_from, &ev->rest_to);
    if (rc == CLI_EXIT_OK)
        cli_curves_shift(&m, ev->offset);

    int fps = o->fps_given ? o->fps : EVAL_FPS;
    ev->nruns = o->compare_with ? 2 : 1;
    ev->run[0].set = o->set;
    ev->run[1].set = o->set;
    if (rc == CLI_EXIT_OK && o->compare_with)
        rc = cli_parse_settings(&ev->run[1].set, o->compare_with);
    for (int r = 0; r < ev->nruns && rc == CLI_EXIT_OK; r++) {
        cli_describe_settings(&ev->run[r].set, ev->run[r].label,
                              sizeof ev->run[r].label);
        rc = generate(&e, &ev->run[r], fps, &u);
    }
    if (rc == CLI_EXIT_OK)
        rc = choose_span(ev);
    if (rc == CLI_EXIT_OK) {
        ev->duration = cli_utt_seconds(&u);
        if (m.t[m.n - 1] > ev->duration)
            ev->duration = m.t[m.n - 1];
        for (int r = 0; r < ev->nruns; r++)
            for (int c = 0; c < NCURVES; c++)
                if (curve_present(&m, c))
                    compute_stats(&m, &ev->run[r].gen, c, ev->i0, ev->i1,
                                  &ev->run[r].st[c]);
        cli_buf text = {0};
        write_table(ev, &text);
        rc = write_text(o->output, &text);
        cli_buf_free(&text);
    }
    if (rc == CLI_EXIT_OK && o->json) {
        cli_buf text = {0};
        write_json(ev, &text);
        rc = write_text(o->json, &text);
        cli_buf_free(&text);
    }
    if (rc == CLI_EXIT_OK && o->svg) {
        cli_buf text = {0};
        write_svg(ev, &text);
        rc = write_text(o->svg, &text);
        cli_buf_free(&text);
    }
    for (int r = 0; r < 2; r++)
        generated_free(&ev->run[r].gen);
    cli_segs_free(&segs);
    cli_utt_free(&u);
    cli_curves_free(&m);
    cli_engine_close(&e);
    free(ev);
    return rc;
}
