/* builddb.c: the build-db command. A viseme database from measured curves
 * and their phone labels, as the paper's section 3 builds one from 'VCV
 * recordings:
 *
 *   vowel      per parameter the apex P1 (the turning point of the curve
 *              farthest from rest within the vowel), its time t1 as a
 *              fraction of the vowel, and P2, P3 the values halfway in time
 *              between the vowel's start and the apex and between the apex
 *              and the vowel's end; stressed or unstressed as the table
 *              says, else the first vowel of a 'VCV item stressed and the
 *              others unstressed (continuous speech: stressed)
 *   consonant  per parameter its turning point (the most prominent one
 *              against the chord joining the curve's values at the
 *              consonant's edges; a curve passing straight through gives
 *              its value at the consonant's middle), grouped by vowel
 *              context: the symmetric V of a VCV item, or in continuous
 *              speech the nearest vowel of the same stretch
 *   durations  mean per vowel and stress, per consonant (every context)
 *
 * Tokens of one viseme and slot are averaged. What no recording covers is
 * filled (see fill_* below and docs/EVALUATION.md) and listed in the
 * coverage report and in the database's provenance. The viseme and rules
 * sections are copied from the template database (--merge, else --base),
 * so that the result is a complete database in data/FORMAT.md's format; it
 * is loaded through the library before it is written. */
#define _POSIX_C_SOURCE 200809L
#include "measured.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MAX_VISEMES 64
#define MAX_CONTEXTS 8
#define SCALE_MIN 0.2
#define SCALE_MAX 5.0

enum { STYLE_AUTO, STYLE_VCV, STYLE_CONTINUOUS };

/* Sums over the tokens of one vowel in one stress. */
typedef struct vowel_acc {
    int n[EMOLIP_NLIPS];
    double t1[EMOLIP_NLIPS], p1[EMOLIP_NLIPS], p2[EMOLIP_NLIPS],
        p3[EMOLIP_NLIPS];
    int ndur;
    double dur;
} vowel_acc;

/* Sums over the tokens of one consonant in one context. */
typedef struct cons_acc {
    int n[EMOLIP_NLIPS];
    double time[EMOLIP_NLIPS], value[EMOLIP_NLIPS];
} cons_acc;

/* The final targets of one emotion. */
typedef struct vowel_out {
    double t1[EMOLIP_NLIPS], p[3][EMOLIP_NLIPS]; /* P1, P2, P3 */
    double dur;
    int fill; /* FILL_* */
} vowel_out;

typedef struct cons_out {
    double time[MAX_CONTEXTS][EMOLIP_NLIPS], value[MAX_CONTEXTS][EMOLIP_NLIPS];
    int fill[MAX_CONTEXTS];
    double dur;
    int dur_measured;
} cons_out;

enum {
    FILL_NONE = 0,     /* measured */
    FILL_OTHER,        /* vowel: the other stress; consonant: other contexts */
    FILL_BASE          /* the base database, scaled to the speaker */
};

typedef struct build {
    const emolip_db *tpl;  /* visemes and rules of the result */
    const emolip_db *base; /* what fills the gaps */
    int base_emotion;      /* the emotion of base used for filling */
    int emotion;
    int nvis, nctx;
    int ctx_viseme[MAX_CONTEXTS];
    int base_vis[MAX_VISEMES];
    int base_ctx[MAX_CONTEXTS];
    int present[EMOLIP_NLIPS];
    vowel_acc vowel[MAX_VISEMES][2];
    cons_acc cons[MAX_VISEMES][MAX_CONTEXTS];
    int cons_ndur[MAX_VISEMES];
    double cons_dur[MAX_VISEMES];
    vowel_out vout[MAX_VISEMES][2];
    cons_out cout[MAX_VISEMES];
    double scale[EMOLIP_NLIPS];
    double dur_scale;
    /* report */
    size_t files_vcv, files_continuous;
    size_t used_vowels, used_consonants;
    size_t skip_fallback, skip_short, skip_outside, skip_context;
    cli_buf sources; /* "a.csv + a.lab (vcv), ..." */
} build;

/* ---- extraction ---- */

/* A turning point of v over the samples [i0, i1]: a run of equal samples
 * whose neighbours inside the interval are both lower (a maximum) or both
 * higher (a minimum). A single-sample extremum is refined by the parabola
 * through it and its neighbours. Returns the number found (at most cap). */
typedef struct turn {
    double t, v;
    int max;
} turn;

static void refine(const double *t, const double *v, size_t i, turn *out)
{
    double a = t[i - 1] - t[i], b = t[i + 1] - t[i];
    double u = v[i - 1] - v[i], w = v[i + 1] - v[i];
    double q = (w * a - u * b) / (a * b * (b - a));
    out->t = t[i];
    out->v = v[i];
    if (q == 0 || !isfinite(q))
        return;
    double p = (u - q * a * a) / a;
    double x = -p / (2 * q);
    if (x >= a && x <= b) {
        out->t = t[i] + x;
        out->v = v[i] - p * p / (4 * q);
    }
}

static size_t turning_points(const double *t, const double *v, size_t i0,
                             size_t i1, turn *out, size_t cap)
{
    size_t n = 0;
    size_t i = i0 + 1;
    while (i < i1) {
        size_t j = i;
        while (j + 1 <= i1 && v[j + 1] == v[i])
            j++;
        if (j >= i1)
            break;
        double left = v[i - 1], right = v[j + 1];
        int is_max = v[i] > left && v[i] > right;
        int is_min = v[i] < left && v[i] < right;
        if ((is_max || is_min) && n < cap) {
            turn *tp = &out[n++];
            tp->max = is_max;
            if (i == j) {
                refine(t, v, i, tp);
            } else {
                tp->t = (t[i] + t[j]) / 2;
                tp->v = v[i];
            }
        }
        i = j + 1;
    }
    return n;
}

#define MAX_TURNS 1024

typedef struct vowel_token {
    double t1, p1, p2, p3;
} vowel_token;

/* The apex: of the turning points away from rest (a maximum above 0, a
 * minimum below), the farthest from rest; else of all turning points the
 * farthest from rest; else the sample farthest from rest. */
