/*
 * phonemes.c: the phoneme files read (emolip_phonemes_read) and what the
 * readers share: the result and its accessors, the options, the encodings
 * (UTF-16, BOMs, a trailing NUL or ^Z), the sniffer that tells a format
 * from the contents, and the hint naming it when a file is refused.
 *
 * The checks after every reader are the promises of the result: at least
 * one phoneme, none over 60 s (a file read in the wrong unit), and a
 * warning when the durations are implausible for speech.
 */
#include "readers.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- formats ---- */

static const struct {
    int format;
    const char *name;
    const char *extensions; /* space-separated, with the dot */
    const char *words;      /* in messages */
} formats[] = {
    {RD_SEGS, "segs", ".segs .festival .seg", "Festival segments or xlabel (END COLOUR PHONE after a '#' line)"},
    {RD_LAB, "lab", ".lab .htk .mocha", "HTK or MOCHA labels (START END PHONE)"},
    {RD_TIMIT, "timit", ".phn .wrd", "TIMIT labels (START END PHONE in samples)"},
    {RD_MLF, "mlf", ".mlf", "an HTK master label file (#!MLF!#)"},
    {RD_HTS, "hts", "", "HTS full-context labels (START END a^b-PHONE+c=...)"},
    {RD_PHO, "pho", ".pho", "MBROLA .pho (PHONE DURATION_MS [POSITION PITCH]...)"},
    {RD_TEXTGRID, "textgrid", ".textgrid", "a Praat TextGrid"},
    {RD_PARTITUR, "partitur", ".par", "a BAS Partitur file (MAU: tier)"},
    {RD_TSV, "tsv", ".tsv", "TSV (PHONE<TAB>DURATION_MS)"},
    {RD_JSON, "json", ".json", "emolip's JSON ({\"phonemes\": [...]})"},
    {RD_GENTLE, "gentle", "", "Gentle's alignment JSON ({\"words\": [...]})"},
};
#define NFORMATS (sizeof formats / sizeof formats[0])

static const struct {
    const char *alias;
    int format;
} aliases[] = {
    {"festival", RD_SEGS}, {"xlabel", RD_SEGS},   {"esps", RD_SEGS},
    {"htk", RD_LAB},       {"mocha", RD_LAB},     {"labels", RD_LAB},
    {"phn", RD_TIMIT},     {"htk-mlf", RD_MLF},   {"mbrola", RD_PHO},
    {"praat", RD_TEXTGRID}, {"bas", RD_PARTITUR}, {"par", RD_PARTITUR},
    {"maus", RD_PARTITUR},
};

static int lower(int c)
{
    return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c;
}

static int same_name(const char *a, const char *b)
{
    while (*a && lower((unsigned char)*a) == lower((unsigned char)*b))
        a++, b++;
    return *a == '\0' && *b == '\0';
}

static int format_parse(const char *name)
{
    for (size_t i = 0; i < NFORMATS; i++)
        if (same_name(name, formats[i].name))
            return formats[i].format;
    for (size_t i = 0; i < sizeof aliases / sizeof aliases[0]; i++)
        if (same_name(name, aliases[i].alias))
            return aliases[i].format;
    return -1;
}

static const char *format_name(int format)
{
    for (size_t i = 0; i < NFORMATS; i++)
        if (formats[i].format == format)
            return formats[i].name;
    return "auto";
}

static const char *format_words(int format)
{
    for (size_t i = 0; i < NFORMATS; i++)
        if (formats[i].format == format)
            return formats[i].words;
    return "phonemes";
}

static int format_from_source(const char *source)
{
    const char *base = source, *s;
    for (s = source; *s; s++)
        if (*s == '/' || *s == '\\')
            base = s + 1;
    const char *dot = strrchr(base, '.');
    if (!dot)
        return RD_AUTO;
    size_t n = strlen(dot);
    for (size_t i = 0; i < NFORMATS; i++) {
        const char *e = formats[i].extensions;
        while (*e) {
            size_t m = strcspn(e, " ");
            if (m == n) {
                size_t k = 0;
                while (k < n && lower((unsigned char)dot[k]) == e[k])
                    k++;
                if (k == n)
                    return formats[i].format;
            }
            e += m;
            while (*e == ' ')
                e++;
        }
    }
    return RD_AUTO;
}

EMOLIP_API const char *emolip_phonemes_format_name(size_t k)
{
    return k < NFORMATS ? formats[k].name : NULL;
}

EMOLIP_API const char *emolip_phonemes_format_find(const char *name)
{
    int f = name ? format_parse(name) : -1;
    return f < 0 ? NULL : format_name(f);
}

/* ---- buffers, numbers ---- */

int rd_buf_add(rd_buf *b, const void *p, size_t n)
{
    if (b->failed)
        return -1;
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 64;
        while (cap < b->len + n + 1)
            cap *= 2;
        char *d = realloc(b->data, cap);
        if (!d) {
            b->failed = 1;
            return -1;
        }
        b->data = d;
        b->cap = cap;
    }
    if (n)
        memcpy(b->data + b->len, p, n);
    b->len += n;
    b->data[b->len] = '\0';
    return 0;
}

void rd_buf_free(rd_buf *b)
{
    free(b->data);
    memset(b, 0, sizeof *b);
}

int rd_number(const char *s, double *out)
{
    return emo_parse_double(s, out);
}

int rd_whole(const char *s, long long *out)
{
    if (!s || !*s)
        return -1;
    /* the usual case: up to 18 digits, which no long long overflows */
    long long v = 0;
    size_t k = 0;
    while (k < 18 && (unsigned)(s[k] - '0') <= 9)
        v = v * 10 + (s[k++] - '0');
    if (s[k] == '\0') {
        *out = v;
        return 0;
    }
    char *end;
    errno = 0;
    v = strtoll(s, &end, 10);
    if (*end != '\0' || errno == ERANGE)
        return -1;
    *out = v;
    return 0;
}

