/*
 * readers.h: what the phoneme readers share (src/readers/). Not installed.
 *
 *   phonemes.c   the emolip_phonemes handle and its accessors, options,
 *                encodings, the sniffer and its hints, the dispatch
 *   lines.c      the formats of one record a line: Festival segments and
 *                xlabel, HTK/MOCHA labels, TIMIT, HTK master label files,
 *                HTS full-context labels, MBROLA .pho, TSV, BAS Partitur
 *   textgrid.c   Praat TextGrids (long, short, chronological, binary) and
 *                the choice of the phone tier
 *   json.c       a small JSON parser, emolip's JSON phonemes and Gentle's
 *                alignment JSON
 *
 * Every reader appends phonemes with rd_add and fails with rd_error
 * ("source:line: message" into the caller's buffer, and a status). */
#ifndef EMOLIP_READERS_H
#define EMOLIP_READERS_H

#include "../internal.h"

#include <stdint.h>

#define RD_TICKS 10000000LL /* 100 ns a second */
#define RD_MAX_LINE 4096
#define RD_MAX_TOKENS 64
/* The library takes phonemes of up to 60 s (emolip_session_push). */
#define RD_MAX_PHONEME_TICKS (60 * RD_TICKS)

enum rd_format {
    RD_AUTO = 0,
    RD_SEGS,
    RD_LAB,
    RD_TIMIT,
    RD_MLF,
    RD_HTS,
    RD_PHO,
    RD_TEXTGRID,
    RD_PARTITUR,
    RD_TSV,
    RD_JSON,
    RD_GENTLE,
    RD_NFORMATS,
    /* what the sniffer finds that is not phonemes */
    RD_NOT_FAP = 100,
    RD_NOT_DATA,
    RD_NOT_CURVES,
    RD_NOT_AUDIO,
    RD_NOT_BINARY,
    RD_NOT_EMPTY
};

/* A phoneme read. Phonemes follow each other, each from where the one
 * before ends (emolip_phonemes.end closes the last), so its start is all
 * the time a phoneme keeps (rd_phone_ticks); no format read gives a stress
 * yet. 48 bytes, which a long file touches page by page. */
typedef struct rd_phone {
    char symbol[EMOLIP_MAX_SYMBOL];
    int64_t start;
    int line;
    int expr; /* index into the expressions, or -1 */
} rd_phone;

/* What a part of the file asks for (the emotion track). */
typedef struct rd_expr {
    char emotion[512]; /* "" none */
    double intensity;
    double tension, articulation; /* NaN: not given */
    int line;          /* of the emotion */
} rd_expr;

typedef struct rd_warning {
    char *text;
    int line;
} rd_warning;

struct emolip_phonemes {
    rd_phone *ph;
    size_t n, cap;
    int64_t end; /* of the last phoneme, 0 before the first */
    rd_expr *expr;
    size_t nexpr, exprcap;
    rd_warning *warn;
    size_t nwarn, warncap;
    char format[16];
    char tier[256];
    char source[512];
};

/* A growable byte buffer; failed remembers an allocation that failed. */
typedef struct rd_buf {
    char *data;
    size_t len, cap;
    int failed;
} rd_buf;
int rd_buf_add(rd_buf *b, const void *p, size_t n);
void rd_buf_free(rd_buf *b);

typedef struct rd {
    emolip_phonemes *out;
    const char *source;
    const char *text, *p, *end; /* the whole text, the reading position */
    int line;                   /* of the line last read */
    char *err;
    size_t errcap;
    /* the options */
    const char *tier, *speaker, *utterance;
    double unit;                /* ticks per unit of time_unit; 0: not given */
    const char *unit_name;
} rd;

int rd_error(rd *r, int line, int status, const char *fmt, ...) EMO_PRINTF(4, 5);
/* A warning on the result (line 0: the whole file); ERR_NOMEM or OK. */
int rd_warn(rd *r, int line, const char *fmt, ...) EMO_PRINTF(3, 4);
/* Appends a phoneme of ticks duration after the last (a symbol of printable
 * bytes that fits EMOLIP_MAX_SYMBOL). */
