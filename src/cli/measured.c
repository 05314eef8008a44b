/* measured.c: measured curves (CSV), the labelled phonemes as visemes, and
 * rest offsets, for build-db and evaluate (see measured.h). */
#define _POSIX_C_SOURCE 200809L
#include "measured.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LINE 4096
#define MAX_FIELDS (EMOLIP_NLIPS + 1)

/* ---- CSV ---- */

static int csv_error(const char *source, int line, const char *fmt, ...)
    CLI_PRINTF(3, 4);

static int csv_error(const char *source, int line, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return cli_error(CLI_EXIT_USAGE, "%s:%d: %s", source, line, msg);
}

/* Splits a line on commas into trimmed fields; returns the count, or -1
 * when there are more than max. */
static int csv_split(char *line, char **field, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        while (*p == ' ' || *p == '\t')
            p++;
        size_t len = strlen(p);
        while (len > 0 && (p[len - 1] == ' ' || p[len - 1] == '\t'))
            p[--len] = '\0';
        if (n == max)
            return -1;
        field[n++] = p;
        if (!comma)
            return n;
        p = comma + 1;
    }
}

static int lip_by_name(const char *name)
{
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (cli_strcasecmp(name, emolip_lip_name(p)) == 0)
            return p;
    return -1;
}

void cli_curves_free(cli_curves *c)
{
    free(c->t);
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        free(c->v[p]);
    memset(c, 0, sizeof *c);
}

static int parse_header(cli_curves *c, char **field, int n, int line,
                        int *column)
{
    int time_col = -1, nparams = 0;
    for (int i = 0; i < n; i++) {
        if (!*field[i])
            return csv_error(c->source, line, "header field %d is empty", i + 1);
        if (cli_strcasecmp(field[i], "time") == 0) {
            if (time_col >= 0)
                return csv_error(c->source, line, "column 'time' appears twice");
            time_col = i;
            column[i] = -1;
            continue;
        }
        int p = lip_by_name(field[i]);
        if (p < 0)
            return csv_error(c->source, line, "unknown column '%.40s' (expected "
                             "time and any of ULH LLH JAW LW UP LP LC)",
                             field[i]);
        for (int j = 0; j < i; j++)
            if (column[j] == p)
                return csv_error(c->source, line, "column '%s' appears twice",
                                 emolip_lip_name(p));
        column[i] = p;
        nparams++;
    }
    if (time_col < 0)
        return csv_error(c->source, line, "no 'time' column in the header "
                         "(expected time and any of ULH LLH JAW LW UP LP LC)");
    if (nparams == 0)
        return csv_error(c->source, line, "no labial parameter column (ULH LLH "
                         "JAW LW UP LP LC)");
    return CLI_EXIT_OK;
}

static void grow(cli_curves *c, size_t *cap)
{
    if (c->n < *cap)
        return;
    *cap = *cap ? *cap * 2 : 1024;
    c->t = cli_xrealloc(c->t, *cap * sizeof *c->t);
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (c->v[p])
            c->v[p] = cli_xrealloc(c->v[p], *cap * sizeof *c->v[p]);
}