static void extract_vowel(const cli_curves *c, int p, size_t i0, size_t i1,
                          double start, double end, vowel_token *out)
{
    turn turns[MAX_TURNS];
    const double *t = c->t, *v = c->v[p];
    size_t n = turning_points(t, v, i0, i1, turns, MAX_TURNS);
    int best = -1;
    for (int pass = 0; pass < 2 && best < 0; pass++)
        for (size_t k = 0; k < n; k++) {
            int away = (turns[k].max && turns[k].v > 0) ||
                       (!turns[k].max && turns[k].v < 0);
            if ((pass == 0 && !away))
                continue;
            if (best < 0 || fabs(turns[k].v) > fabs(turns[best].v))
                best = (int)k;
        }
    double ta, va;
    if (best >= 0) {
        ta = turns[best].t;
        va = turns[best].v;
    } else {
        size_t k = i0;
        for (size_t i = i0; i <= i1; i++)
            if (fabs(v[i]) > fabs(v[k]))
                k = i;
        ta = t[k];
        va = v[k];
    }
    double d = end - start;
    double f = (ta - start) / d;
    if (f < 0.01)
        f = 0.01;
    if (f > 0.99)
        f = 0.99;
    ta = start + f * d;
    out->t1 = f;
    out->p1 = va;
    out->p2 = cli_curves_at(c, p, start + (ta - start) / 2);
    out->p3 = cli_curves_at(c, p, ta + (end - ta) / 2);
}

/* The consonant's target: the turning point farthest from the chord
 * joining the curve at the consonant's edges; without one, the value at
 * the consonant's middle. *time is a fraction of the consonant. */
static void extract_consonant(const cli_curves *c, int p, size_t i0, size_t i1,
                              double start, double end, double *time,
                              double *value)
{
    turn turns[MAX_TURNS];
    size_t n = turning_points(c->t, c->v[p], i0, i1, turns, MAX_TURNS);
    double vs = cli_curves_at(c, p, start), ve = cli_curves_at(c, p, end);
    double d = end - start;
    int best = -1;
    double best_prom = 0;
    for (size_t k = 0; k < n; k++) {
        double chord = vs + (ve - vs) * (turns[k].t - start) / d;
        double prom = fabs(turns[k].v - chord);
        if (best < 0 || prom > best_prom) {
            best = (int)k;
            best_prom = prom;
        }
    }
    if (best < 0) {
        *time = 0.5;
        *value = cli_curves_at(c, p, start + d / 2);
        return;
    }
    double f = (turns[best].t - start) / d;
    *time = f < 0 ? 0 : f > 1 ? 1 : f;
    *value = turns[best].v;
}

/* ---- the recordings ---- */

static int context_of_vowel(const build *b, int viseme)
{
    for (int k = 0; k < b->nctx; k++)
        if (b->ctx_viseme[k] == viseme)
            return k;
    return -1;
}

/* Samples of [start, end]: 1 with *i0, *i1 when the segment lies within
 * the recording and holds at least 3 samples; else 0 (counted). */
static int samples_of(build *b, const cli_curves *c, const cli_seg *g,
                      size_t *i0, size_t *i1)
{
    double half = 0.5 * (c->t[c->n - 1] - c->t[0]) / (double)(c->n - 1);
    if (g->start < c->t[0] - half || g->end > c->t[c->n - 1] + half) {
        b->skip_outside++;
        return 0;
    }
    size_t a = cli_curves_find(c, g->start), z = cli_curves_find(c, g->end);
    if (z >= c->n || c->t[z] > g->end)
        z = z ? z - 1 : 0;
    if (a >= c->n || z < a || z - a + 1 < 3) {
        b->skip_short++;
        return 0;
    }
    *i0 = a;
    *i1 = z;
    return 1;
}

static void add_vowel(build *b, const cli_curves *c, const cli_seg *g,
                      int slot)
{
    size_t i0, i1;
    if (g->source != EMOLIP_SOURCE_TABLE) {
        b->skip_fallback++;
        return;
    }
    if (!samples_of(b, c, g, &i0, &i1))
        return;
    vowel_acc *a = &b->vowel[g->viseme][slot];
    for (int p = 0; p < EMOLIP_NLIPS; p++) {
        if (!c->v[p])
            continue;
        vowel_token tok;
        extract_vowel(c, p, i0, i1, g->start, g->end, &tok);
        a->n[p]++;
        a->t1[p] += tok.t1;
        a->p1[p] += tok.p1;
        a->p2[p] += tok.p2;
        a->p3[p] += tok.p3;
    }
    a->ndur++;
    a->dur += g->end - g->start;
    b->used_vowels++;
}

static void add_consonant(build *b, const cli_curves *c, const cli_seg *g,
                          int ctx)
{
    size_t i0, i1;
    if (g->source != EMOLIP_SOURCE_TABLE) {
        b->skip_fallback++;
        return;
    }
    if (ctx < 0) {
        b->skip_context++;
        return;
    }
    if (!samples_of(b, c, g, &i0, &i1))
        return;
    cons_acc *a = &b->cons[g->viseme][ctx];
    for (int p = 0; p < EMOLIP_NLIPS; p++) {
        if (!c->v[p])
            continue;
        double time, value;
        extract_consonant(c, p, i0, i1, g->start, g->end, &time, &value);
        a->n[p]++;
        a->time[p] += time;
        a->value[p] += value;
    }
    b->cons_ndur[g->viseme]++;
    b->cons_dur[g->viseme] += g->end - g->start;
    b->used_consonants++;
}

/* A stretch: the segments [s, e) between pauses. */
static int stretch_is_vcv(const cli_seg *g, size_t n)
{
    return n == 3 && g[0].kind == EMOLIP_KIND_VOWEL &&
           g[1].kind == EMOLIP_KIND_CONSONANT && g[2].kind == EMOLIP_KIND_VOWEL;
}

static int file_is_vcv(const cli_segs *segs)
{
    size_t i = 0, stretches = 0;
    while (i < segs->n) {
        if (segs->s[i].kind == EMOLIP_KIND_PAUSE) {
            i++;
            continue;
        }
        size_t j = i;
        while (j < segs->n && segs->s[j].kind != EMOLIP_KIND_PAUSE)
            j++;
        if (!stretch_is_vcv(&segs->s[i], j - i))
            return 0;
        stretches++;
        i = j;
    }
    return stretches > 0;
}

/* Continuous speech: the vowel of the stretch nearest in time to the
 * consonant's middle (distance to the vowel's interval), among the vowels
 * that are contexts; a tie goes to the vowel after. */