int rd_is_number(const char *s)
{
    double v;
    return rd_number(s, &v) == 0;
}

int rd_is_whole(const char *s)
{
    long long v;
    return rd_whole(s, &v) == 0;
}

/* ---- errors, warnings, phonemes ---- */

int rd_error(rd *r, int line, int status, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (line > 0)
        return emo_err(r->err, r->errcap, status, "%s:%d: %s", r->source, line, msg);
    return emo_err(r->err, r->errcap, status, "%s: %s", r->source, msg);
}

int rd_warn(rd *r, int line, const char *fmt, ...)
{
    char msg[1024], full[1600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (line > 0)
        snprintf(full, sizeof full, "%s:%d: %s", r->source, line, msg);
    else
        snprintf(full, sizeof full, "%s: %s", r->source, msg);
    emolip_phonemes *o = r->out;
    if (o->nwarn == o->warncap) {
        size_t cap = o->warncap ? o->warncap * 2 : 4;
        rd_warning *w = realloc(o->warn, cap * sizeof *w);
        if (!w)
            return EMOLIP_ERR_NOMEM;
        o->warn = w;
        o->warncap = cap;
    }
    size_t n = strlen(full);
    char *t = malloc(n + 1);
    if (!t)
        return EMOLIP_ERR_NOMEM;
    memcpy(t, full, n + 1);
    o->warn[o->nwarn].text = t;
    o->warn[o->nwarn].line = line;
    o->nwarn++;
    return EMOLIP_OK;
}

int rd_add(rd *r, const char *symbol, int64_t ticks, int line)
{
    return rd_add_n(r, symbol, strlen(symbol), ticks, line);
}

/* What rd_add_n refuses, said out of its way (its usual case then saves
 * no registers for a call). */
enum { ADD_LONG, ADD_CONTROL, ADD_NEGATIVE, ADD_NOMEM, ADD_LATE };

static EMO_NOINLINE int add_refused(rd *r, int why, const char *symbol, size_t n, int line)
{
    int shown = n < 40 ? (int)n : 40; /* of the symbol, in messages */
    switch (why) {
    case ADD_LONG:
        return rd_error(r, line, EMOLIP_ERR_PARSE, "phoneme '%.*s...' is longer than %d bytes",
                        shown, symbol, EMOLIP_MAX_SYMBOL - 1);
    case ADD_CONTROL:
        return rd_error(r, line, EMOLIP_ERR_PARSE, "control character in phoneme '%.*s'",
                        shown, symbol);
    case ADD_NEGATIVE:
        return rd_error(r, line, EMOLIP_ERR_PARSE, "negative duration for '%.*s'", shown,
                        symbol);
    case ADD_NOMEM:
        return rd_error(r, 0, EMOLIP_ERR_NOMEM, "out of memory");
    default:
        return rd_error(r, line, EMOLIP_ERR_LIMIT, "'%.*s' would end after 1e10 s: no "
                        "utterance lasts that long", shown, symbol);
    }
}

/* The room the first phoneme makes: enough for the rest of the text, as
 * read by the readers that add a phoneme a line (those that add theirs
 * once all is read reserve their own), whose lines take four bytes at
 * least ("0 0", "a 1" or "a<TAB>1" and the LF); from 64 to 2^20 (a day of
 * speech). Nothing is counted, and the room that no phoneme reaches is
 * never touched (emolip_phonemes_read gives it back); the room doubles
 * when it falls short. So the phonemes of a long file are written once,
 * not copied at each doubling. */
#define FIRST_ROOM_MIN 64
#define FIRST_ROOM_MAX ((size_t)1 << 20)

static size_t first_room(const rd *r)
{
    size_t left = r->p && r->p < r->end ? (size_t)(r->end - r->p) : 0;
    size_t lines = left / 4 + 2; /* and the line being read, and a last without its LF */
    return lines < FIRST_ROOM_MIN ? FIRST_ROOM_MIN : lines > FIRST_ROOM_MAX ? FIRST_ROOM_MAX : lines;
}

void rd_reserve(rd *r, size_t n)
{
    emolip_phonemes *o = r->out;
    rd_phone *ph = n > o->cap && n <= SIZE_MAX / sizeof *ph ? realloc(o->ph, n * sizeof *ph)
                                                             : NULL;
    if (ph) {
        o->ph = ph;
        o->cap = n;
    }
}

/* rd_add_n of a phoneme for which there is no room yet. */
static EMO_NOINLINE int add_grown(rd *r, const char *symbol, size_t n, int64_t ticks, int line)
{
    emolip_phonemes *o = r->out;
    size_t cap = o->cap ? o->cap * 2 : first_room(r);
    rd_phone *ph = realloc(o->ph, cap * sizeof *ph);
    if (!ph && !o->cap && cap > FIRST_ROOM_MIN) /* no memory for the estimate */
        ph = malloc((cap = FIRST_ROOM_MIN) * sizeof *ph);
    if (!ph)
        return add_refused(r, ADD_NOMEM, symbol, n, line);
    o->ph = ph;
    o->cap = cap;
    return rd_add_n(r, symbol, n, ticks, line);
}

int rd_add_n(rd *r, const char *symbol, size_t n, int64_t ticks, int line)
{
    if (n >= EMOLIP_MAX_SYMBOL)
        return add_refused(r, ADD_LONG, symbol, n, line);
    for (size_t i = 0; i < n; i++)
        if ((unsigned char)symbol[i] < 0x20 || symbol[i] == 0x7f)
            return add_refused(r, ADD_CONTROL, symbol, n, line);
    if (ticks < 0)
        return add_refused(r, ADD_NEGATIVE, symbol, n, line);
    emolip_phonemes *o = r->out;
    if (o->n == o->cap)
        return add_grown(r, symbol, n, ticks, line);
    /* 1e17 ticks (317 years) at most, so that no sum of two overflows */
    if (ticks > (int64_t)1e17 || o->end > (int64_t)1e17)
        return add_refused(r, ADD_LATE, symbol, n, line);
    rd_phone *ph = &o->ph[o->n];
    for (size_t i = 0; i < n; i++) /* a symbol is short: a loop costs less than a call */
        ph->symbol[i] = symbol[i];
    ph->symbol[n] = '\0';
    ph->start = o->end;
    ph->line = line;
    ph->expr = -1;
    o->end += ticks;
    o->n++;
    return EMOLIP_OK;
}

int rd_add_span(rd *r, const char *symbol, int64_t start, int64_t end, int line)
{
    int64_t prev = r->out->end;
    int rc;
    if (end < start)
        return rd_error(r, line, EMOLIP_ERR_PARSE, "ends before it starts");
    if (start < prev)
        return rd_error(r, line, EMOLIP_ERR_PARSE,
                        "starts before the previous label ends (labels overlap)");
    if (start > prev && (rc = rd_add(r, "", start - prev, line)) != EMOLIP_OK)
        return rc;
    return rd_add(r, symbol, end - start, line);
}

void rd_expr_clear(rd_expr *x)
{
    memset(x, 0, sizeof *x);
    x->intensity = 1.0;
    x->tension = NAN;
    x->articulation = NAN;
}

static int same_level(double a, double b)
{
    return (isnan(a) && isnan(b)) || a == b;
}

int rd_set_expr(rd *r, size_t phone, const rd_expr *x)
{
    emolip_phonemes *o = r->out;
    size_t i;
    for (i = 0; i < o->nexpr; i++) {
        const rd_expr *e = &o->expr[i];
        if (strcmp(e->emotion, x->emotion) == 0 && e->intensity == x->intensity &&
            same_level(e->tension, x->tension) &&
            same_level(e->articulation, x->articulation) && e->line == x->line)
            break;
    }
    if (i == o->nexpr) {
        if (o->nexpr == o->exprcap) {
            size_t cap = o->exprcap ? o->exprcap * 2 : 8;
            rd_expr *e = realloc(o->expr, cap * sizeof *e);
            if (!e)
                return rd_error(r, 0, EMOLIP_ERR_NOMEM, "out of memory");
            o->expr = e;
            o->exprcap = cap;
        }
        o->expr[o->nexpr++] = *x;
    }
    o->ph[phone].expr = (int)i;
    return EMOLIP_OK;
}

int rd_share(const char *s, double *out)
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
    if (rd_number(buf, &v) != 0)
        return -1;
    v *= scale;
    if (!(v >= 0.0 && v <= 1.0))
        return -1;
    *out = v;
    return 0;
}

