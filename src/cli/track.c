/* track.c: emotion tracks, the emotion and qualifiers that change while the
 * agent speaks. Every input names them its own way: TextGrid tiers and TSV
 * columns (readers.c), fields of the JSON phoneme input, say's markup
 * (festival.c), a --emotion-track file over the whole run (here). Each
 * phoneme ends up with what its part of the track asks for (a cli_expr);
 * the engine gives the session that, field by field over the run's own
 * settings, before pushing the phoneme (engine.c), and the library blends
 * the changes (docs/MODEL.md, section 10). plot and render draw the track
 * as bands. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- expressions ---- */

void cli_expr_clear(cli_expr *x)
{
    memset(x, 0, sizeof *x);
    x->intensity = 1.0;
    x->tension = NAN;
    x->articulation = NAN;
}

static const char *skip_blanks(const char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    return s;
}

int cli_share_parse(const char *s, double *out)
{
    char buf[64];
    size_t n = strlen(s);
    if (n == 0 || n >= sizeof buf)
        return -1;
    memcpy(buf, s, n + 1);
    double scale = 1.0;
    if (buf[n - 1] == '%') {
        buf[n - 1] = '\0';
        scale = 0.01;
    }
    double v;
    if (cli_parse_number(buf, &v) != 0)
        return -1;
    v *= scale;
    if (!(v >= 0.0 && v <= 1.0))
        return -1;
    *out = v;
    return 0;
}

int cli_expr_set_emotion(cli_expr *x, const char *text, char *err, size_t cap)
{
    const char *s = skip_blanks(text);
    size_t n = strcspn(s, " \t");
    if (n == 0) {
        snprintf(err, cap, "no emotion named");
        return -1;
    }
    if (n >= sizeof x->emotion) {
        snprintf(err, cap, "emotion name longer than %d bytes",
                 (int)sizeof x->emotion - 1);
        return -1;
    }
    char name[sizeof x->emotion];
    memcpy(name, s, n);
    name[n] = '\0';
    const char *rest = skip_blanks(s + n);
    double intensity = 1.0;
    if (*rest) {
        char tail[64];
        size_t m = strcspn(rest, " \t");
        if (m >= sizeof tail || *skip_blanks(rest + m) ||
            (memcpy(tail, rest, m), tail[m] = '\0', cli_share_parse(tail, &intensity) != 0)) {
            snprintf(err, cap, "'%s': expected an emotion and an optional "
                     "intensity from 0 to 1 (or 0%% to 100%%)", text);
            return -1;
        }
    }
    snprintf(x->emotion, sizeof x->emotion, "%s", name);
    x->intensity = intensity;
    return 0;
}

int cli_level_parse(const char *text, int articulation, double *out)
{
    /* the library's levels and the names people guess for them */
    int param = articulation ? EMOLIP_PARAM_ARTICULATION : EMOLIP_PARAM_TENSION;
    return emolip_param_parse(param, text, out) == EMOLIP_OK ? 0 : -1;
}

int cli_expr_check(const cli_expr *x)
{
    if (!x->emotion[0] || emolip_emotion_id_find(x->emotion) >= 0)
        return CLI_EXIT_OK;
    char path[1024];
    return cli_find_emotion_for(path, sizeof path, x->emotion,
                                x->where[0] ? x->where : "emotion");
}

static int same_number(double a, double b)
{
    return (isnan(a) && isnan(b)) || a == b;
}

int cli_expr_same(const cli_expr *a, const cli_expr *b)
{
    return strcmp(a->emotion, b->emotion) == 0 && a->intensity == b->intensity &&
           same_number(a->tension, b->tension) &&
           same_number(a->articulation, b->articulation);
}

int cli_utt_expr(cli_utt *u, const cli_expr *x)
{
    for (size_t i = u->nexpr; i-- > 0;)
        if (cli_expr_same(&u->expr[i], x))
            return (int)i;
    if (u->nexpr == u->exprcap) {
        u->exprcap = u->exprcap ? u->exprcap * 2 : 8;
        u->expr = cli_xrealloc(u->expr, u->exprcap * sizeof *u->expr);
    }
    u->expr[u->nexpr] = *x;
    return (int)u->nexpr++;
}