static int nearest_context(const build *b, const cli_seg *g, size_t n,
                           size_t ci)
{
    double mid = (g[ci].start + g[ci].end) / 2;
    int best = -1;
    double best_d = 0;
    for (size_t k = 0; k < n; k++) {
        if (g[k].kind != EMOLIP_KIND_VOWEL || g[k].viseme < 0)
            continue;
        int ctx = context_of_vowel(b, g[k].viseme);
        if (ctx < 0)
            continue;
        double d = mid < g[k].start ? g[k].start - mid
                   : mid > g[k].end ? mid - g[k].end : 0;
        if (best < 0 || d < best_d || (d == best_d && k > ci)) {
            best = ctx;
            best_d = d;
        }
    }
    return best;
}

static void add_stretch(build *b, const cli_curves *c, const cli_seg *g,
                        size_t n, int vcv)
{
    int first_vowel = 1;
    int vcv_ctx = -1;
    if (vcv && stretch_is_vcv(g, n) && g[0].viseme == g[2].viseme)
        vcv_ctx = context_of_vowel(b, g[0].viseme);
    for (size_t k = 0; k < n; k++) {
        if (g[k].kind == EMOLIP_KIND_VOWEL) {
            int slot = g[k].stress >= 0 ? g[k].stress
                       : vcv            ? first_vowel
                                        : 1;
            first_vowel = 0;
            add_vowel(b, c, &g[k], slot);
        } else if (g[k].kind == EMOLIP_KIND_CONSONANT) {
            int ctx = vcv ? vcv_ctx : nearest_context(b, g, n, k);
            add_consonant(b, c, &g[k], ctx);
        }
    }
}

static int add_recording(build *b, const cli_opts *o, const emolip_lang *lang,
                         const cli_rest *rest, int style, const char *curves,
                         const char *labels)
{
    cli_curves c;
    int rc = cli_curves_load(&c, curves);
    if (rc != CLI_EXIT_OK)
        return rc;
    cli_utt u = {0};
    rc = cli_load_phonemes(&u, labels, o->in_format, o->tier);
    cli_segs segs = {0};
    if (rc == CLI_EXIT_OK)
        rc = cli_segments(&segs, &u, lang, b->tpl);
    double offset[EMOLIP_NLIPS], from, to;
    char how[512];
    if (rc == CLI_EXIT_OK)
        rc = cli_rest_offsets(rest, &c, &segs, offset, how, sizeof how, &from,
                              &to);
    if (rc == CLI_EXIT_OK) {
        cli_curves_shift(&c, offset);
        for (int p = 0; p < EMOLIP_NLIPS; p++)
            if (c.v[p])
                b->present[p] = 1;
        int vcv = style == STYLE_VCV ||
                  (style == STYLE_AUTO && file_is_vcv(&segs));
        if (vcv)
            b->files_vcv++;
        else
            b->files_continuous++;
        if (vcv && !file_is_vcv(&segs))
            cli_warning("%s: not every stretch between pauses is a VCV item; "
                        "consonants outside symmetric VCV items are not used",
                        cli_display_name(labels));
        size_t i = 0;
        while (i < segs.n) {
            if (segs.s[i].kind == EMOLIP_KIND_PAUSE) {
                i++;
                continue;
            }
            size_t j = i;
            while (j < segs.n && segs.s[j].kind != EMOLIP_KIND_PAUSE)
                j++;
            add_stretch(b, &c, &segs.s[i], j - i, vcv);
            i = j;
        }
        cli_buf_printf(&b->sources, "%s%s + %s (%s)", b->sources.len ? ", " : "",
                       cli_basename(cli_display_name(curves)),
                       cli_basename(cli_display_name(labels)),
                       vcv ? "VCV" : "continuous");
    }
    cli_segs_free(&segs);
    cli_utt_free(&u);
    cli_curves_free(&c);
    return rc;
}

/* ---- the targets: means and fills ---- */

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

static void base_vowel(const build *b, int v, int slot, int p, double *t1,
                       double val[3])
{
    for (int k = 0; k < 3; k++) {
        double t = 0.5;
        val[k] = 0;
        emolip_db_target(b->base, b->base_emotion, b->base_vis[v], slot, p, k,
                         &t, &val[k]);
        if (k == 0)
            *t1 = t;
    }
}

static void base_cons(const build *b, int v, int ctx, int p, double *time,
                      double *value)
{
    *time = 0.5;
    *value = 0;
    emolip_db_target(b->base, b->base_emotion, b->base_vis[v], b->base_ctx[ctx],
                     p, 0, time, value);
}

static double base_duration(const build *b, int v, int slot)
{
    double s = 0.1;
    emolip_db_duration(b->base, b->base_emotion, b->base_vis[v], slot, &s);
    return s;
}

/* The speaker's size against the base: per parameter, the sum of the
 * magnitudes of the measured targets (vowel apexes, consonant values) over
 * the sum of the base's same targets; 1 when unknown; within [0.2, 5]. */
static void compute_scales(build *b)
{
    double num[EMOLIP_NLIPS] = {0}, den[EMOLIP_NLIPS] = {0};
    double dnum = 0, dden = 0;
    for (int v = 0; v < b->nvis; v++) {
        int kind = emolip_db_viseme_kind(b->tpl, v);
        for (int p = 0; p < EMOLIP_NLIPS; p++) {
            if (kind == EMOLIP_KIND_VOWEL) {
                for (int s = 0; s < 2; s++) {
                    const vowel_acc *a = &b->vowel[v][s];
                    if (!a->n[p])
                        continue;
                    double t1, bv[3];
                    base_vowel(b, v, s, p, &t1, bv);
                    num[p] += fabs(a->p1[p] / a->n[p]);
                    den[p] += fabs(bv[0]);
                }
            } else {
                for (int k = 0; k < b->nctx; k++) {
                    const cons_acc *a = &b->cons[v][k];
                    if (!a->n[p])
                        continue;
                    double t, bv;
                    base_cons(b, v, k, p, &t, &bv);
                    num[p] += fabs(a->value[p] / a->n[p]);
                    den[p] += fabs(bv);
                }
            }
        }
        if (kind == EMOLIP_KIND_VOWEL) {
            for (int s = 0; s < 2; s++)
                if (b->vowel[v][s].ndur) {
                    dnum += b->vowel[v][s].dur / b->vowel[v][s].ndur;
                    dden += base_duration(b, v, s);
                }
        } else if (b->cons_ndur[v]) {
            dnum += b->cons_dur[v] / b->cons_ndur[v];
            dden += base_duration(b, v, 0);
        }
    }
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        b->scale[p] = den[p] > 1e-6 && num[p] > 0
                          ? clampd(num[p] / den[p], SCALE_MIN, SCALE_MAX)
                          : 1.0;
    b->dur_scale = dden > 0 && dnum > 0 ? clampd(dnum / dden, SCALE_MIN, SCALE_MAX)
                                        : 1.0;
}