int rd_level(const char *text, int articulation, double *out)
{
    int param = articulation ? EMOLIP_PARAM_ARTICULATION : EMOLIP_PARAM_TENSION;
    return emolip_param_parse(param, text, out) == EMOLIP_OK ? 0 : -1;
}

int rd_expr_emotion(rd_expr *x, const char *text, char *why, size_t cap)
{
    const char *s = text;
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strcspn(s, " \t");
    if (n == 0) {
        snprintf(why, cap, "no emotion named");
        return -1;
    }
    if (n >= sizeof x->emotion) {
        snprintf(why, cap, "emotion name longer than %d bytes", (int)sizeof x->emotion - 1);
        return -1;
    }
    char name[sizeof x->emotion];
    memcpy(name, s, n);
    name[n] = '\0';
    const char *rest = s + n;
    while (*rest == ' ' || *rest == '\t')
        rest++;
    double intensity = 1.0;
    if (*rest) {
        char tail[64];
        size_t m = strcspn(rest, " \t");
        const char *after = rest + m;
        while (*after == ' ' || *after == '\t')
            after++;
        int bad = m >= sizeof tail || *after;
        if (!bad) {
            memcpy(tail, rest, m);
            tail[m] = '\0';
            bad = rd_share(tail, &intensity) != 0;
        }
        if (bad) {
            snprintf(why, cap, "'%s': expected an emotion and an optional intensity from 0 "
                     "to 1 (or 0%% to 100%%)", text);
            return -1;
        }
    }
    memcpy(x->emotion, name, n + 1);
    x->intensity = intensity;
    return 0;
}

/* ---- lines and tokens ---- */

int rd_next_line(rd *r, const char **s, size_t *n)
{
    if (r->p >= r->end)
        return 0;
    const char *start = r->p, *q = r->p;
    while (q < r->end && *q != '\n' && *q != '\r')
        q++;
    r->line++;
    *s = start;
    *n = (size_t)(q - start);
    if (q < r->end && *q == '\r' && q + 1 < r->end && q[1] == '\n')
        q++;
    r->p = q < r->end ? q + 1 : q;
    if (memchr(start, '\0', *n))
        return rd_error(r, r->line, EMOLIP_ERR_PARSE,
                        "NUL byte in the text (is this a binary file?)");
    return 1;
}

int rd_split(rd *r, const char *s, size_t n, char comment, rd_tokens *t)
{
    if (n > RD_MAX_LINE)
        return rd_error(r, r->line, EMOLIP_ERR_LIMIT, "line longer than %d bytes",
                        RD_MAX_LINE);
    memcpy(t->buf, s, n);
    t->buf[n] = '\0';
    if (comment) {
        char *c = strchr(t->buf, comment);
        if (c)
            *c = '\0';
    }
    t->n = 0;
    char *p = t->buf;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\f' || *p == '\v')
            p++;
        if (!*p)
            break;
        if (t->n == RD_MAX_TOKENS)
            return rd_error(r, r->line, EMOLIP_ERR_LIMIT, "more than %d fields",
                            RD_MAX_TOKENS);
        t->tok[t->n++] = p;
        while (*p && *p != ' ' && *p != '\t' && *p != '\f' && *p != '\v')
            p++;
        if (*p)
            *p++ = '\0';
    }
    return EMOLIP_OK;
}