int cli_curves_parse(cli_curves *c, const char *source, const char *text,
                     size_t len)
{
    memset(c, 0, sizeof *c);
    snprintf(c->source, sizeof c->source, "%s", source);
    if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0) {
        text += 3;
        len -= 3;
    }
    const char *p = text, *end = text + len;
    int line = 0, have_header = 0, ncols = 0, last_line = 0;
    int column[MAX_FIELDS];
    size_t cap = 0;
    char buf[MAX_LINE + 1];
    char *field[MAX_FIELDS];
    while (p < end) {
        const char *s = p;
        while (p < end && *p != '\n' && *p != '\r')
            p++;
        size_t n = (size_t)(p - s);
        if (p < end && *p == '\r' && p + 1 < end && p[1] == '\n')
            p++;
        if (p < end)
            p++;
        line++;
        if (memchr(s, '\0', n)) {
            cli_curves_free(c);
            return csv_error(source, line, "NUL byte in the text (is this a "
                             "binary file?)");
        }
        if (n > MAX_LINE) {
            cli_curves_free(c);
            return csv_error(source, line, "line longer than %d bytes", MAX_LINE);
        }
        memcpy(buf, s, n);
        buf[n] = '\0';
        const char *q = buf;
        while (*q == ' ' || *q == '\t')
            q++;
        if (!*q || *q == '#')
            continue;
        int nf = csv_split(buf, field, MAX_FIELDS);
        if (!have_header) {
            int rc = nf < 0 ? csv_error(source, line, "more than %d columns in "
                                        "the header", MAX_FIELDS)
                            : parse_header(c, field, nf, line, column);
            if (rc != CLI_EXIT_OK) {
                cli_curves_free(c);
                return rc;
            }
            ncols = nf;
            for (int i = 0; i < nf; i++)
                if (column[i] >= 0)
                    c->v[column[i]] = cli_xrealloc(NULL, sizeof(double));
            have_header = 1;
            continue;
        }
        if (nf != ncols) {
            cli_curves_free(c);
            if (nf < 0)
                return csv_error(source, line, "more fields than the header's "
                                 "%d", ncols);
            return csv_error(source, line, "expected %d fields as in the "
                             "header, found %d", ncols, nf);
        }
        grow(c, &cap);
        for (int i = 0; i < nf; i++) {
            double v;
            if (cli_parse_number(field[i], &v) != 0) {
                int rc = csv_error(source, line, "field %d ('%.40s') is not a "
                                   "number", i + 1, field[i]);
                cli_curves_free(c);
                return rc;
            }
            if (column[i] < 0)
                c->t[c->n] = v;
            else
                c->v[column[i]][c->n] = v;
        }
        if (c->t[c->n] < 0 || c->t[c->n] > EMOLIP_MAX_UTTERANCE_S ||
            (c->n > 0 && !(c->t[c->n] > c->t[c->n - 1]))) {
            int rc = csv_error(source, line, c->t[c->n] < 0 ||
                               c->t[c->n] > EMOLIP_MAX_UTTERANCE_S
                               ? "time out of range"
                               : "time does not increase");
            cli_curves_free(c);
            return rc;
        }
        c->n++;
        last_line = line;
    }
    if (!have_header) {
        cli_curves_free(c);
        return cli_error(CLI_EXIT_USAGE, "%s: no header line (time,ULH,LLH,...)",
                         source);
    }
    if (c->n < 2) {
        cli_curves_free(c);
        return csv_error(source, last_line ? last_line : line ? line : 1,
                         "fewer than two samples");
    }
    return CLI_EXIT_OK;
}

int cli_curves_load(cli_curves *c, const char *path)
{
    cli_buf text = {0};
    memset(c, 0, sizeof *c);
    int rc = cli_read_all(path, &text);
    if (rc == CLI_EXIT_OK)
        rc = cli_curves_parse(c, cli_display_name(path),
                              text.data ? text.data : "", text.len);
    cli_buf_free(&text);
    return rc;
}

int cli_curves_has_lo(const cli_curves *c)
{
    return c->v[EMOLIP_LIP_ULH] && c->v[EMOLIP_LIP_LLH];
}

double cli_curves_value(const cli_curves *c, int p, size_t i)
{
    if (p == CLI_LO)
        return c->v[EMOLIP_LIP_ULH][i] + c->v[EMOLIP_LIP_LLH][i];
    return c->v[p][i];
}