/* Vowel v in stress slot: the mean of its tokens; where a measured
 * parameter has none, the other stress's measured targets moved by the
 * base's difference between the two stresses (scaled to the speaker), else
 * the base's targets scaled to the speaker; a parameter no recording has
 * takes the base's targets as they are. */
static void finish_vowel(build *b, int v, int slot)
{
    vowel_out *out = &b->vout[v][slot];
    const vowel_acc *a = &b->vowel[v][slot], *o = &b->vowel[v][!slot];
    out->fill = FILL_NONE;
    for (int p = 0; p < EMOLIP_NLIPS; p++) {
        double t1, bv[3];
        base_vowel(b, v, slot, p, &t1, bv);
        if (!b->present[p]) {
            out->t1[p] = t1;
            for (int k = 0; k < 3; k++)
                out->p[k][p] = bv[k];
        } else if (a->n[p]) {
            out->t1[p] = a->t1[p] / a->n[p];
            out->p[0][p] = a->p1[p] / a->n[p];
            out->p[1][p] = a->p2[p] / a->n[p];
            out->p[2][p] = a->p3[p] / a->n[p];
        } else if (o->n[p]) {
            double ot1, obv[3];
            base_vowel(b, v, !slot, p, &ot1, obv);
            out->t1[p] = o->t1[p] / o->n[p] + (t1 - ot1);
            double m[3] = {o->p1[p] / o->n[p], o->p2[p] / o->n[p],
                           o->p3[p] / o->n[p]};
            for (int k = 0; k < 3; k++)
                out->p[k][p] = m[k] + b->scale[p] * (bv[k] - obv[k]);
            if (out->fill < FILL_OTHER)
                out->fill = FILL_OTHER;
        } else {
            out->t1[p] = t1;
            for (int k = 0; k < 3; k++)
                out->p[k][p] = b->scale[p] * bv[k];
            out->fill = FILL_BASE;
        }
        out->t1[p] = clampd(out->t1[p], 0.01, 0.99);
        for (int k = 0; k < 3; k++)
            out->p[k][p] = clampd(out->p[k][p], -50, 50);
    }
    if (a->ndur)
        out->dur = a->dur / a->ndur;
    else if (o->ndur)
        out->dur = o->dur / o->ndur * base_duration(b, v, slot) /
                   base_duration(b, v, !slot);
    else
        out->dur = base_duration(b, v, slot) * b->dur_scale;
    out->dur = clampd(out->dur, 0.001, 5);
}

/* Consonant v: per context the mean of its tokens; where a measured
 * parameter has none, the mean over the contexts that have tokens of their
 * targets moved by the base's difference between the two contexts (scaled
 * to the speaker), else the base's target scaled to the speaker. */
static void finish_consonant(build *b, int v)
{
    cons_out *out = &b->cout[v];
    for (int k = 0; k < b->nctx; k++) {
        out->fill[k] = FILL_NONE;
        for (int p = 0; p < EMOLIP_NLIPS; p++) {
            double bt, bv;
            base_cons(b, v, k, p, &bt, &bv);
            const cons_acc *a = &b->cons[v][k];
            double time = bt, value = bv;
            if (!b->present[p]) {
                /* the base's, as it is */
            } else if (a->n[p]) {
                time = a->time[p] / a->n[p];
                value = a->value[p] / a->n[p];
            } else {
                int m = 0;
                double st = 0, sv = 0;
                for (int j = 0; j < b->nctx; j++) {
                    const cons_acc *o = &b->cons[v][j];
                    if (j == k || !o->n[p])
                        continue;
                    double ot, ov;
                    base_cons(b, v, j, p, &ot, &ov);
                    st += o->time[p] / o->n[p] + (bt - ot);
                    sv += o->value[p] / o->n[p] + b->scale[p] * (bv - ov);
                    m++;
                }
                if (m) {
                    time = st / m;
                    value = sv / m;
                    if (out->fill[k] < FILL_OTHER)
                        out->fill[k] = FILL_OTHER;
                } else {
                    value = b->scale[p] * bv;
                    out->fill[k] = FILL_BASE;
                }
            }
            out->time[k][p] = clampd(time, 0, 1);
            out->value[k][p] = clampd(value, -50, 50);
        }
    }
    out->dur_measured = b->cons_ndur[v] > 0;
    out->dur = out->dur_measured ? b->cons_dur[v] / b->cons_ndur[v]
                                 : base_duration(b, v, 0) * b->dur_scale;
    out->dur = clampd(out->dur, 0.001, 5);
}

static void finish(build *b)
{
    compute_scales(b);
    for (int v = 0; v < b->nvis; v++) {
        if (emolip_db_viseme_kind(b->tpl, v) == EMOLIP_KIND_VOWEL) {
            finish_vowel(b, v, 1);
            finish_vowel(b, v, 0);
        } else {
            finish_consonant(b, v);
        }
    }
}

/* ---- the report ---- */

static const char *fill_name(int fill, int vowel)
{
    switch (fill) {
    case FILL_OTHER: return vowel ? "from the other stress" : "from the other contexts";
    case FILL_BASE: return "from the base database, scaled to the speaker";
    default: return "measured";
    }
}