int rd_next_tokens(rd *r, char comment, rd_tokens *t)
{
    const char *s;
    size_t n;
    for (;;) {
        int rc = rd_next_line(r, &s, &n);
        if (rc <= 0)
            return rc;
        if ((rc = rd_split(r, s, n, comment, t)) != EMOLIP_OK)
            return rc;
        if (t->n > 0)
            return 1;
    }
}

/* ---- encodings ---- */

static int put_utf8(rd_buf *b, unsigned long c)
{
    char s[4];
    size_t n;
    if (c < 0x80) {
        s[0] = (char)c;
        n = 1;
    } else if (c < 0x800) {
        s[0] = (char)(0xC0 | (c >> 6));
        s[1] = (char)(0x80 | (c & 0x3F));
        n = 2;
    } else if (c < 0x10000) {
        s[0] = (char)(0xE0 | (c >> 12));
        s[1] = (char)(0x80 | ((c >> 6) & 0x3F));
        s[2] = (char)(0x80 | (c & 0x3F));
        n = 3;
    } else {
        s[0] = (char)(0xF0 | (c >> 18));
        s[1] = (char)(0x80 | ((c >> 12) & 0x3F));
        s[2] = (char)(0x80 | ((c >> 6) & 0x3F));
        s[3] = (char)(0x80 | (c & 0x3F));
        n = 4;
    }
    return rd_buf_add(b, s, n);
}

/* Praat writes UTF-16 with a byte-order mark when a label needs it. */
static int utf16_to_utf8(const unsigned char *p, size_t n, int big, rd_buf *out)
{
    rd_buf_add(out, "", 0);
    for (size_t i = 0; i + 1 < n; i += 2) {
        unsigned long c = big ? (unsigned long)(p[i] << 8 | p[i + 1])
                              : (unsigned long)(p[i] | p[i + 1] << 8);
        if (c >= 0xD800 && c < 0xDC00 && i + 3 < n) {
            unsigned long d = big ? (unsigned long)(p[i + 2] << 8 | p[i + 3])
                                  : (unsigned long)(p[i + 2] | p[i + 3] << 8);
            if (d >= 0xDC00 && d < 0xE000) {
                c = 0x10000 + ((c - 0xD800) << 10) + (d - 0xDC00);
                i += 2;
            }
        }
        put_utf8(out, c);
    }
    return out->failed ? -1 : 0;
}

/* ---- the sniffer ---- */

#define SNIFF_LINES 40

typedef struct sniff_line {
    char tok[4][64];
    int ntok; /* all of them, though at most 4 are kept */
    int tabs; /* the line has a tab */
    int semicolon; /* a ';' field follows the third */
} sniff_line;

static int sniff_lines(const char *text, size_t len, sniff_line *out, int *festival_hash)
{
    int n = 0, comments = 0;
    *festival_hash = 0;
    const char *p = text, *end = text + len;
    for (int lines = 0; p < end && n < SNIFF_LINES && lines < 4 * SNIFF_LINES; lines++) {
        const char *e = p;
        while (e < end && *e != '\n' && *e != '\r')
            e++;
        sniff_line l;
        memset(&l, 0, sizeof l);
        for (const char *q = p; q < e;) {
            while (q < e && (*q == ' ' || *q == '\t'))
                l.tabs |= *q++ == '\t';
            if (q >= e)
                break;
            const char *t = q;
            while (q < e && *q != ' ' && *q != '\t')
                q++;
            if (l.ntok < 4)
                snprintf(l.tok[l.ntok], sizeof l.tok[0], "%.*s", (int)(q - t), t);
            if (l.ntok >= 2 && *t == ';')
                l.semicolon = 1;
            l.ntok++;
        }
        p = e < end ? e + 1 : e;
        if (l.ntok == 0)
            continue;
        /* the '#' alone that ends a Festival header (whose lines are not
         * comments; a bare '#' among comments is one more) */
        if (l.ntok == 1 && strcmp(l.tok[0], "#") == 0 && !comments && !*festival_hash) {
            *festival_hash = 1;
            n = 0; /* the segments follow it */
            continue;
        }
        if (l.tok[0][0] == ';' ||
            (l.tok[0][0] == '#' && !(l.ntok >= 2 && l.tok[0][1] == '\0' &&
                                     rd_is_number(l.tok[1])))) {
            comments++;
            continue; /* MBROLA and TSV comments */
        }
        out[n++] = l;
    }
    return n;
}

static int has(const char *text, size_t len, size_t head, const char *word)
{
    size_t m = strlen(word);
    if (head > len)
        head = len;
    for (size_t k = 0; k + m <= head; k++)
        if (memcmp(text + k, word, m) == 0)
            return 1;
    return 0;
}