/* Copies the fields src gives into dst. */
static void overlay(cli_expr *dst, const cli_expr *src)
{
    if (src->emotion[0]) {
        cli_copy_text(dst->emotion, sizeof dst->emotion, src->emotion);
        dst->intensity = src->intensity;
        cli_copy_text(dst->where, sizeof dst->where, src->where);
    }
    if (!isnan(src->tension))
        dst->tension = src->tension;
    if (!isnan(src->articulation))
        dst->articulation = src->articulation;
}

void cli_expr_effective(const cli_settings *base, const cli_track *track,
                        int64_t mid, const cli_expr *own, cli_expr *out)
{
    cli_expr_clear(out);
    cli_copy_text(out->emotion, sizeof out->emotion, base->emotion[0] ? base->emotion : "neutral");
    out->tension = base->tension;
    out->articulation = base->articulation;
    cli_copy_text(out->where, sizeof out->where, "--emotion");
    const cli_expr *span = track ? cli_track_at(track, mid) : NULL;
    if (span)
        overlay(out, span);
    if (own)
        overlay(out, own);
}

/* ---- the --emotion-track file ---- */

enum { COL_START, COL_END, COL_EMOTION, COL_INTENSITY, COL_TENSION,
       COL_ARTICULATION, NCOLS };

static const char *const col_names[NCOLS] = {"start", "end", "emotion", "intensity",
                                             "tension", "articulation"};

static int track_error(const char *source, int line, const char *msg,
                       const char *what)
{
    return cli_error(CLI_EXIT_USAGE, "%s:%d: %s%s%s", source, line, msg,
                     what ? ": " : "", what ? what : "");
}

/* Splits a line on blanks into at most cap fields (cap + 1 if more). */
static int fields(char *line, char **f, int cap)
{
    int n = 0;
    for (char *t = strtok(line, " \t"); t; t = strtok(NULL, " \t")) {
        if (n == cap)
            return cap + 1;
        f[n++] = t;
    }
    return n;
}

static void track_add(cli_track *t, size_t *cap, const cli_span *s)
{
    if (t->n == *cap) {
        *cap = *cap ? *cap * 2 : 16;
        t->span = cli_xrealloc(t->span, *cap * sizeof *t->span);
    }
    t->span[t->n++] = *s;
}

