/* recordings.c: what the database builder and the evaluation share about a
 * measured recording (the header's "A recording"): its curves, checked and
 * copied so that they can be moved by the rest offset; its labels laid out
 * in time and looked up as visemes; and the rest offset itself.
 *
 * Labels are laid end to end as a session lays out the phonemes pushed into
 * it: each starts where the sum of the durations before it ends. The sum is
 * compensated (Neumaier), so that durations taken from a label file's
 * decimal times add up to those times (an end at 1.670 s stays 1.670, not
 * 1.6699999999999997), and a sample on a boundary falls where the file
 * says. The session's own clock differs from it by rounding only. */
#include "internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- growable text ---- */

static int text_reserve(emo_strbuf *t, size_t more)
{
    if (t->failed)
        return -1;
    if (t->len + more + 1 <= t->cap)
        return 0;
    size_t cap = t->cap ? t->cap : 256;
    while (cap < t->len + more + 1)
        cap *= 2;
    char *s = realloc(t->s, cap);
    if (!s) {
        t->failed = 1;
        return -1;
    }
    t->s = s;
    t->cap = cap;
    return 0;
}

void emo_strbuf_puts(emo_strbuf *t, const char *s)
{
    size_t n = strlen(s);
    if (text_reserve(t, n))
        return;
    memcpy(t->s + t->len, s, n + 1);
    t->len += n;
}

void emo_strbuf_printf(emo_strbuf *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0 || text_reserve(t, (size_t)n))
        return;
    va_start(ap, fmt);
    vsnprintf(t->s + t->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    t->len += (size_t)n;
}

void emo_strbuf_free(emo_strbuf *t)
{
    free(t->s);
    memset(t, 0, sizeof *t);
}

const char *emo_strbuf_str(const emo_strbuf *t)
{
    return t->s ? t->s : "";
}

/* ---- curves ---- */

int emo_rec_init(emo_rec *r, const double *time, size_t n,
                 const double *const lip[EMO_NL], char *err, size_t errcap)
{
    memset(r, 0, sizeof *r);
    if (!time || !lip)
        return emo_err(err, errcap, EMOLIP_ERR_ARG, "no %s given",
                       time ? "parameter curves" : "sample times");
    if (n < 2)
        return emo_err(err, errcap, EMOLIP_ERR_RANGE,
                       "fewer than two samples (%zu)", n);
    if (n > (size_t)-1 / sizeof(double))
        return emo_err(err, errcap, EMOLIP_ERR_LIMIT, "too many samples");
    int any = 0;
    for (int p = 0; p < EMO_NL; p++)
        any |= lip[p] != NULL;
    if (!any)
        return emo_err(err, errcap, EMOLIP_ERR_ARG,
                       "no labial parameter given (every curve is NULL)");
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(time[i]) || time[i] < 0 || time[i] > EMOLIP_MAX_UTTERANCE_S)
            return emo_err(err, errcap, EMOLIP_ERR_RANGE,
                           "sample %zu: time %g is out of range (0 to %g s)", i,
                           time[i], EMOLIP_MAX_UTTERANCE_S);
        if (i > 0 && !(time[i] > time[i - 1]))
            return emo_err(err, errcap, EMOLIP_ERR_RANGE,
                           "sample %zu: time %.9g does not increase (sample %zu: "
                           "%.9g)", i, time[i], i - 1, time[i - 1]);
        for (int p = 0; p < EMO_NL; p++)
            if (lip[p] && !isfinite(lip[p][i]))
                return emo_err(err, errcap, EMOLIP_ERR_RANGE,
                               "sample %zu: %s is not a finite number", i,
                               emolip_lip_name(p));
    }
    r->n = n;
    r->t = malloc(n * sizeof(double));
    if (!r->t)
        return emo_err(err, errcap, EMOLIP_ERR_NOMEM, "out of memory");
    memcpy(r->t, time, n * sizeof(double));
    for (int p = 0; p < EMO_NL; p++) {
        if (!lip[p])
            continue;
        r->v[p] = malloc(n * sizeof(double));
        if (!r->v[p]) {
            emo_rec_free(r);
            return emo_err(err, errcap, EMOLIP_ERR_NOMEM, "out of memory");
        }
        memcpy(r->v[p], lip[p], n * sizeof(double));
    }
    return EMOLIP_OK;
}