static int sniff(const char *text, size_t len, int *sure)
{
    *sure = 0;
    size_t head = len < 512 ? len : 512;
    size_t i = 0;
    while (i < len && strchr(" \t\r\n", text[i]) && text[i])
        i++;
    if (i == len)
        return RD_NOT_EMPTY;
    if (len >= 12 && memcmp(text, "RIFF", 4) == 0 && memcmp(text + 8, "WAVE", 4) == 0)
        return RD_NOT_AUDIO;
    if (len >= 12 && memcmp(text, "ooBinaryFile", 12) == 0)
        return *sure = 1, RD_TEXTGRID;
    if (memchr(text, '\0', head))
        return RD_NOT_BINARY; /* the reader names the line of the NUL byte */
    if (has(text, len, head, "ooTextFile") ||
        has(text, len, head, "Praat chronological TextGrid"))
        return *sure = 1, RD_TEXTGRID;
    if (has(text, len, head, "#!MLF!#"))
        return *sure = 1, RD_MLF;
    int four = len - i >= 4; /* the text need not end in a NUL */
    if ((four && memcmp(text + i, "LHD:", 4) == 0) || has(text, len, head, "\nLBD:") ||
        has(text, len, head, "\nMAU:") || (four && memcmp(text + i, "MAU:", 4) == 0))
        return *sure = 1, RD_PARTITUR;
    if (text[i] == '{' || text[i] == '[') {
        /* Gentle: {"transcript": ..., "words": [{"alignedWord" ...}]} */
        if (has(text, len, len, "\"alignedWord\"") ||
            (has(text, len, len, "\"transcript\"") && has(text, len, len, "\"words\"")))
            return *sure = 1, RD_GENTLE;
        return *sure = 1, RD_JSON;
    }
    static const size_t nlines = SNIFF_LINES;
    sniff_line l[SNIFF_LINES];
    int hash;
    int n = sniff_lines(text, len, l, &hash);
    (void)nlines;
    /* the first line that is not a comment names an emolip data file */
    const char *q = text + i;
    while (q < text + len && *q == '#') {
        while (q < text + len && *q != '\n')
            q++;
        while (q < text + len && strchr(" \t\r\n", *q) && *q)
            q++;
    }
    if ((size_t)(text + len - q) >= 7 && strncmp(q, "emolip-", 7) == 0)
        return RD_NOT_DATA;
    if (n == 0) /* comments only: the reader says what it makes of them */
        return hash ? RD_SEGS : RD_AUTO;
    /* "2.1 NAME FPS NFRAMES" (or 2.0; a name may have spaces), then 68 or
     * 69 mask flags */
    if (l[0].ntok >= 4 && (strcmp(l[0].tok[0], "2.1") == 0 || strcmp(l[0].tok[0], "2.0") == 0) &&
        (l[0].ntok > 4 || rd_is_number(l[0].tok[2])) &&
        (n < 2 || l[1].ntok == EMOLIP_NFAPS || l[1].ntok == EMOLIP_NFAPS + 1))
        return RD_NOT_FAP;
    if (same_name(l[0].tok[0], "time") || strncmp(l[0].tok[0], "time,", 5) == 0 ||
        strncmp(l[0].tok[0], "TIME,", 5) == 0)
        return RD_NOT_CURVES;
    if (hash)
        return *sure = 1, RD_SEGS;
    int lab = 0, contiguous = 0, segs = 0, tsv = 0, pho = 0, whole = 0, hts = 0, semi = 0;
    double spans[SNIFF_LINES]; /* the labels' durations */
    int nspans = 0;
    for (int k = 0; k < n; k++) {
        const sniff_line *s = &l[k];
        int num0 = rd_is_number(s->tok[0]), num1 = s->ntok > 1 && rd_is_number(s->tok[1]);
        if (s->ntok >= 3 && num0 && num1 && !rd_is_number(s->tok[2])) {
            lab++;
            double a = 0.0, b = 0.0;
            rd_number(s->tok[0], &a);
            rd_number(s->tok[1], &b);
            spans[nspans++] = b - a;
            if (k > 0 && l[k - 1].ntok >= 3 && rd_is_number(l[k - 1].tok[1])) {
                double prev;
                rd_number(l[k - 1].tok[1], &prev);
                contiguous += a == prev && b >= a;
            } else {
                contiguous += b >= a && a == 0;
            }
            segs += (s->ntok == 3 || s->semicolon) && rd_is_whole(s->tok[1]);
            semi += s->semicolon;
            whole += rd_is_whole(s->tok[0]) && rd_is_whole(s->tok[1]);
            char centre[EMOLIP_MAX_SYMBOL];
            hts += rd_hts_centre(s->tok[2], centre, sizeof centre) == 0;
        } else if (s->ntok == 2 && num0 && rd_is_whole(s->tok[1]) && !s->tabs) {
            /* an xlabel line with an empty label (a silence) */
            lab++;
            segs++;
        }
        if (!num0 && num1) {
            tsv += s->tabs && s->ntok <= 6;
            pho += (s->ntok - 2) % 2 == 0;
        }
    }
    int header = l[0].ntok >= 2 && !rd_is_number(l[0].tok[1]) &&
                 (same_name(l[0].tok[0], "phone") || same_name(l[0].tok[0], "phoneme") ||
                  same_name(l[0].tok[0], "symbol") || same_name(l[0].tok[0], "label") ||
                  same_name(l[0].tok[0], "segment"));
    int data = n - header;
    if (lab == n && hts * 5 >= n * 4)
        return *sure = 1, RD_HTS; /* START END a^b-PHONE+c=... */
    int bare_hts = 0; /* full-context labels without times */
    for (int k = 0; k < n; k++) {
        char centre[EMOLIP_MAX_SYMBOL];
        bare_hts += l[k].ntok == 1 && strchr(l[k].tok[0], '^') &&
                    rd_hts_centre(l[k].tok[0], centre, sizeof centre) == 0;
    }
    if (bare_hts == n)
        return *sure = 1, RD_HTS;
    if (lab == n && semi > 0 && segs == n)
        return RD_SEGS; /* xlabel with ';' fields */
    if (lab == n && contiguous * 5 >= n * 4) {
        /* TIMIT: sample numbers from 0, its h# first, and phones of 5 to
         * 500 ms at 16 kHz (in HTK's 100 ns they would be 50 us to 5 ms) */
        /* the median: TIMIT's h# at the end may last seconds */
        for (int a = 1; a < nspans; a++)
            for (int b = a; b > 0 && spans[b - 1] > spans[b]; b--) {
                double t = spans[b];
                spans[b] = spans[b - 1];
                spans[b - 1] = t;
            }
        double median = nspans ? spans[nspans / 2] : 0;
        if (whole == n && strcmp(l[0].tok[2], "h#") == 0 && median >= 80 && median <= 8000)
            return *sure = 1, RD_TIMIT;
        return RD_LAB; /* START END PHONE, each starting where the last ended */
    }
    if (lab == n && segs == n)
        return RD_SEGS; /* END COLOUR PHONE, without its header */
    if (lab == n)
        return RD_LAB;
    if (data > 0 && tsv == data && (header || l[header].tabs))
        return RD_TSV;
    if (data > 0 && pho == data)
        return RD_PHO;
    if (header)
        return RD_TSV;
    return RD_AUTO;
}