/* The filled targets, one item per vowel slot or consonant, as text. */
static void describe_fills(const build *b, cli_buf *out, const char *sep,
                           int *count)
{
    *count = 0;
    for (int v = 0; v < b->nvis; v++) {
        const char *name = emolip_db_viseme_name(b->tpl, v);
        if (emolip_db_viseme_kind(b->tpl, v) == EMOLIP_KIND_VOWEL) {
            for (int s = 1; s >= 0; s--) {
                int f = b->vout[v][s].fill;
                if (f == FILL_NONE)
                    continue;
                cli_buf_printf(out, "%svowel %s %s (%s)", *count ? sep : "",
                               name, s ? "stressed" : "unstressed",
                               fill_name(f, 1));
                (*count)++;
            }
            continue;
        }
        const cons_out *c = &b->cout[v];
        for (int f = FILL_OTHER; f <= FILL_BASE; f++) {
            int n = 0;
            for (int k = 0; k < b->nctx; k++)
                n += c->fill[k] == f;
            if (!n)
                continue;
            cli_buf_printf(out, "%sconsonant %s ", *count ? sep : "", name);
            if (n == b->nctx) {
                cli_buf_puts(out, "in every context");
            } else {
                cli_buf_puts(out, "context");
                for (int k = 0, first = 1; k < b->nctx; k++)
                    if (c->fill[k] == f) {
                        cli_buf_printf(out, "%s%s", first ? " " : ",",
                                       emolip_db_viseme_name(b->tpl,
                                                             b->ctx_viseme[k]));
                        first = 0;
                    }
            }
            cli_buf_printf(out, " (%s)", fill_name(f, 0));
            (*count)++;
        }
    }
}

static void params_list(const build *b, int present, cli_buf *out)
{
    int n = 0;
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (!!b->present[p] == present) {
            cli_buf_printf(out, "%s%s", n ? " " : "", emolip_lip_name(p));
            n++;
        }
    if (!n)
        cli_buf_puts(out, "none");
}

static void write_report(const build *b, FILE *f, const char *base_path)
{
    char num[CLI_NUMBER_MAX];
    const char *emo = emolip_emotion_id_name(b->emotion);
    fprintf(f, "emolip build-db: coverage of emotion '%s'\n", emo);
    fprintf(f, "  recordings: %zu (VCV %zu, continuous %zu): %s\n",
            b->files_vcv + b->files_continuous, b->files_vcv,
            b->files_continuous, b->sources.data ? b->sources.data : "");
    cli_buf l = {0};
    params_list(b, 1, &l);
    fprintf(f, "  parameters measured: %s\n", l.data);
    l.len = 0;
    params_list(b, 0, &l);
    fprintf(f, "  parameters taken from the base database (%s): %s\n",
            base_path, l.data);
    fprintf(f, "  phonemes used: %zu vowels, %zu consonants\n", b->used_vowels,
            b->used_consonants);
    fprintf(f, "  phonemes not used: %zu fell back to another viseme, %zu "
            "outside the samples,\n    %zu shorter than 3 samples, %zu "
            "consonants without a vowel context\n", b->skip_fallback,
            b->skip_outside, b->skip_short, b->skip_context);
    fputs("  vowels (tokens stressed/unstressed):", f);
    for (int v = 0; v < b->nvis; v++)
        if (emolip_db_viseme_kind(b->tpl, v) == EMOLIP_KIND_VOWEL)
            fprintf(f, " %s %d/%d", emolip_db_viseme_name(b->tpl, v),
                    b->vowel[v][1].ndur, b->vowel[v][0].ndur);
    fputs("\n  consonants (tokens per context", f);
    for (int k = 0; k < b->nctx; k++)
        fprintf(f, " %s", emolip_db_viseme_name(b->tpl, b->ctx_viseme[k]));
    fputs("):\n", f);
    for (int v = 0; v < b->nvis; v++) {
        if (emolip_db_viseme_kind(b->tpl, v) != EMOLIP_KIND_CONSONANT)
            continue;
        fprintf(f, "    %-4s", emolip_db_viseme_name(b->tpl, v));
        for (int k = 0; k < b->nctx; k++) {
            const cons_acc *a = &b->cons[v][k];
            int n = 0;
            for (int p = 0; p < EMOLIP_NLIPS; p++)
                if (a->n[p] > n)
                    n = a->n[p];
            fprintf(f, " %3d", n);
        }
        fputc('\n', f);
    }
    int count;
    l.len = 0;
    describe_fills(b, &l, "\n    ", &count);
    if (count)
        fprintf(f, "  missing, filled (%d):\n    %s\n", count, l.data);
    else
        fputs("  missing: none\n", f);
    fputs("  speaker scale (measured / base):", f);
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (b->present[p])
            fprintf(f, " %s %s", emolip_lip_name(p), cli_fixed(num, b->scale[p], 3));
    fprintf(f, "; durations %s\n", cli_fixed(num, b->dur_scale, 3));
    cli_buf_free(&l);
}

/* ---- the database text ---- */

/* One line of the template: its keyword (first token outside comments) and
 * its place in the text. */
typedef struct tline {
    const char *s;
    size_t n;
    char key[16];
    char arg[32];
} tline;

typedef struct template_text {
    tline *line;
    size_t n;
    size_t body_start, body_end; /* the visemes and rules */
    size_t emo_start[EMOLIP_NEMOTIONS], emo_end[EMOLIP_NEMOTIONS];
    int has_emo[EMOLIP_NEMOTIONS];
} template_text;

static void split_template(template_text *tt, const char *text, size_t len)
{
    memset(tt, 0, sizeof *tt);
    size_t cap = 0;
    const char *p = text, *end = text + len;
    if (len >= 3 && memcmp(p, "\xEF\xBB\xBF", 3) == 0)
        p += 3;
    while (p < end) {
        const char *s = p;
        while (p < end && *p != '\n')
            p++;
        size_t n = (size_t)(p - s);
        if (n && s[n - 1] == '\r')
            n--;
        if (p < end)
            p++;
        if (tt->n == cap) {
            cap = cap ? cap * 2 : 256;
            tt->line = cli_xrealloc(tt->line, cap * sizeof *tt->line);
        }
        tline *l = &tt->line[tt->n++];
        memset(l, 0, sizeof *l);
        l->s = s;
        l->n = n;
        size_t i = 0;
        while (i < n && (s[i] == ' ' || s[i] == '\t'))
            i++;
        size_t k = 0;
        while (i < n && s[i] != ' ' && s[i] != '\t' && s[i] != '#' &&
               k + 1 < sizeof l->key)
            l->key[k++] = s[i++];
        while (i < n && (s[i] == ' ' || s[i] == '\t'))
            i++;
        k = 0;
        while (i < n && s[i] != ' ' && s[i] != '\t' && s[i] != '#' &&
               k + 1 < sizeof l->arg)
            l->arg[k++] = s[i++];
    }
    size_t i = 0;
    while (i < tt->n && strcmp(tt->line[i].key, "viseme") != 0)
        i++;
    tt->body_start = i;
    while (i < tt->n && strcmp(tt->line[i].key, "emotion") != 0)
        i++;
    tt->body_end = i;
    while (i < tt->n) {
        int e = emolip_emotion_id_find(tt->line[i].arg);
        size_t j = i + 1;
        while (j < tt->n && strcmp(tt->line[j].key, "emotion") != 0)
            j++;
        if (e >= 0) {
            tt->has_emo[e] = 1;
            tt->emo_start[e] = i;
            tt->emo_end[e] = j;
        }
        i = j;
    }
}