size_t cli_curves_find(const cli_curves *c, double t)
{
    size_t lo = 0, hi = c->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (c->t[mid] < t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

double cli_curves_at(const cli_curves *c, int p, double t)
{
    size_t i = cli_curves_find(c, t);
    if (i == 0)
        return cli_curves_value(c, p, 0);
    if (i >= c->n)
        return cli_curves_value(c, p, c->n - 1);
    double t0 = c->t[i - 1], t1 = c->t[i];
    double v0 = cli_curves_value(c, p, i - 1), v1 = cli_curves_value(c, p, i);
    return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
}

void cli_curves_shift(cli_curves *c, const double offset[EMOLIP_NLIPS])
{
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (c->v[p] && offset[p] != 0)
            for (size_t i = 0; i < c->n; i++)
                c->v[p][i] -= offset[p];
}

/* ---- segments ---- */

static int is_silence(const char *s)
{
    static const char *const spellings[] = {"#", "_", "pau", "sil", "sp",
                                            "h#", "<sil>", "silence"};
    for (size_t i = 0; i < sizeof spellings / sizeof spellings[0]; i++)
        if (cli_strcasecmp(s, spellings[i]) == 0)
            return 1;
    return 0;
}

void cli_segs_free(cli_segs *s)
{
    free(s->s);
    memset(s, 0, sizeof *s);
}

static cli_seg *seg_add(cli_segs *out)
{
    if (out->n == out->cap) {
        out->cap = out->cap ? out->cap * 2 : 64;
        out->s = cli_xrealloc(out->s, out->cap * sizeof *out->s);
    }
    cli_seg *g = &out->s[out->n++];
    memset(g, 0, sizeof *g);
    g->viseme = -1;
    g->stress = -1;
    return g;
}

int cli_segments(cli_segs *out, const cli_utt *u, const emolip_lang *lang,
                 const emolip_db *db)
{
    memset(out, 0, sizeof *out);
    int64_t ticks = 0;
    for (size_t i = 0; i < u->n; i++) {
        const cli_phone *ph = &u->phone[i];
        double start = (double)ticks / (double)CLI_TICKS_PER_SECOND;
        ticks += ph->ticks;
        double end = (double)ticks / (double)CLI_TICKS_PER_SECOND;
        if (ph->ticks <= 0)
            continue;
        emolip_lookup lk;
        int pause = !*ph->symbol;
        if (!pause) {
            int st = emolip_lang_lookup(lang, db, ph->symbol, &lk);
            if (st != EMOLIP_OK) {
                cli_segs_free(out);
                return cli_error(CLI_EXIT_USAGE, "%s:%d: '%s': %s", u->source,
                                 ph->line, ph->symbol, emolip_status_str(st));
            }
            pause = lk.kind == EMOLIP_KIND_PAUSE ||
                    (is_silence(ph->symbol) && lk.source == EMOLIP_SOURCE_UNKNOWN);
        }
        if (pause) {
            cli_seg *g = seg_add(out);
            g->start = start;
            g->end = end;
            g->kind = EMOLIP_KIND_PAUSE;
            g->source = EMOLIP_SOURCE_TABLE;
            g->line = ph->line;
            snprintf(g->symbol, sizeof g->symbol, "%s", ph->symbol);
            continue;
        }
        double split = lk.nvisemes == 2 ? lk.split : 1.0;
        for (int k = 0; k < lk.nvisemes; k++) {
            cli_seg *g = seg_add(out);
            g->start = k == 0 ? start : start + split * (end - start);
            g->end = k == 0 && lk.nvisemes == 2 ? start + split * (end - start)
                                                 : end;
            g->kind = lk.kind;
            g->viseme = lk.viseme[k];
            g->stress = lk.stress;
            g->source = lk.source;
            g->line = ph->line;
            snprintf(g->symbol, sizeof g->symbol, "%s", ph->symbol);
        }
    }
    return CLI_EXIT_OK;
}

/* ---- rest ---- */

int cli_rest_parse(cli_rest *r, const char *spec, int dflt)
{
    memset(r, 0, sizeof *r);
    r->mode = dflt;
    if (!spec)
        return CLI_EXIT_OK;
    if (cli_strcasecmp(spec, "none") == 0) {
        r->mode = CLI_REST_NONE;
        return CLI_EXIT_OK;
    }
    if (cli_strcasecmp(spec, "auto") == 0) {
        r->mode = CLI_REST_AUTO;
        return CLI_EXIT_OK;
    }
    if (cli_strcasecmp(spec, "pause") == 0) {
        r->mode = CLI_REST_PAUSE;
        return CLI_EXIT_OK;
    }
    char buf[128];
    snprintf(buf, sizeof buf, "%s", spec);
    char *comma = strchr(buf, ',');
    if (comma) {
        *comma = '\0';
        if (cli_parse_number(buf, &r->start) == 0 &&
            cli_parse_number(comma + 1, &r->end) == 0 && r->start >= 0 &&
            r->end > r->start) {
            r->mode = CLI_REST_INTERVAL;
            return CLI_EXIT_OK;
        }
    }
    return cli_error(CLI_EXIT_USAGE, "--rest: '%s' is not none, auto, pause or "
                     "START,END (seconds, START < END)", spec);
}

/* Means of every parameter over the samples in [a, b]; the count. */
static size_t mean_over(const cli_curves *c, double a, double b,
                        double mean[EMOLIP_NLIPS])
{
    size_t n = 0;
    double sum[EMOLIP_NLIPS] = {0};
    for (size_t i = cli_curves_find(c, a); i < c->n && c->t[i] <= b; i++) {
        for (int p = 0; p < EMOLIP_NLIPS; p++)
            if (c->v[p])
                sum[p] += c->v[p][i];
        n++;
    }
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        mean[p] = n ? sum[p] / (double)n : 0;
    return n;
}

int cli_rest_offsets(const cli_rest *r, const cli_curves *c,
                     const cli_segs *segs, double offset[EMOLIP_NLIPS],
                     char *how, size_t cap, double *from, double *to)
{
    char a[CLI_NUMBER_MAX], b[CLI_NUMBER_MAX];
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        offset[p] = 0;
    *from = *to = NAN;
    snprintf(how, cap, "none (the curves are displacements from rest)");
    if (r->mode == CLI_REST_NONE)
        return CLI_EXIT_OK;
    if (r->mode == CLI_REST_INTERVAL) {
        if (mean_over(c, r->start, r->end, offset) == 0)
            return cli_error(CLI_EXIT_USAGE, "%s: --rest %s,%s: no sample in "
                             "that interval", c->source,
                             cli_fixed(a, r->start, 3), cli_fixed(b, r->end, 3));
        *from = r->start;
        *to = r->end;
        snprintf(how, cap, "mean over %s to %s s", cli_fixed(a, r->start, 3),
                 cli_fixed(b, r->end, 3));
        return CLI_EXIT_OK;
    }
    /* pause, or auto */
    int best = -1;
    double best_lo = 0, best_mean[EMOLIP_NLIPS] = {0};
    for (size_t i = 0; segs && i < segs->n; i++) {
        const cli_seg *g = &segs->s[i];
        if (g->kind != EMOLIP_KIND_PAUSE)
            continue;
        double q = (g->end - g->start) / 4;
        double mean[EMOLIP_NLIPS];
        if (mean_over(c, g->start + q, g->end - q, mean) == 0)
            continue;
        double lo = cli_curves_has_lo(c)
                        ? mean[EMOLIP_LIP_ULH] + mean[EMOLIP_LIP_LLH]
                        : 0;
        if (best < 0 || lo < best_lo) {
            best = (int)i;
            best_lo = lo;
            memcpy(best_mean, mean, sizeof mean);
        }
    }
    if (best >= 0) {
        const cli_seg *g = &segs->s[best];
        double q = (g->end - g->start) / 4;
        memcpy(offset, best_mean, sizeof best_mean);
        *from = g->start + q;
        *to = g->end - q;
        snprintf(how, cap, "mean over the middle half (%s to %s s) of the "
                 "pause '%s' at line %d%s", cli_fixed(a, *from, 3),
                 cli_fixed(b, *to, 3), *g->symbol ? g->symbol : "(gap)",
                 g->line, cli_curves_has_lo(c) ? ", the labelled pause with "
                 "the smallest lip opening" : "");
        return CLI_EXIT_OK;
    }
    if (r->mode == CLI_REST_PAUSE)
        return cli_error(CLI_EXIT_USAGE, "%s: --rest pause: no labelled pause "
                         "holds a sample", c->source);
    if (!cli_curves_has_lo(c)) {
        snprintf(how, cap, "none (no labelled pause, no lip opening)");
        return CLI_EXIT_OK;
    }
    size_t k = 0;
    for (size_t i = 1; i < c->n; i++)
        if (cli_curves_value(c, CLI_LO, i) < cli_curves_value(c, CLI_LO, k))
            k = i;
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (c->v[p])
            offset[p] = c->v[p][k];
    *from = *to = c->t[k];
    snprintf(how, cap, "the sample of smallest lip opening (%s s; no labelled "
             "pause)", cli_fixed(a, c->t[k], 3));
    return CLI_EXIT_OK;
}