static const char *sniff_name(int what)
{
    switch (what) {
    case RD_NOT_FAP: return "fap";
    case RD_NOT_DATA: return "emolip-data";
    case RD_NOT_CURVES: return "curves";
    case RD_NOT_AUDIO: return "wav";
    case RD_NOT_BINARY: return "binary";
    case RD_NOT_EMPTY: return "empty";
    case RD_AUTO: return NULL;
    default: return format_name(what);
    }
}

/* Undoes what is not the format's: a UTF-16 text becomes UTF-8 (into
 * conv), a UTF-8 BOM goes, and so do NUL and ^Z bytes at the very end
 * (MBROLA's own test files end in one; DOS editors wrote ^Z). */
static int decode(const char **text, size_t *len, rd_buf *conv)
{
    const unsigned char *u = (const unsigned char *)*text;
    size_t n = *len;
    if (n >= 12 && memcmp(u, "ooBinaryFile", 12) == 0)
        return 0; /* bytes, not text */
    if (n >= 2 && ((u[0] == 0xFF && u[1] == 0xFE) || (u[0] == 0xFE && u[1] == 0xFF))) {
        if (utf16_to_utf8(u + 2, n - 2, u[0] == 0xFE, conv) != 0)
            return -1;
        *text = conv->data;
        *len = conv->len;
    } else if (n >= 3 && u[0] == 0xEF && u[1] == 0xBB && u[2] == 0xBF) {
        *text += 3;
        *len -= 3;
    }
    while (*len > 0 && ((*text)[*len - 1] == '\0' || (*text)[*len - 1] == 0x1A))
        (*len)--;
    return 0;
}

EMOLIP_API const char *emolip_phonemes_sniff(const char *text, size_t len)
{
    if (!text && len)
        return NULL;
    rd_buf conv = {0};
    const char *t = text ? text : "";
    if (decode(&t, &len, &conv) != 0) {
        rd_buf_free(&conv);
        return NULL;
    }
    int sure;
    const char *name = sniff_name(sniff(t, len, &sure));
    rd_buf_free(&conv);
    return name;
}

/* ---- the result ---- */

EMOLIP_API void emolip_phonemes_free(emolip_phonemes *p)
{
    if (!p)
        return;
    for (size_t i = 0; i < p->nwarn; i++)
        free(p->warn[i].text);
    free(p->warn);
    free(p->ph);
    free(p->expr);
    free(p);
}

EMOLIP_API const char *emolip_phonemes_format(const emolip_phonemes *p)
{
    return p ? p->format : "";
}

EMOLIP_API const char *emolip_phonemes_tier(const emolip_phonemes *p)
{
    return p ? p->tier : "";
}

EMOLIP_API size_t emolip_phonemes_count(const emolip_phonemes *p)
{
    return p ? p->n : 0;
}

static const rd_phone *phone_at(const emolip_phonemes *p, size_t i)
{
    return p && i < p->n ? &p->ph[i] : NULL;
}

EMOLIP_API const char *emolip_phonemes_symbol(const emolip_phonemes *p, size_t i)
{
    const rd_phone *ph = phone_at(p, i);
    return ph ? ph->symbol : "";
}

EMOLIP_API double emolip_phonemes_start(const emolip_phonemes *p, size_t i)
{
    const rd_phone *ph = phone_at(p, i);
    return ph ? (double)ph->start / (double)RD_TICKS : 0.0;
}

EMOLIP_API double emolip_phonemes_duration(const emolip_phonemes *p, size_t i)
{
    return phone_at(p, i) ? (double)rd_phone_ticks(p, i) / (double)RD_TICKS : 0.0;
}

EMOLIP_API int64_t emolip_phonemes_start_ticks(const emolip_phonemes *p, size_t i)
{
    const rd_phone *ph = phone_at(p, i);
    return ph ? ph->start : 0;
}

EMOLIP_API int64_t emolip_phonemes_duration_ticks(const emolip_phonemes *p, size_t i)
{
    return phone_at(p, i) ? rd_phone_ticks(p, i) : 0;
}

EMOLIP_API int emolip_phonemes_stress(const emolip_phonemes *p, size_t i)
{
    (void)p, (void)i; /* no format read gives one yet */
    return EMOLIP_STRESS_AUTO;
}

EMOLIP_API int emolip_phonemes_line(const emolip_phonemes *p, size_t i)
{
    const rd_phone *ph = phone_at(p, i);
    return ph ? ph->line : -1;
}

EMOLIP_API const char *emolip_phonemes_emotion(const emolip_phonemes *p, size_t i,
                                               double *intensity, int *line)
{
    const rd_phone *ph = phone_at(p, i);
    const rd_expr *x = ph && ph->expr >= 0 ? &p->expr[ph->expr] : NULL;
    if (intensity)
        *intensity = x && x->emotion[0] ? x->intensity : 1.0;
    if (line)
        *line = x && x->emotion[0] ? x->line : 0;
    return x && x->emotion[0] ? x->emotion : NULL;
}