/* Copies template lines [a, b), leaving out the comments and blank lines
 * at its end (they announce what follows in the template). */
static void copy_lines(cli_buf *out, const template_text *tt, size_t a,
                       size_t b)
{
    while (b > a && !tt->line[b - 1].key[0])
        b--;
    for (size_t i = a; i < b; i++) {
        cli_buf_add(out, tt->line[i].s, tt->line[i].n);
        cli_buf_puts(out, "\n");
    }
}

/* Provenance text as lines of at most about 90 bytes; '#' (a comment in
 * the format) becomes '_'. */
static void provenance(cli_buf *out, const char *text)
{
    size_t n = strlen(text), i = 0;
    while (i < n) {
        while (i < n && (text[i] == ' ' || text[i] == '\n'))
            i++;
        if (i >= n)
            break;
        size_t j = i, last_space = 0;
        while (j < n && text[j] != '\n' && j - i < 90) {
            if (text[j] == ' ')
                last_space = j;
            j++;
        }
        if (j < n && text[j] != '\n' && last_space > i)
            j = last_space;
        cli_buf_puts(out, "provenance ");
        for (size_t k = i; k < j; k++) {
            char ch = text[k] == '#' ? '_' : text[k] == '\t' ? ' ' : text[k];
            cli_buf_add(out, &ch, 1);
        }
        cli_buf_puts(out, "\n");
        i = j;
    }
}

static void num_field(cli_buf *out, double x)
{
    char num[CLI_NUMBER_MAX];
    cli_buf_printf(out, " %9s", cli_fixed(num, x, 4));
}

static void write_emotion(cli_buf *out, const build *b)
{
    char num[CLI_NUMBER_MAX];
    cli_buf_printf(out, "\n# ---- %s: measured by emolip build-db\n",
                   emolip_emotion_id_name(b->emotion));
    cli_buf_printf(out, "emotion %s\n", emolip_emotion_id_name(b->emotion));
    for (int v = 0; v < b->nvis; v++) {
        if (emolip_db_viseme_kind(b->tpl, v) != EMOLIP_KIND_VOWEL)
            continue;
        for (int s = 1; s >= 0; s--) {
            const vowel_out *vo = &b->vout[v][s];
            cli_buf_printf(out, "vowel %s %s %s\n",
                           emolip_db_viseme_name(b->tpl, v),
                           s ? "stressed" : "unstressed",
                           cli_fixed(num, vo->dur, 4));
            if (vo->fill != FILL_NONE)
                cli_buf_printf(out, "# filled: %s\n", fill_name(vo->fill, 1));
            cli_buf_puts(out, "#            t1        P1        P2        P3\n");
            for (int p = 0; p < EMOLIP_NLIPS; p++) {
                cli_buf_printf(out, "%-4s", emolip_lip_name(p));
                num_field(out, vo->t1[p]);
                for (int k = 0; k < 3; k++)
                    num_field(out, vo->p[k][p]);
                cli_buf_puts(out, "\n");
            }
        }
    }
    for (int v = 0; v < b->nvis; v++) {
        if (emolip_db_viseme_kind(b->tpl, v) != EMOLIP_KIND_CONSONANT)
            continue;
        const cons_out *co = &b->cout[v];
        cli_buf_printf(out, "consonant %s %s\n", emolip_db_viseme_name(b->tpl, v),
                       cli_fixed(num, co->dur, 4));
        for (int k = 0; k < b->nctx; k++)
            if (co->fill[k] != FILL_NONE)
                cli_buf_printf(out, "# filled: context %s, %s\n",
                               emolip_db_viseme_name(b->tpl, b->ctx_viseme[k]),
                               fill_name(co->fill[k], 0));
        cli_buf_puts(out, "#   ");
        for (int k = 0; k < b->nctx; k++)
            cli_buf_printf(out, "  %-6s time     value",
                           emolip_db_viseme_name(b->tpl, b->ctx_viseme[k]));
        cli_buf_puts(out, "\n");
        for (int p = 0; p < EMOLIP_NLIPS; p++) {
            cli_buf_printf(out, "%-4s", emolip_lip_name(p));
            for (int k = 0; k < b->nctx; k++) {
                num_field(out, co->time[k][p]);
                num_field(out, co->value[k][p]);
            }
            cli_buf_puts(out, "\n");
        }
    }
}

/* The whole database: header and provenance, the template's visemes and
 * rules, then the emotions in their row order. */