int cli_track_parse(cli_track *t, const char *source, const char *text, size_t len)
{
    memset(t, 0, sizeof *t);
    snprintf(t->source, sizeof t->source, "%s", source);
    int col[NCOLS] = {0, 1, 2, 3, -1, -1}, ncols = 4, header_done = 0;
    size_t cap = 0;
    int line = 0;
    const char *p = text, *end = text + len;
    if (len >= 3 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB &&
        (unsigned char)p[2] == 0xBF)
        p += 3;
    while (p < end) {
        const char *q = p;
        while (q < end && *q != '\n' && *q != '\r')
            q++;
        line++;
        size_t n = (size_t)(q - p);
        char buf[1024];
        if (n >= sizeof buf)
            return track_error(source, line, "line longer than 1023 bytes", NULL);
        memcpy(buf, p, n);
        buf[n] = '\0';
        if (memchr(p, '\0', n))
            return track_error(source, line, "NUL byte in the text", NULL);
        p = q < end && *q == '\r' && q + 1 < end && q[1] == '\n' ? q + 2
            : q < end ? q + 1 : q;
        char *f[NCOLS + 1] = {0};
        const char *s = skip_blanks(buf);
        if (*s == '#' || *s == '\0')
            continue;
        int nf = fields(buf, f, NCOLS);
        double v;
        if (!header_done && cli_parse_number(f[0], &v) != 0) {
            /* a header: the columns by name */
            header_done = 1;
            if (nf > NCOLS)
                return track_error(source, line, "more columns than start end "
                                   "emotion intensity tension articulation", NULL);
            for (int c = 0; c < NCOLS; c++)
                col[c] = -1;
            for (int i = 0; i < nf; i++) {
                int c = 0;
                while (c < NCOLS && cli_strcasecmp(f[i], col_names[c]) != 0)
                    c++;
                if (c == NCOLS)
                    return track_error(source, line, "unknown column (the columns "
                                       "are start end emotion intensity tension "
                                       "articulation)", f[i]);
                if (col[c] >= 0)
                    return track_error(source, line, "column given twice", f[i]);
                col[c] = i;
            }
            if (col[COL_START] != 0 || col[COL_END] != 1)
                return track_error(source, line, "the first two columns are "
                                   "start and end", NULL);
            ncols = nf;
            continue;
        }
        header_done = 1;
        if (nf < 3 || nf > ncols)
            return track_error(source, line, ncols == 4
                                   ? "expected START END EMOTION [INTENSITY]"
                                   : "expected one field per column of the header",
                               NULL);
        double start, stop;
        if (cli_parse_number(f[0], &start) != 0 || start < 0 || start > 1e9)
            return track_error(source, line, "start is not a time in seconds", f[0]);
        if (cli_parse_number(f[1], &stop) != 0 || stop < start || stop > 1e9)
            return track_error(source, line, "end is not a time in seconds after "
                               "the start", f[1]);
        cli_span sp;
        cli_expr_clear(&sp.x);
        snprintf(sp.x.where, sizeof sp.x.where, "%s:%d", source, line);
        sp.start = llround(start * (double)CLI_TICKS_PER_SECOND);
        sp.end = llround(stop * (double)CLI_TICKS_PER_SECOND);
        char err[256];
        for (int c = COL_EMOTION; c < NCOLS; c++) {
            int i = col[c];
            if (i < 0 || i >= nf || strcmp(f[i], "-") == 0)
                continue;
            if (c == COL_EMOTION && cli_expr_set_emotion(&sp.x, f[i], err, sizeof err))
                return track_error(source, line, err, NULL);
            if (c == COL_INTENSITY && cli_share_parse(f[i], &sp.x.intensity) != 0)
                return track_error(source, line, "intensity is not from 0 to 1 "
                                   "(or 0% to 100%)", f[i]);
            if ((c == COL_TENSION || c == COL_ARTICULATION) &&
                cli_level_parse(f[i], c == COL_ARTICULATION,
                                c == COL_TENSION ? &sp.x.tension
                                                 : &sp.x.articulation) != 0)
                return track_error(source, line, c == COL_TENSION
                                       ? "tension is not light, normal, strong or "
                                         "a number from -1 to 1"
                                       : "articulation is not hypo, medium, hyper "
                                         "or a number from -1 to 1",
                                   f[i]);
        }
        if (!sp.x.emotion[0] && col[COL_INTENSITY] >= 0 && col[COL_INTENSITY] < nf &&
            strcmp(f[col[COL_INTENSITY]], "-") != 0)
            return track_error(source, line, "an intensity needs an emotion", NULL);
        if (t->n && sp.start < t->span[t->n - 1].end)
            return track_error(source, line, "the span starts before the one "
                               "before it ends (spans must not overlap, in time "
                               "order)", NULL);
        int rc = cli_expr_check(&sp.x);
        if (rc != CLI_EXIT_OK)
            return rc;
        track_add(t, &cap, &sp);
    }
    return CLI_EXIT_OK;
}

int cli_track_load(cli_track *t, const char *path)
{
    cli_buf text = {0};
    memset(t, 0, sizeof *t);
    int rc = cli_read_all(path, &text);
    if (rc == CLI_EXIT_OK)
        rc = cli_track_parse(t, cli_display_name(path), text.data ? text.data : "",
                             text.len);
    cli_buf_free(&text);
    if (rc != CLI_EXIT_OK)
        cli_track_free(t);
    return rc;
}

void cli_track_free(cli_track *t)
{
    free(t->span);
    t->span = NULL;
    t->n = 0;
}

const cli_expr *cli_track_at(const cli_track *t, int64_t ticks)
{
    size_t lo = 0, hi = t->n; /* the first span starting after ticks */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (t->span[mid].start <= ticks)
            lo = mid + 1;
        else
            hi = mid;
    }
    if (lo == 0)
        return NULL;
    const cli_span *s = &t->span[lo - 1];
    return ticks < s->end ? &s->x : NULL;
}

/* ---- labels, colours, bands ---- */

/* An emotion's name as shown: a file's name without directories and
 * extension. */