EMOLIP_API double emolip_phonemes_level(const emolip_phonemes *p, size_t i, int param)
{
    const rd_phone *ph = phone_at(p, i);
    const rd_expr *x = ph && ph->expr >= 0 ? &p->expr[ph->expr] : NULL;
    if (!x)
        return NAN;
    if (param == EMOLIP_PARAM_TENSION)
        return x->tension;
    if (param == EMOLIP_PARAM_ARTICULATION)
        return x->articulation;
    return NAN;
}

EMOLIP_API size_t emolip_phonemes_warning_count(const emolip_phonemes *p)
{
    return p ? p->nwarn : 0;
}

EMOLIP_API const char *emolip_phonemes_warning(const emolip_phonemes *p, size_t k, int *line)
{
    if (!p || k >= p->nwarn) {
        if (line)
            *line = 0;
        return NULL;
    }
    if (line)
        *line = p->warn[k].line;
    return p->warn[k].text;
}

/* ---- options ---- */

static int time_unit(rd *r, const char *v)
{
    static const struct {
        const char *name;
        double ticks;
    } units[] = {{"s", 1e7}, {"sec", 1e7}, {"seconds", 1e7}, {"ms", 1e4},
                 {"us", 10},  {"100ns", 1}, {"htk", 1}};
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (same_name(v, units[i].name)) {
            r->unit = units[i].ticks;
            return 0;
        }
    /* a sample rate: 16000, 16000Hz, 16kHz */
    char num[64];
    size_t n = strlen(v);
    if (n == 0 || n >= sizeof num)
        return -1;
    memcpy(num, v, n + 1);
    double scale = 1;
    if (n > 3 && same_name(num + n - 3, "khz")) {
        num[n - 3] = '\0';
        scale = 1000;
    } else if (n > 2 && same_name(num + n - 2, "hz")) {
        num[n - 2] = '\0';
    }
    double rate;
    if (rd_number(num, &rate) != 0 || !(rate * scale >= 1 && rate * scale <= 1e7))
        return -1;
    r->unit = 1e7 / (rate * scale);
    return 0;
}

static int take_options(rd *r, const char *const *options)
{
    for (size_t i = 0; options && options[i]; i += 2) {
        const char *k = options[i], *v = options[i + 1];
        if (!v)
            return emo_err(r->err, r->errcap, EMOLIP_ERR_ARG, "option '%s' has no value", k);
        if (strcmp(k, "source") == 0)
            r->source = v;
        else if (strcmp(k, "tier") == 0)
            r->tier = *v ? v : NULL;
        else if (strcmp(k, "speaker") == 0)
            r->speaker = *v ? v : NULL;
        else if (strcmp(k, "utterance") == 0)
            r->utterance = *v ? v : NULL;
        else if (strcmp(k, "time_unit") == 0) {
            r->unit_name = v;
            if (*v && time_unit(r, v) != 0)
                return emo_err(r->err, r->errcap, EMOLIP_ERR_ARG,
                               "time unit '%s' is not s, ms, us, 100ns or a sample rate "
                               "(16000, 16kHz)", v);
        } else
            return emo_err(r->err, r->errcap, EMOLIP_ERR_ARG,
                           "unknown option '%s' (source, tier, speaker, utterance, "
                           "time_unit)", k);
    }
    return EMOLIP_OK;
}

/* ---- reading ---- */

static int not_phonemes(rd *r, int what)
{
    switch (what) {
    case RD_NOT_FAP:
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "an MPEG-4 .fap animation, not phonemes with "
                        "durations");
    case RD_NOT_DATA:
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "an emolip data file, not phonemes");
    case RD_NOT_CURVES:
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "measured curves (time and labial "
                        "parameters), not phonemes");
    case RD_NOT_AUDIO:
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "audio (WAV), not phonemes with durations");
    case RD_NOT_BINARY:
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "not text");
    default:
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "empty: no phonemes");
    }
}

static int read_format(rd *r, int format)
{
    switch (format) {
    case RD_SEGS: return rd_read_segs(r);
    case RD_LAB: case RD_TIMIT: return rd_read_lab(r, format);
    case RD_MLF: return rd_read_mlf(r);
    case RD_HTS: return rd_read_hts(r);
    case RD_PHO: return rd_read_pho(r);
    case RD_TEXTGRID: return rd_read_textgrid(r);
    case RD_PARTITUR: return rd_read_partitur(r);
    case RD_TSV: return rd_read_tsv(r);
    case RD_JSON: return rd_read_json(r);
    case RD_GENTLE: return rd_read_gentle(r);
    default:
        return rd_error(r, 0, EMOLIP_ERR_PARSE,
                        "cannot tell the input format from its name or its contents; name "
                        "it (segs, lab, timit, mlf, hts, pho, textgrid, partitur, tsv, json, "
                        "gentle)");
    }
}

/* Durations no speech has, for a file whose times may be in another unit
 * (a TIMIT file read as HTK labels lasts 1/625 of its length). */
static int check_plausible(rd *r, int seen, int fmt)
{
    int64_t speech = 0;
    size_t n = 0;
    for (size_t i = 0; i < r->out->n; i++)
        if (r->out->ph[i].symbol[0]) {
            speech += rd_phone_ticks(r->out, i);
            n++;
        }
    if (n < 3)
        return EMOLIP_OK;
    double mean = (double)speech / (double)n / (double)RD_TICKS;
    if (mean < 0.005 || mean > 2.0)
        return rd_warn(r, 0, "the phonemes last %.4g ms on average, which no speech does: "
                       "are the times in another unit? (--time-unit names it: s, ms, 100ns "
                       "or a sample rate such as 16000)%s", mean * 1000,
                       seen == RD_TIMIT && fmt != RD_TIMIT
                           ? "; the file looks like TIMIT's sample numbers: read it as "
                             "format \"timit\""
                           : "");
    return EMOLIP_OK;
}