int rd_add(rd *r, const char *symbol, int64_t ticks, int line);
/* Room for n phonemes in all, for a reader that knows how many it adds at
 * most; if there is no memory for it, rd_add grows the room as it goes. */
void rd_reserve(rd *r, size_t n);
/* rd_add of the n bytes at symbol (no NUL among them, none needed after). */
int rd_add_n(rd *r, const char *symbol, size_t n, int64_t ticks, int line);
/* Phoneme i lasts until the next starts. */
static inline int64_t rd_phone_ticks(const emolip_phonemes *o, size_t i)
{
    return (i + 1 < o->n ? o->ph[i + 1].start : o->end) - o->ph[i].start;
}
/* Appends a phoneme from start to end, with a silence before it when it
 * starts after the last ends; an overlap is an error. */
int rd_add_span(rd *r, const char *symbol, int64_t start, int64_t end, int line);
/* Gives the last phoneme the expression x (kept once among equals). */
int rd_set_expr(rd *r, size_t phone, const rd_expr *x);
void rd_expr_clear(rd_expr *x);
/* The track's values, checked: an emotion with an optional intensity
 * ("joy", "joy 0.5", "joy 50%"), an intensity, a level of tension (0) or
 * articulation (1). 0, or -1 with the reason in why. */
int rd_expr_emotion(rd_expr *x, const char *text, char *why, size_t cap);
int rd_share(const char *s, double *out);
int rd_level(const char *text, int articulation, double *out);

/* Seconds (value * ticks_per_unit ticks) to ticks; -1 for a value no
 * utterance has. Inline: the readers call it for every time they read. */
static inline int64_t rd_ticks(double value, double ticks_per_unit)
{
    double t = value * ticks_per_unit;
    if (!(t >= 0 && t <= 1e17)) /* NaN and the infinities too */
        return -1;
    /* llround(t) without the call: for 0 <= t <= 1e17 the whole part and
     * the fraction t - whole are exact, and a half rounds up */
    int64_t whole = (int64_t)t;
    return whole + (t - (double)whole >= 0.5);
}
int rd_number(const char *s, double *out); /* decimal only; 0 or -1 */
int rd_whole(const char *s, long long *out);
int rd_is_number(const char *s);
int rd_is_whole(const char *s);

/* Lines and tokens. rd_next_line: 1 with the line, 0 at the end, or a
 * status after an error (a NUL byte). */
int rd_next_line(rd *r, const char **s, size_t *n);
typedef struct rd_tokens {
    char buf[RD_MAX_LINE + 1];
    char *tok[RD_MAX_TOKENS];
    int n;
} rd_tokens;
int rd_split(rd *r, const char *s, size_t n, char comment, rd_tokens *t);
/* The next line with a token: 1, 0 at the end, or a negative status. */
int rd_next_tokens(rd *r, char comment, rd_tokens *t);

int rd_read_segs(rd *r);
int rd_read_lab(rd *r, int format);
int rd_read_mlf(rd *r);
int rd_read_hts(rd *r);
int rd_read_pho(rd *r);
int rd_read_tsv(rd *r);
int rd_read_partitur(rd *r);
int rd_read_textgrid(rd *r);
int rd_read_json(rd *r);
int rd_read_gentle(rd *r);
/* A full-context label's centre phone ("x^y-CENTRE+z=..."), or NULL. */
int rd_hts_centre(const char *label, char *out, size_t cap);

/* ---- JSON (json.c) ---- */
enum { RD_JSON_NULL, RD_JSON_BOOL, RD_JSON_NUM, RD_JSON_STR, RD_JSON_ARR, RD_JSON_OBJ };
typedef struct rd_json {
    int type;
    double num;
    char *str;
    size_t n, cap;
    struct rd_json *kid;
    char **key;
    int line;
} rd_json;
int rd_json_parse(rd *r, rd_json *root);
void rd_json_free(rd_json *v);
const rd_json *rd_json_get(const rd_json *obj, const char *key);

#endif