static void write_database(cli_buf *out, const build *b, const char *name,
                           const template_text *tt, const char *base_path,
                           int merging,
                           const template_text *base_tt)
{
    char num[CLI_NUMBER_MAX];
    const char *emo = emolip_emotion_id_name(b->emotion);
    cli_buf_printf(out, "# %s: a viseme database made by emolip build-db %s "
                   "(format: data/FORMAT.md).\n", name, emolip_version_string());
    cli_buf_printf(out, "emolip-db %d\nname %s\n", EMOLIP_DB_FORMAT_VERSION, name);
    cli_buf prov = {0};
    if (merging) {
        const char *old = emolip_db_provenance(b->tpl);
        if (old && *old)
            provenance(out, old);
    }
    cli_buf_printf(&prov, "Emotion %s measured by emolip build-db %s from "
                   "%zu recording(s): %s.", emo, emolip_version_string(),
                   b->files_vcv + b->files_continuous,
                   b->sources.data ? b->sources.data : "");
    cli_buf_puts(&prov, "\nTargets as in section 3 of the paper (apex and "
                 "halfway points of vowels, consonant extrema per vowel "
                 "context), tokens averaged.\nParameters measured: ");
    params_list(b, 1, &prov);
    cli_buf_printf(&prov, "; taken unchanged from the base database '%s': ",
                   emolip_db_name(b->base));
    params_list(b, 0, &prov);
    cli_buf_puts(&prov, ".\n");
    int count;
    cli_buf fills = {0};
    describe_fills(b, &fills, "; ", &count);
    if (count)
        cli_buf_printf(&prov, "Not measured, filled (docs/EVALUATION.md): %s.\n",
                       fills.data);
    else
        cli_buf_puts(&prov, "Every viseme and context measured.\n");
    cli_buf_free(&fills);
    cli_buf_puts(&prov, "Speaker scale (measured / base):");
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (b->present[p])
            cli_buf_printf(&prov, " %s %s", emolip_lip_name(p),
                           cli_fixed(num, b->scale[p], 3));
    cli_buf_printf(&prov, "; durations %s.\n", cli_fixed(num, b->dur_scale, 3));
    if (!merging) {
        cli_buf_printf(&prov, "Visemes, rules and FAP mapping from '%s' (%s).\n",
                       emolip_db_name(b->base), cli_basename(base_path));
        if (b->emotion != EMOLIP_EMOTION_NEUTRAL)
            cli_buf_printf(&prov, "Emotion neutral copied from '%s'.\n",
                           emolip_db_name(b->base));
    }
    provenance(out, prov.data);
    cli_buf_free(&prov);
    cli_buf_puts(out, "\n");
    copy_lines(out, tt, tt->body_start, tt->body_end);
    for (int e = 0; e < EMOLIP_NEMOTIONS; e++) {
        if (e == b->emotion) {
            write_emotion(out, b);
        } else if (merging && tt->has_emo[e]) {
            cli_buf_puts(out, "\n");
            copy_lines(out, tt, tt->emo_start[e], tt->emo_end[e]);
        } else if (!merging && e == EMOLIP_EMOTION_NEUTRAL &&
                   base_tt->has_emo[e]) {
            cli_buf_puts(out, "\n");
            copy_lines(out, base_tt, base_tt->emo_start[e], base_tt->emo_end[e]);
        }
    }
}

/* ---- output ---- */

static int write_file(const char *path, const cli_buf *text)
{
    if (!path || strcmp(path, "-") == 0) {
        if (fwrite(text->data, 1, text->len, stdout) != text->len ||
            fflush(stdout) != 0)
            return cli_error(CLI_EXIT_FAIL, "<stdout>: write error: %s",
                             strerror(errno));
        return CLI_EXIT_OK;
    }
    size_t n = strlen(path);
    char *tmp = cli_xrealloc(NULL, n + 16);
    snprintf(tmp, n + 16, "%s.tmpXXXXXX", path);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        int rc = cli_error(CLI_EXIT_FAIL, "%s: cannot create a temporary file "
                           "beside it: %s", path, strerror(errno));
        free(tmp);
        return rc;
    }
    FILE *f = fdopen(fd, "wb");
    int ok = f && fwrite(text->data, 1, text->len, f) == text->len;
    ok = f && fclose(f) == 0 && ok;
    if (!f)
        close(fd);
    if (ok && rename(tmp, path) != 0)
        ok = 0;
    int rc = CLI_EXIT_OK;
    if (!ok) {
        rc = cli_error(CLI_EXIT_FAIL, "%s: write error: %s", path,
                       strerror(errno));
        remove(tmp);
    }
    free(tmp);
    return rc;
}

/* The database's name: --name, else the merged one's, else the output
 * file's name without its extension (bytes outside [A-Za-z0-9._-] become
 * '_'), else "measured". */
static int db_name(char *out, size_t cap, const cli_opts *o,
                   const emolip_db *merged)
{
    if (o->name) {
        if (strlen(o->name) > 63)
            return cli_error(CLI_EXIT_USAGE, "--name: '%s' is longer than 63 "
                             "bytes", o->name);
        snprintf(out, cap, "%s", o->name);
        return CLI_EXIT_OK;
    }
    if (merged) {
        snprintf(out, cap, "%s", emolip_db_name(merged));
        return CLI_EXIT_OK;
    }
    const char *src = o->output && strcmp(o->output, "-") != 0
                          ? cli_basename(o->output)
                          : "measured";
    size_t n = 0;
    for (; src[n] && n + 1 < cap && n < 63; n++) {
        char c = src[n];
        out[n] = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                         (c >= '0' && c <= '9') || c == '.' || c == '_' ||
                         c == '-'
                     ? c
                     : '_';
    }
    out[n] = '\0';
    char *dot = strrchr(out, '.');
    if (dot && dot != out)
        *dot = '\0';
    if (!*out)
        snprintf(out, cap, "measured");
    return CLI_EXIT_OK;
}

/* ---- the command ---- */

static int load_db(emolip_db **db, cli_buf *text, char *path, size_t cap,
                   const char *given, const char *option)
{
    if (given && !cli_is_file(given))
        return cli_error(CLI_EXIT_USAGE, "%s: %s: no such file", option, given);
    int rc = cli_find_db(path, cap, given);
    if (rc != CLI_EXIT_OK)
        return rc;
    char err[1024];
    int st = emolip_db_load(db, path, err, sizeof err);
    if (st != EMOLIP_OK)
        return cli_error(st == EMOLIP_ERR_NOMEM ? CLI_EXIT_FAIL : CLI_EXIT_USAGE,
                         "%s", err);
    return cli_read_all(path, text);
}

/* Maps the template's visemes and contexts to the base's. */
static int map_base(build *b, const char *base_path)
{
    b->nvis = emolip_db_viseme_count(b->tpl);
    b->nctx = emolip_db_context_count(b->tpl);
    if (b->nvis > MAX_VISEMES || b->nctx > MAX_CONTEXTS)
        return cli_error(CLI_EXIT_USAGE, "the database has more visemes or "
                         "contexts than build-db handles");
    for (int v = 0; v < b->nvis; v++) {
        const char *name = emolip_db_viseme_name(b->tpl, v);
        int bv = emolip_db_viseme_find(b->base, name);
        if (bv < 0 || emolip_db_viseme_kind(b->base, bv) !=
                          emolip_db_viseme_kind(b->tpl, v))
            return cli_error(CLI_EXIT_USAGE, "--base %s lacks the %s '%s' of "
                             "the merged database", base_path,
                             emolip_db_viseme_kind(b->tpl, v) ==
                                     EMOLIP_KIND_VOWEL
                                 ? "vowel"
                                 : "consonant",
                             name);
        b->base_vis[v] = bv;
    }
    for (int k = 0; k < b->nctx; k++) {
        b->ctx_viseme[k] = emolip_db_context_viseme(b->tpl, k);
        int bv = b->base_vis[b->ctx_viseme[k]];
        b->base_ctx[k] = -1;
        for (int j = 0; j < emolip_db_context_count(b->base); j++)
            if (emolip_db_context_viseme(b->base, j) == bv)
                b->base_ctx[k] = j;
        if (b->base_ctx[k] < 0)
            return cli_error(CLI_EXIT_USAGE, "--base %s lacks the vowel context "
                             "'%s' of the merged database", base_path,
                             emolip_db_viseme_name(b->tpl, b->ctx_viseme[k]));
    }
    return CLI_EXIT_OK;
}