EMOLIP_API int emolip_phonemes_read(emolip_phonemes **out, const char *text, size_t len,
                                    const char *format, const char *const *options,
                                    char *err, size_t errcap)
{
    if (err && errcap)
        err[0] = '\0';
    if (out)
        *out = NULL;
    if (!out || (!text && len))
        return emo_err(err, errcap, EMOLIP_ERR_ARG, "emolip_phonemes_read: NULL argument");
    rd r;
    memset(&r, 0, sizeof r);
    r.source = "<text>";
    r.err = err;
    r.errcap = errcap;
    int rc = take_options(&r, options);
    if (rc != EMOLIP_OK)
        return rc;
    if (len > EMO_MAX_FILE_BYTES)
        return rd_error(&r, 0, EMOLIP_ERR_LIMIT, "larger than %u bytes",
                        (unsigned)EMO_MAX_FILE_BYTES);
    int fmt = RD_AUTO, named = 0;
    if (format && !same_name(format, "auto")) {
        fmt = format_parse(format);
        if (fmt < 0)
            return emo_err(err, errcap, EMOLIP_ERR_ARG, "unknown phoneme format '%s' (segs, "
                           "lab, timit, mlf, hts, pho, textgrid, partitur, tsv, json, gentle)",
                           format);
        named = 1;
    } else if (!format) {
        fmt = format_from_source(r.source);
    }
    emolip_phonemes *p = calloc(1, sizeof *p);
    if (!p)
        return emo_err(err, errcap, EMOLIP_ERR_NOMEM, "out of memory");
    emo_strlcpy(p->source, r.source, sizeof p->source);
    r.out = p;
    rd_buf conv = {0};
    if (!text)
        text = "";
    if (decode(&text, &len, &conv) != 0) {
        rd_buf_free(&conv);
        emolip_phonemes_free(p);
        return emo_err(err, errcap, EMOLIP_ERR_NOMEM, "out of memory");
    }
    int sure;
    int seen = sniff(text, len, &sure);
    if (seen == RD_NOT_BINARY && fmt != RD_AUTO)
        seen = RD_AUTO; /* the reader names the line of the NUL byte */
    if (seen >= RD_NOT_FAP) {
        rc = not_phonemes(&r, seen);
    } else {
        if (fmt == RD_AUTO)
            fmt = seen;
        /* .lab is HTK's, HTS's, festvox's xlabel and TIMIT's in other
         * extensions: a .lab file whose contents say which is read as that */
        if (!named && fmt == RD_LAB && sure &&
            (seen == RD_TIMIT || seen == RD_HTS || seen == RD_SEGS || seen == RD_MLF))
            fmt = seen;
        /* and .json is emolip's and Gentle's */
        if (!named && fmt == RD_JSON && seen == RD_GENTLE)
            fmt = seen;
        r.text = r.p = text;
        r.end = text + len;
        rc = read_format(&r, fmt);
        if (rc == EMOLIP_OK && p->n == 0)
            rc = rd_error(&r, 0, EMOLIP_ERR_PARSE, "no phonemes");
        /* a duration no phoneme has: the file is not what its name says */
        for (size_t i = 0; rc == EMOLIP_OK && i < p->n; i++)
            if (rd_phone_ticks(p, i) > RD_MAX_PHONEME_TICKS)
                rc = rd_error(&r, p->ph[i].line, EMOLIP_ERR_LIMIT,
                              "'%s' would last %.0f s: no phoneme lasts more than 60 s",
                              p->ph[i].symbol, (double)rd_phone_ticks(p, i) / RD_TICKS);
        if (rc == EMOLIP_OK)
            rc = check_plausible(&r, seen, fmt);
        /* an option the format has no use for is said, not dropped silently */
        if (rc == EMOLIP_OK && r.tier && fmt != RD_TEXTGRID && fmt != RD_PARTITUR)
            rc = rd_warn(&r, 0, "the tier '%s' is not used: %s has no tiers", r.tier,
                         format_words(fmt));
        if (rc == EMOLIP_OK && r.speaker && fmt != RD_TEXTGRID)
            rc = rd_warn(&r, 0, "the speaker '%s' is not used: %s has no speakers' tiers",
                         r.speaker, format_words(fmt));
        if (rc == EMOLIP_OK && r.utterance && fmt != RD_MLF)
            rc = rd_warn(&r, 0, "the utterance '%s' is not used: %s is not a master label "
                         "file", r.utterance, format_words(fmt));
        if (rc == EMOLIP_OK && r.unit > 0 && fmt != RD_LAB && fmt != RD_TIMIT && fmt != RD_MLF &&
            fmt != RD_HTS && fmt != RD_PARTITUR)
            rc = rd_warn(&r, 0, "the time unit '%s' is not used: %s says its own", r.unit_name,
                         format_words(fmt));
        if (rc != EMOLIP_OK && rc != EMOLIP_ERR_NOMEM && seen != RD_AUTO && seen != fmt &&
            seen < RD_NOT_FAP && err && errcap) {
            size_t used = strlen(err);
            if (used + 1 < errcap)
                snprintf(err + used, errcap - used,
                         "\nhint: %s looks like %s, not %s; read it as format \"%s\"",
                         r.source, format_words(seen), format_words(fmt), format_name(seen));
        }
        snprintf(p->format, sizeof p->format, "%s", format_name(fmt));
    }
    rd_buf_free(&conv);
    if (rc != EMOLIP_OK) {
        emolip_phonemes_free(p);
        return rc;
    }
    if (p->cap > p->n) { /* the room no phoneme took */
        rd_phone *ph = realloc(p->ph, p->n * sizeof *ph);
        if (ph) {
            p->ph = ph;
            p->cap = p->n;
        }
    }
    *out = p;
    return EMOLIP_OK;
}