static void emotion_name(const char *spec, char *out, size_t cap)
{
    const char *base = cli_basename(spec);
    size_t n = strlen(base);
    if (cli_has_suffix(base, ".emo"))
        n -= 4;
    snprintf(out, cap, "%.*s", (int)n, base);
}

static void level_text(cli_buf *b, const char *what, double v,
                       const char *const names[3])
{
    char num[CLI_NUMBER_MAX];
    if (v == -1.0 || v == 1.0)
        cli_buf_printf(b, ", %s %s", what, names[v > 0 ? 2 : 0]);
    else
        cli_buf_printf(b, ", %s %s", what, cli_fixed(num, v, 2));
}

void cli_expr_label(const cli_expr *x, char *label, size_t cap)
{
    static const char *const tension[3] = {"light", "normal", "strong"};
    static const char *const artic[3] = {"hypo", "medium", "hyper"};
    char name[256];
    emotion_name(x->emotion[0] ? x->emotion : "neutral", name, sizeof name);
    cli_buf b = {0};
    cli_buf_puts(&b, name);
    if (x->intensity < 1.0)
        cli_buf_printf(&b, " %.0f%%", x->intensity * 100.0);
    if (!isnan(x->tension) && x->tension != 0.0)
        level_text(&b, "tension", x->tension, tension);
    if (!isnan(x->articulation) && x->articulation != 0.0)
        level_text(&b, "articulation", x->articulation, artic);
    snprintf(label, cap, "%s", b.data ? b.data : "");
    cli_buf_free(&b);
}

void cli_expr_colour(const cli_expr *x, char colour[8], double *opacity)
{
    /* the recorded emotions in their order, then others by a hash */
    static const char *const recorded[EMOLIP_NEMOTIONS] = {
        "#9e9e9e", "#f4b400", "#00acc1", "#8e24aa", "#e53935", "#43a047", "#1e88e5"};
    static const char *const others[6] = {"#ff7043", "#5c6bc0", "#8d6e63",
                                          "#26a69a", "#ec407a", "#7cb342"};
    char name[256];
    emotion_name(x->emotion[0] ? x->emotion : "neutral", name, sizeof name);
    const char *c = NULL;
    int e = emolip_emotion_id_find(name);
    if (e >= 0)
        c = recorded[e];
    for (int i = 1; !c && i < EMOLIP_NEMOTIONS; i++) /* light-joy: joy's */
        if (strstr(name, emolip_emotion_id_name(i)))
            c = recorded[i];
    if (!c) {
        unsigned h = 5381;
        for (const unsigned char *p = (const unsigned char *)name; *p; p++)
            h = h * 33 + *p;
        c = others[h % 6];
    }
    snprintf(colour, 8, "%s", c);
    *opacity = 0.25 + 0.75 * x->intensity;
}

void cli_bands(const cli_utt *utts, size_t nutts, const cli_track *track,
               const cli_settings *base, cli_band **out, size_t *n)
{
    *out = NULL;
    *n = 0;
    int any = track != NULL;
    for (size_t u = 0; u < nutts; u++)
        any |= utts[u].nexpr > 0;
    if (!any)
        return;
    size_t cap = 0;
    cli_expr last;
    int64_t ticks = 0;
    for (size_t u = 0; u < nutts; u++)
        for (size_t i = 0; i < utts[u].n; i++) {
            const cli_phone *ph = &utts[u].phone[i];
            cli_expr x;
            cli_expr_effective(base, track, ticks + ph->ticks / 2,
                               ph->expr >= 0 ? &utts[u].expr[ph->expr] : NULL, &x);
            double t0 = (double)ticks / CLI_TICKS_PER_SECOND;
            ticks += ph->ticks;
            double t1 = (double)ticks / CLI_TICKS_PER_SECOND;
            if (*n > 0 && cli_expr_same(&x, &last)) {
                (*out)[*n - 1].end = t1;
                continue;
            }
            if (*n == cap) {
                cap = cap ? cap * 2 : 16;
                *out = cli_xrealloc(*out, cap * sizeof **out);
            }
            cli_band *b = &(*out)[(*n)++];
            b->start = t0;
            b->end = t1;
            cli_expr_label(&x, b->label, sizeof b->label);
            cli_expr_colour(&x, b->colour, &b->opacity);
            last = x;
        }
}