static int parse_style(const char *s, int *out)
{
    if (!s || cli_strcasecmp(s, "auto") == 0)
        *out = STYLE_AUTO;
    else if (cli_strcasecmp(s, "vcv") == 0)
        *out = STYLE_VCV;
    else if (cli_strcasecmp(s, "continuous") == 0)
        *out = STYLE_CONTINUOUS;
    else
        return cli_error(CLI_EXIT_USAGE, "--style: '%s' is not auto, vcv or "
                         "continuous", s);
    return CLI_EXIT_OK;
}

int cli_cmd_build_db(const cli_opts *o)
{
    if (o->nargs == 0 || o->nargs % 2 != 0)
        return cli_error(CLI_EXIT_USAGE, "build-db: give the recordings as "
                         "pairs of files, CURVES LABELS [CURVES LABELS...]; "
                         "try 'emolip build-db --help'");
    const char *emo = *o->set.emotion ? o->set.emotion : "neutral";
    int emotion = emolip_emotion_id_find(emo);
    if (emotion < 0)
        return cli_error(CLI_EXIT_USAGE, "--emotion: '%s' is not a recorded "
                         "emotion (neutral joy surprise fear anger disgust "
                         "sadness)", emo);
    int style = STYLE_AUTO;
    cli_rest rest;
    int rc = parse_style(o->style, &style);
    if (rc == CLI_EXIT_OK)
        rc = cli_rest_parse(&rest, o->rest, CLI_REST_NONE);
    if (rc != CLI_EXIT_OK)
        return rc;

    build *b = calloc(1, sizeof *b);
    if (!b)
        return cli_error(CLI_EXIT_FAIL, "out of memory");
    b->emotion = emotion;
    emolip_db *base = NULL, *merged = NULL;
    emolip_lang *lang = NULL;
    cli_buf base_text = {0}, merged_text = {0}, out = {0};
    char base_path[1024] = "", merged_path[1024] = "", lang_path[1024];
    template_text base_tt = {0}, merged_tt = {0};
    if (o->merge)
        rc = load_db(&merged, &merged_text, merged_path, sizeof merged_path,
                     o->merge, "--merge");
    if (rc == CLI_EXIT_OK && (o->base || !o->merge))
        rc = load_db(&base, &base_text, base_path, sizeof base_path, o->base,
                     "--base");
    if (rc == CLI_EXIT_OK) {
        b->tpl = merged ? merged : base;
        b->base = base ? base : merged;
        if (!base)
            snprintf(base_path, sizeof base_path, "%s", merged_path);
        b->base_emotion = emolip_db_has_emotion(b->base, emotion)
                              ? emotion
                              : EMOLIP_EMOTION_NEUTRAL;
        rc = map_base(b, base_path);
    }
    if (rc == CLI_EXIT_OK)
        rc = cli_find_lang(lang_path, sizeof lang_path, o->lang ? o->lang : "it");
    if (rc == CLI_EXIT_OK) {
        char err[1024];
        int st = emolip_lang_load(&lang, lang_path, err, sizeof err);
        if (st != EMOLIP_OK)
            rc = cli_error(st == EMOLIP_ERR_NOMEM ? CLI_EXIT_FAIL : CLI_EXIT_USAGE,
                           "%s", err);
    }
    for (int i = 0; i + 1 < o->nargs && rc == CLI_EXIT_OK; i += 2)
        rc = add_recording(b, o, lang, &rest, style, o->args[i], o->args[i + 1]);
    if (rc == CLI_EXIT_OK && b->used_vowels + b->used_consonants == 0)
        rc = cli_error(CLI_EXIT_USAGE, "build-db: no phoneme of the labels "
                       "could be measured (are the label times those of the "
                       "curves, and --lang the labels' phone set?)");
    char name[64];
    if (rc == CLI_EXIT_OK)
        rc = db_name(name, sizeof name, o, merged);
    if (rc == CLI_EXIT_OK) {
        finish(b);
        if (base_text.data)
            split_template(&base_tt, base_text.data, base_text.len);
        if (merged_text.data)
            split_template(&merged_tt, merged_text.data, merged_text.len);
        write_database(&out, b, name, merged ? &merged_tt : &base_tt,
                       base_path, merged != NULL, &base_tt);
        emolip_db *check = NULL;
        char err[1024];
        int st = emolip_db_load_mem(&check, out.data, out.len, name, err,
                                    sizeof err);
        emolip_db_free(check);
        if (st != EMOLIP_OK)
            rc = cli_error(CLI_EXIT_FAIL, "the database built does not load "
                           "(a bug): %s", err);
    }
    if (rc == CLI_EXIT_OK) {
        if (o->report) {
            FILE *f = strcmp(o->report, "-") == 0 ? stdout : fopen(o->report, "w");
            if (!f) {
                rc = cli_error(CLI_EXIT_FAIL, "%s: %s", o->report,
                               strerror(errno));
            } else {
                write_report(b, f, base_path);
                if (f != stdout && fclose(f) != 0)
                    rc = cli_error(CLI_EXIT_FAIL, "%s: write error: %s",
                                   o->report, strerror(errno));
            }
        } else if (!o->quiet) {
            write_report(b, stderr, base_path);
        }
    }
    if (rc == CLI_EXIT_OK) {
        const char *dest = o->output ? o->output : o->merge ? o->merge : "-";
        rc = write_file(dest, &out);
    }
    free(base_tt.line);
    free(merged_tt.line);
    cli_buf_free(&out);
    cli_buf_free(&base_text);
    cli_buf_free(&merged_text);
    cli_buf_free(&b->sources);
    emolip_lang_free(lang);
    emolip_db_free(base);
    emolip_db_free(merged);
    free(b);
    return rc;
}