void emo_rec_free(emo_rec *r)
{
    free(r->t);
    for (int p = 0; p < EMO_NL; p++)
        free(r->v[p]);
    memset(r, 0, sizeof *r);
}

int emo_rec_has(const emo_rec *r, int curve)
{
    if (curve == EMOLIP_CURVE_LO)
        return r->v[EMOLIP_LIP_ULH] && r->v[EMOLIP_LIP_LLH];
    return curve >= 0 && curve < EMO_NL && r->v[curve];
}

double emo_rec_value(const emo_rec *r, int curve, size_t i)
{
    if (curve == EMOLIP_CURVE_LO)
        return r->v[EMOLIP_LIP_ULH][i] + r->v[EMOLIP_LIP_LLH][i];
    return r->v[curve][i];
}

size_t emo_rec_find(const emo_rec *r, double t)
{
    size_t lo = 0, hi = r->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (r->t[mid] < t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

double emo_rec_at(const emo_rec *r, int curve, double t)
{
    size_t i = emo_rec_find(r, t);
    if (i == 0)
        return emo_rec_value(r, curve, 0);
    if (i >= r->n)
        return emo_rec_value(r, curve, r->n - 1);
    double t0 = r->t[i - 1], t1 = r->t[i];
    double v0 = emo_rec_value(r, curve, i - 1), v1 = emo_rec_value(r, curve, i);
    return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
}

void emo_rec_shift(emo_rec *r, const double offset[EMO_NL])
{
    for (int p = 0; p < EMO_NL; p++)
        if (r->v[p] && offset[p] != 0)
            for (size_t i = 0; i < r->n; i++)
                r->v[p][i] -= offset[p];
}

/* ---- labels ---- */

/* s equals word (lower case) in any ASCII case */
static int same_word(const char *s, const char *word)
{
    for (; *s && *word; s++, word++)
        if ((*s >= 'A' && *s <= 'Z' ? *s - 'A' + 'a' : *s) != *word)
            return 0;
    return !*s && !*word;
}

int emo_is_silence(const char *s)
{
    /* silences, pauses and noises of the phone sets (lang_tables/README.md):
     * MAUS's <p:>, <p>, <nib>, <usb>; Buckeye's {B_TRANS}, {E_TRANS},
     * IVER, VOCNOISE, NOISE, LAUGH; TIMIT's epi. By their first letter:
     * most phonemes' is none of these, and the rest differ in the second. */
    if (!*s)
        return 1;
    switch (*s >= 'A' && *s <= 'Z' ? *s - 'A' + 'a' : *s) {
    case '#':
    case '_':
        return s[1] == '\0';
    case 'p':
        return same_word(s, "pau");
    case 's':
        return same_word(s, "sil") || same_word(s, "sp") || same_word(s, "silence");
    case 'h':
        return same_word(s, "h#");
    case '<':
        return same_word(s, "<sil>") || same_word(s, "<p:>") || same_word(s, "<p>") ||
               same_word(s, "<nib>") || same_word(s, "<usb>");
    case '{':
        return same_word(s, "{b_trans}") || same_word(s, "{e_trans}");
    case 'i':
        return same_word(s, "iver");
    case 'v':
        return same_word(s, "vocnoise");
    case 'n':
        return same_word(s, "noise");
    case 'l':
        return same_word(s, "laugh");
    case 'e':
        return same_word(s, "epi");
    default:
        return 0;
    }
}

static emo_lseg *seg_add(emo_labels *l, size_t *cap)
{
    if (l->n == *cap) {
        size_t ncap = *cap ? *cap * 2 : 64;
        emo_lseg *s = realloc(l->s, ncap * sizeof *s);
        if (!s)
            return NULL;
        l->s = s;
        *cap = ncap;
    }
    emo_lseg *g = &l->s[l->n++];
    memset(g, 0, sizeof *g);
    g->viseme = -1;
    g->stress = -1;
    return g;
}

int emo_labels_init(emo_labels *out, const emolip_lang *lang,
                    const emolip_db *db, const emolip_phoneme *labels,
                    size_t n, char *err, size_t errcap)
{
    memset(out, 0, sizeof *out);
    if (!labels && n > 0)
        return emo_err(err, errcap, EMOLIP_ERR_ARG, "no labels given");
    size_t cap = 0;
    double clock = 0.0, carry = 0.0; /* the sum, and what rounding lost */
    int rc = EMOLIP_OK;
    for (size_t k = 0; k < n && rc == EMOLIP_OK; k++) {
        const emolip_phoneme *ph = &labels[k];
        if (!ph->symbol) {
            rc = emo_err(err, errcap, EMOLIP_ERR_ARG, "label %zu: no symbol", k);
            break;
        }
        size_t len = 0;
        while (len < EMOLIP_MAX_SYMBOL && ph->symbol[len])
            len++;
        if (len >= EMOLIP_MAX_SYMBOL) {
            rc = emo_err(err, errcap, EMOLIP_ERR_ARG,
                         "label %zu: symbol longer than %d bytes", k,
                         EMOLIP_MAX_SYMBOL - 1);
            break;
        }
        if (!isfinite(ph->duration) || ph->duration < 0 || ph->duration > 60) {
            rc = emo_err(err, errcap, EMOLIP_ERR_RANGE,
                         "label %zu '%s': duration %g s is out of range (0 to 60 s)",
                         k, ph->symbol, ph->duration);
            break;
        }
        if (ph->stress < EMOLIP_STRESS_AUTO || ph->stress > EMOLIP_STRESS_YES) {
            rc = emo_err(err, errcap, EMOLIP_ERR_ARG,
                         "label %zu '%s': stress %d is not -1, 0 or 1", k, ph->symbol,
                         (int)ph->stress);
            break;
        }
        double start = clock + carry;
        double sum = clock + ph->duration;
        carry += fabs(clock) >= fabs(ph->duration) ? (clock - sum) + ph->duration
                                                   : (ph->duration - sum) + clock;
        clock = sum;
        if (clock + carry > EMOLIP_MAX_UTTERANCE_S) {
            rc = emo_err(err, errcap, EMOLIP_ERR_RANGE,
                         "label %zu: the labels last longer than %g s", k,
                         EMOLIP_MAX_UTTERANCE_S);
            break;
        }
        double end = clock + carry;
        if (ph->duration == 0.0)
            continue;
        emolip_lookup lk;
        int pause = !*ph->symbol;
        if (!pause) {
            int st = emolip_lang_lookup(lang, db, ph->symbol, &lk);
            if (st != EMOLIP_OK) {
                rc = emo_err(err, errcap, st, "label %zu '%s': %s", k, ph->symbol,
                             emolip_status_str(st));
                break;
            }
            pause = lk.kind == EMOLIP_KIND_PAUSE ||
                    (emo_is_silence(ph->symbol) && lk.source == EMOLIP_SOURCE_UNKNOWN);
        }
        if (pause) {
            emo_lseg *g = seg_add(out, &cap);
            if (!g) {
                rc = emo_err(err, errcap, EMOLIP_ERR_NOMEM, "out of memory");
                break;
            }
            g->start = start;
            g->end = end;
            g->kind = EMOLIP_KIND_PAUSE;
            g->source = EMOLIP_SOURCE_TABLE;
            g->label = k;
            continue;
        }
        double split = lk.nvisemes == 2 ? lk.split : 1.0;
        for (int j = 0; j < lk.nvisemes; j++) {
            emo_lseg *g = seg_add(out, &cap);
            if (!g) {
                rc = emo_err(err, errcap, EMOLIP_ERR_NOMEM, "out of memory");
                break;
            }
            double mid = start + split * (end - start);
            g->start = j == 0 ? start : mid;
            g->end = j == 0 && lk.nvisemes == 2 ? mid : end;
            g->kind = lk.kind;
            g->viseme = lk.viseme[j];
            g->stress = ph->stress != EMOLIP_STRESS_AUTO ? ph->stress : lk.stress;
            g->source = lk.source;
            g->label = k;
        }
    }
    if (rc != EMOLIP_OK) {
        emo_labels_free(out);
        return rc;
    }
    out->end = clock + carry;
    return EMOLIP_OK;
}

void emo_labels_free(emo_labels *l)
{
    free(l->s);
    memset(l, 0, sizeof *l);
}

/* ---- the rest offset ---- */

/* Means of every parameter over the samples in [a, b]; their number. */
static size_t mean_over(const emo_rec *r, double a, double b, double mean[EMO_NL])
{
    size_t n = 0;
    double sum[EMO_NL] = {0};
    for (size_t i = emo_rec_find(r, a); i < r->n && r->t[i] <= b; i++) {
        for (int p = 0; p < EMO_NL; p++)
            if (r->v[p])
                sum[p] += r->v[p][i];
        n++;
    }
    for (int p = 0; p < EMO_NL; p++)
        mean[p] = n ? sum[p] / (double)n : 0;
    return n;
}

int emo_rest_find(emo_rest *out, int mode, double start, double end,
                  const emo_rec *r, const emo_labels *l, char *err,
                  size_t errcap)
{
    memset(out, 0, sizeof *out);
    out->mode = mode;
    out->used = EMOLIP_REST_NONE;
    out->from = out->to = NAN;
    out->label = -1;
    if (mode == EMOLIP_REST_NONE)
        return EMOLIP_OK;
    if (mode == EMOLIP_REST_INTERVAL) {
        if (!(end > start))
            return emo_err(err, errcap, EMOLIP_ERR_RANGE,
                           "rest interval %g to %g s: the start must come before "
                           "the end", start, end);
        if (mean_over(r, start, end, out->offset) == 0)
            return emo_err(err, errcap, EMOLIP_ERR_NOT_FOUND,
                           "rest interval %.3f to %.3f s: no sample in that interval",
                           start, end);
        out->used = EMOLIP_REST_INTERVAL;
        out->from = start;
        out->to = end;
        return EMOLIP_OK;
    }
    /* pause, or auto: the labelled pause of smallest mean lip opening */
    int has_lo = emo_rec_has(r, EMOLIP_CURVE_LO);
    int64_t best = -1;
    double best_lo = 0, best_mean[EMO_NL] = {0};
    for (size_t i = 0; l && i < l->n; i++) {
        const emo_lseg *g = &l->s[i];
        if (g->kind != EMOLIP_KIND_PAUSE)
            continue;
        double q = (g->end - g->start) / 4;
        double mean[EMO_NL];
        if (mean_over(r, g->start + q, g->end - q, mean) == 0)
            continue;
        double lo = has_lo ? mean[EMOLIP_LIP_ULH] + mean[EMOLIP_LIP_LLH] : 0;
        if (best < 0 || lo < best_lo) {
            best = (int64_t)i;
            best_lo = lo;
            memcpy(best_mean, mean, sizeof mean);
        }
    }
    if (best >= 0) {
        const emo_lseg *g = &l->s[best];
        double q = (g->end - g->start) / 4;
        memcpy(out->offset, best_mean, sizeof best_mean);
        out->used = EMOLIP_REST_PAUSE;
        out->from = g->start + q;
        out->to = g->end - q;
        out->label = (int64_t)g->label;
        return EMOLIP_OK;
    }
    if (mode == EMOLIP_REST_PAUSE)
        return emo_err(err, errcap, EMOLIP_ERR_NOT_FOUND,
                       "rest pause: no labelled pause holds a sample");
    if (!has_lo)
        return EMOLIP_OK; /* auto: no pause, no lip opening: none */
    size_t k = 0;
    for (size_t i = 1; i < r->n; i++)
        if (emo_rec_value(r, EMOLIP_CURVE_LO, i) < emo_rec_value(r, EMOLIP_CURVE_LO, k))
            k = i;
    for (int p = 0; p < EMO_NL; p++)
        if (r->v[p])
            out->offset[p] = r->v[p][k];
    out->used = EMOLIP_REST_CLOSED;
    out->from = out->to = r->t[k];
    return EMOLIP_OK;
}
