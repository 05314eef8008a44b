/*
 * textgrid.c: Praat TextGrids, and which of their tiers holds the phones.
 *
 * The long and short text forms carry the same sequence of numbers,
 * strings and flags; the long form adds labels ("xmin =", "item [1]:",
 * "intervals: size =") that Praat itself skips. So does this lexer: it
 * yields numbers, strings ("" escapes a quote; strings may span lines) and
 * <flags>, and skips words, '=', ':', '?', bracketed indices and '!'
 * comments. The chronological text form ("Praat chronological TextGrid
 * text file") lists the tiers' heads, then every interval in time order
 * after the number of its tier; the binary form ("ooBinaryFile") holds the
 * long form's values as big-endian numbers and counted strings.
 *
 * The phone tier: the one named by the tier option (exactly, else in any
 * case, else a number: the tier of that place from 1); else, among the tiers of the speaker option's speaker (tiers
 * named "SPEAKER - phones", as FAVE and MFA name them; by default the
 * first speaker, said in a warning), the one whose name says phones
 * (phones, phone, phonemes, segments, MAU, Phonetic ...; then any name
 * containing phon, segment or MAU); else the interval tier whose labels
 * look most like phones (many, short, one token each), said in a warning.
 * A chosen tier that is mostly pauses is warned about too.
 *
 * The emotion track: interval tiers named emotion, tension and
 * articulation (any case), other than the phones'. Each phone takes the
 * labels of the intervals at its middle; an empty label asks for nothing.
 */
#include "readers.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct tg_interval {
    double xmin, xmax;
    size_t text;   /* offset in the arena */
    int line;      /* of its start time */
    int text_line; /* of its label */
} tg_interval;

typedef struct tg_tier {
    char name[256];
    int interval; /* 1 IntervalTier, 0 TextTier */
    tg_interval *iv;
    long n, cap;
} tg_tier;

typedef struct tg_file {
    tg_tier *tier;
    long ntiers;
    rd_buf arena;
} tg_file;

static void tg_free(tg_file *f)
{
    for (long i = 0; i < f->ntiers; i++)
        free(f->tier[i].iv);
    free(f->tier);
    rd_buf_free(&f->arena);
}

static tg_interval *tg_push(rd *r, tg_tier *t)
{
    if (t->n == t->cap) {
        long cap = t->cap ? t->cap * 2 : 16;
        tg_interval *iv = realloc(t->iv, (size_t)cap * sizeof *iv);
        if (!iv) {
            rd_error(r, 0, EMOLIP_ERR_NOMEM, "out of memory");
            return NULL;
        }
        t->iv = iv;
        t->cap = cap;
    }
    tg_interval *iv = &t->iv[t->n++];
    memset(iv, 0, sizeof *iv);
    return iv;
}

static int tg_keep_text(rd *r, tg_file *f, tg_interval *iv, const char *s, size_t n)
{
    iv->text = f->arena.len;
    if (rd_buf_add(&f->arena, s, n) != 0 || rd_buf_add(&f->arena, "", 1) != 0)
        return rd_error(r, 0, EMOLIP_ERR_NOMEM, "out of memory");
    return EMOLIP_OK;
}

/* ---- the text forms ---- */

enum tg_kind { TG_END, TG_NUMBER, TG_STRING, TG_FLAG };

typedef struct tg_lexer {
    rd *r;
    const char *p, *end;
    int line;
    int kind;     /* of the token just read */
    int tok_line; /* its line */
    double number;
    rd_buf text; /* string or flag text */
} tg_lexer;

static int tg_word_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '?';
}

static int tg_oom(tg_lexer *lx)
{
    return rd_error(lx->r, 0, EMOLIP_ERR_NOMEM, "out of memory");
}

static int tg_lex_string(tg_lexer *lx)
{
    lx->text.len = 0;
    if (rd_buf_add(&lx->text, "", 0) != 0)
        return tg_oom(lx);
    lx->p++; /* the opening quote */
    for (;;) {
        if (lx->p >= lx->end)
            return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE, "string never ends");
        char c = *lx->p++;
        if (c == '"') {
            if (lx->p < lx->end && *lx->p == '"') {
                lx->p++;
            } else {
                lx->kind = TG_STRING;
                return EMOLIP_OK;
            }
        } else if (c == '\n') {
            lx->line++;
        } else if (c == '\0') {
            return rd_error(lx->r, lx->line, EMOLIP_ERR_PARSE, "NUL byte in a string");
        }
        if (rd_buf_add(&lx->text, &c, 1) != 0)
            return tg_oom(lx);
    }
}

static int tg_lex_number(tg_lexer *lx)
{
    const char *s = lx->p;
    while (lx->p < lx->end && *lx->p && strchr("0123456789+-.eE", *lx->p))
        lx->p++;
    char num[64];
    size_t n = (size_t)(lx->p - s);
    if (n >= sizeof num)
        return rd_error(lx->r, lx->line, EMOLIP_ERR_PARSE, "number too long");
    memcpy(num, s, n);
    num[n] = '\0';
    if (rd_number(num, &lx->number) != 0)
        return rd_error(lx->r, lx->line, EMOLIP_ERR_PARSE, "'%s' is not a number", num);
    lx->kind = TG_NUMBER;
    return EMOLIP_OK;
}

static int tg_next(tg_lexer *lx)
{
    for (;;) {
        if (lx->p >= lx->end) {
            /* The end is on the last line, not after its newline. */
            lx->kind = TG_END;
            lx->tok_line = lx->line;
            if (lx->line > 1 && lx->p[-1] == '\n')
                lx->tok_line--;
            return EMOLIP_OK;
        }
        char c = *lx->p;
        lx->tok_line = lx->line;
        if (c == '\n') {
            lx->line++;
            lx->p++;
        } else if (c == ' ' || c == '\t' || c == '\r' || c == '=' || c == ':' || c == '\f') {
            lx->p++;
        } else if (c == '!') {
            while (lx->p < lx->end && *lx->p != '\n')
                lx->p++;
        } else if (c == '[') {
            while (lx->p < lx->end && *lx->p != ']' && *lx->p != '\n')
                lx->p++;
            if (lx->p >= lx->end || *lx->p != ']')
                return rd_error(lx->r, lx->line, EMOLIP_ERR_PARSE, "'[' without ']'");
            lx->p++;
        } else if (c == '"') {
            return tg_lex_string(lx);
        } else if (c == '<') {
            const char *s = lx->p;
            while (lx->p < lx->end && *lx->p != '>' && *lx->p != '\n')
                lx->p++;
            if (lx->p >= lx->end || *lx->p != '>')
                return rd_error(lx->r, lx->line, EMOLIP_ERR_PARSE, "'<' without '>'");
            lx->p++;
            lx->text.len = 0;
            if (rd_buf_add(&lx->text, s, (size_t)(lx->p - s)) != 0)
                return tg_oom(lx);
            lx->kind = TG_FLAG;
            return EMOLIP_OK;
        } else if ((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.') {
            return tg_lex_number(lx);
        } else if (tg_word_char(c)) {
            while (lx->p < lx->end && tg_word_char(*lx->p))
                lx->p++;
        } else {
            return rd_error(lx->r, lx->line, EMOLIP_ERR_PARSE, "unexpected character '%c'", c);
        }
    }
}

static const char *tg_kind_name(int kind)
{
    switch (kind) {
    case TG_NUMBER: return "a number";
    case TG_STRING: return "a string";
    case TG_FLAG: return "a flag";
    default: return "the end of the file";
    }
}

static int tg_expect(tg_lexer *lx, int kind, const char *what)
{
    int rc = tg_next(lx);
    if (rc != EMOLIP_OK)
        return rc;
    if (lx->kind != kind)
        return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE, "expected %s, found %s", what,
                        tg_kind_name(lx->kind));
    return EMOLIP_OK;
}

static int tg_count(tg_lexer *lx, const char *what, long *out)
{
    int rc = tg_expect(lx, TG_NUMBER, what);
    if (rc != EMOLIP_OK)
        return rc;
    if (lx->number < 0 || lx->number != floor(lx->number) || lx->number > 1e8)
        return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE, "%s must be a whole number",
                        what);
    /* each tier or interval takes at least one byte of the rest of the file:
     * a larger count would only make a tiny file allocate gigabytes */
    if (lx->number > (double)(lx->end - lx->p))
        return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE, "%s (%.0f) is more than the "
                        "rest of the file holds", what, lx->number);
    *out = (long)lx->number;
    return EMOLIP_OK;
}

static int tg_tier_class(tg_lexer *lx, tg_tier *tier)
{
    if (strcmp(lx->text.data, "IntervalTier") == 0)
        tier->interval = 1;
    else if (strcmp(lx->text.data, "TextTier") == 0)
        tier->interval = 0;
    else
        return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE, "unknown tier class '%s'",
                        lx->text.data);
    return EMOLIP_OK;
}

static int tg_read_tier(tg_lexer *lx, tg_file *f, tg_tier *tier)
{
    int rc;
    long n;
    if ((rc = tg_expect(lx, TG_STRING, "a tier class")) != EMOLIP_OK ||
        (rc = tg_tier_class(lx, tier)) != EMOLIP_OK ||
        (rc = tg_expect(lx, TG_STRING, "the tier name")) != EMOLIP_OK)
        return rc;
    snprintf(tier->name, sizeof tier->name, "%s", lx->text.data);
    if ((rc = tg_expect(lx, TG_NUMBER, "the tier's xmin")) != EMOLIP_OK ||
        (rc = tg_expect(lx, TG_NUMBER, "the tier's xmax")) != EMOLIP_OK ||
        (rc = tg_count(lx, "the number of intervals", &n)) != EMOLIP_OK)
        return rc;
    for (long i = 0; i < n; i++) {
        tg_interval *iv = tg_push(lx->r, tier);
        if (!iv)
            return EMOLIP_ERR_NOMEM;
        if ((rc = tg_expect(lx, TG_NUMBER, "a time")) != EMOLIP_OK)
            return rc;
        iv->xmin = iv->xmax = lx->number;
        iv->line = lx->tok_line;
        if (tier->interval) {
            if ((rc = tg_expect(lx, TG_NUMBER, "an interval's xmax")) != EMOLIP_OK)
                return rc;
            iv->xmax = lx->number;
        }
        if ((rc = tg_expect(lx, TG_STRING, "a label")) != EMOLIP_OK)
            return rc;
        iv->text_line = lx->tok_line;
        if ((rc = tg_keep_text(lx->r, f, iv, lx->text.data, lx->text.len)) != EMOLIP_OK)
            return rc;
    }
    return EMOLIP_OK;
}

static int tg_alloc_tiers(rd *r, tg_file *f, long n)
{
    f->tier = calloc((size_t)(n ? n : 1), sizeof *f->tier);
    if (!f->tier)
        return rd_error(r, 0, EMOLIP_ERR_NOMEM, "out of memory");
    f->ntiers = n;
    return EMOLIP_OK;
}

/* The chronological form, after its first string. */
static int tg_read_chronological(tg_lexer *lx, tg_file *f)
{
    int rc;
    long n;
    if ((rc = tg_expect(lx, TG_NUMBER, "xmin")) != EMOLIP_OK ||
        (rc = tg_expect(lx, TG_NUMBER, "xmax")) != EMOLIP_OK ||
        (rc = tg_count(lx, "the number of tiers", &n)) != EMOLIP_OK ||
        (rc = tg_alloc_tiers(lx->r, f, n)) != EMOLIP_OK)
        return rc;
    for (long i = 0; i < n; i++) {
        tg_tier *tier = &f->tier[i];
        if ((rc = tg_expect(lx, TG_STRING, "a tier class")) != EMOLIP_OK ||
            (rc = tg_tier_class(lx, tier)) != EMOLIP_OK ||
            (rc = tg_expect(lx, TG_STRING, "the tier name")) != EMOLIP_OK)
            return rc;
        snprintf(tier->name, sizeof tier->name, "%s", lx->text.data);
        if ((rc = tg_expect(lx, TG_NUMBER, "the tier's xmin")) != EMOLIP_OK ||
            (rc = tg_expect(lx, TG_NUMBER, "the tier's xmax")) != EMOLIP_OK)
            return rc;
    }
    for (;;) {
        if ((rc = tg_next(lx)) != EMOLIP_OK)
            return rc;
        if (lx->kind == TG_END)
            return EMOLIP_OK;
        if (lx->kind != TG_NUMBER)
            return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE, "expected the number of a "
                            "tier, found %s", tg_kind_name(lx->kind));
        if (lx->number < 1 || lx->number > (double)n || lx->number != floor(lx->number))
            return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE, "tier %g: there are %ld "
                            "tiers", lx->number, n);
        tg_tier *tier = &f->tier[(long)lx->number - 1];
        int line = lx->tok_line;
        tg_interval *iv = tg_push(lx->r, tier);
        if (!iv)
            return EMOLIP_ERR_NOMEM;
        if ((rc = tg_expect(lx, TG_NUMBER, "a time")) != EMOLIP_OK)
            return rc;
        iv->xmin = iv->xmax = lx->number;
        iv->line = line;
        if (tier->interval) {
            if ((rc = tg_expect(lx, TG_NUMBER, "an interval's xmax")) != EMOLIP_OK)
                return rc;
            iv->xmax = lx->number;
        }
        if ((rc = tg_expect(lx, TG_STRING, "a label")) != EMOLIP_OK)
            return rc;
        iv->text_line = lx->tok_line;
        if ((rc = tg_keep_text(lx->r, f, iv, lx->text.data, lx->text.len)) != EMOLIP_OK)
            return rc;
    }
}

static int tg_read_text(tg_lexer *lx, tg_file *f)
{
    int rc;
    if ((rc = tg_expect(lx, TG_STRING, "File type = \"ooTextFile\"")) != EMOLIP_OK)
        return rc;
    if (strcmp(lx->text.data, "Praat chronological TextGrid text file") == 0)
        return tg_read_chronological(lx, f);
    if (strncmp(lx->text.data, "ooTextFile", 10) != 0)
        return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE,
                        "not a Praat text file (file type '%s')", lx->text.data);
    if ((rc = tg_expect(lx, TG_STRING, "Object class = \"TextGrid\"")) != EMOLIP_OK)
        return rc;
    if (strcmp(lx->text.data, "TextGrid") != 0)
        return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE,
                        "not a TextGrid (object class '%s')", lx->text.data);
    long n;
    if ((rc = tg_expect(lx, TG_NUMBER, "xmin")) != EMOLIP_OK ||
        (rc = tg_expect(lx, TG_NUMBER, "xmax")) != EMOLIP_OK ||
        (rc = tg_expect(lx, TG_FLAG, "<exists>")) != EMOLIP_OK)
        return rc;
    if (strcmp(lx->text.data, "<exists>") != 0)
        return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE, "the TextGrid has no tiers");
    if ((rc = tg_count(lx, "the number of tiers", &n)) != EMOLIP_OK ||
        (rc = tg_alloc_tiers(lx->r, f, n)) != EMOLIP_OK)
        return rc;
    for (long i = 0; i < n; i++)
        if ((rc = tg_read_tier(lx, f, &f->tier[i])) != EMOLIP_OK)
            return rc;
    if ((rc = tg_next(lx)) != EMOLIP_OK)
        return rc;
    if (lx->kind != TG_END)
        return rd_error(lx->r, lx->tok_line, EMOLIP_ERR_PARSE, "text after the last tier");
    return EMOLIP_OK;
}

/* ---- the binary form ---- */

typedef struct tg_bin {
    rd *r;
    const unsigned char *p, *end;
} tg_bin;

static int bin_short(tg_bin *b)
{
    return rd_error(b->r, 0, EMOLIP_ERR_PARSE, "binary TextGrid: the file ends at byte %ld, "
                    "inside a value", (long)(b->p - (const unsigned char *)b->r->text));
}

static int bin_bytes(tg_bin *b, size_t n, const unsigned char **out)
{
    if ((size_t)(b->end - b->p) < n)
        return bin_short(b);
    *out = b->p;
    b->p += n;
    return EMOLIP_OK;
}

static int bin_double(tg_bin *b, double *out)
{
    const unsigned char *q = NULL;
    int rc = bin_bytes(b, 8, &q);
    if (rc != EMOLIP_OK)
        return rc;
    uint64_t u = 0;
    for (int i = 0; i < 8; i++)
        u = u << 8 | q[i];
    double d;
    memcpy(&d, &u, sizeof d);
    if (!isfinite(d))
        return rd_error(b->r, 0, EMOLIP_ERR_PARSE, "binary TextGrid: a time that is not a "
                        "number");
    *out = d;
    return EMOLIP_OK;
}

static int bin_u32(tg_bin *b, uint32_t *out)
{
    const unsigned char *q = NULL;
    int rc = bin_bytes(b, 4, &q);
    if (rc == EMOLIP_OK)
        *out = (uint32_t)q[0] << 24 | (uint32_t)q[1] << 16 | (uint32_t)q[2] << 8 | q[3];
    return rc;
}

static int bin_u16(tg_bin *b, unsigned *out)
{
    const unsigned char *q = NULL;
    int rc = bin_bytes(b, 2, &q);
    if (rc == EMOLIP_OK)
        *out = (unsigned)q[0] << 8 | q[1];
    return rc;
}

/* A string with a 16-bit count of bytes, or 0xFFFF and a count of UTF-16
 * code units (big-endian) for text beyond Latin-1. */
static int bin_w16(tg_bin *b, rd_buf *out)
{
    unsigned n;
    const unsigned char *q = NULL;
    int rc = bin_u16(b, &n);
    out->len = 0;
    rd_buf_add(out, "", 0);
    if (rc != EMOLIP_OK)
        return rc;
    if (n != 0xFFFF) {
        if ((rc = bin_bytes(b, n, &q)) != EMOLIP_OK)
            return rc;
        /* bytes of Latin-1 */
        for (unsigned i = 0; i < n; i++) {
            unsigned char c = q[i];
            if (c < 0x80) {
                rd_buf_add(out, &c, 1);
            } else {
                unsigned char two[2] = {(unsigned char)(0xC0 | c >> 6),
                                        (unsigned char)(0x80 | (c & 0x3F))};
                rd_buf_add(out, two, 2);
            }
        }
    } else {
        if ((rc = bin_u16(b, &n)) != EMOLIP_OK || (rc = bin_bytes(b, 2 * (size_t)n, &q)) !=
                                                         EMOLIP_OK)
            return rc;
        for (unsigned i = 0; i < n; i++) {
            unsigned long c = (unsigned long)q[2 * i] << 8 | q[2 * i + 1];
            if (c >= 0xD800 && c < 0xDC00 && i + 1 < n) {
                unsigned long d = (unsigned long)q[2 * i + 2] << 8 | q[2 * i + 3];
                if (d >= 0xDC00 && d < 0xE000) {
                    c = 0x10000 + ((c - 0xD800) << 10) + (d - 0xDC00);
                    i++;
                }
            }
            unsigned char s[4];
            size_t k;
            if (c < 0x80) {
                s[0] = (unsigned char)c;
                k = 1;
            } else if (c < 0x800) {
                s[0] = (unsigned char)(0xC0 | c >> 6);
                s[1] = (unsigned char)(0x80 | (c & 0x3F));
                k = 2;
            } else if (c < 0x10000) {
                s[0] = (unsigned char)(0xE0 | c >> 12);
                s[1] = (unsigned char)(0x80 | ((c >> 6) & 0x3F));
                s[2] = (unsigned char)(0x80 | (c & 0x3F));
                k = 3;
            } else {
                s[0] = (unsigned char)(0xF0 | c >> 18);
                s[1] = (unsigned char)(0x80 | ((c >> 12) & 0x3F));
                s[2] = (unsigned char)(0x80 | ((c >> 6) & 0x3F));
                s[3] = (unsigned char)(0x80 | (c & 0x3F));
                k = 4;
            }
            rd_buf_add(out, s, k);
        }
    }
    if (out->failed)
        return rd_error(b->r, 0, EMOLIP_ERR_NOMEM, "out of memory");
    if (memchr(out->data, '\0', out->len))
        return rd_error(b->r, 0, EMOLIP_ERR_PARSE, "binary TextGrid: NUL in a string");
    return EMOLIP_OK;
}

static int tg_read_binary(rd *r, tg_file *f)
{
    tg_bin b = {r, (const unsigned char *)r->text + 12, (const unsigned char *)r->end};
    const unsigned char *q = NULL;
    rd_buf s = {0};
    int rc;
    double x;
    uint32_t n;
    if ((rc = bin_bytes(&b, 1, &q)) != EMOLIP_OK)
        return rc;
    size_t cn = *q;
    if ((rc = bin_bytes(&b, cn, &q)) != EMOLIP_OK)
        return rc;
    if (cn != 8 || memcmp(q, "TextGrid", 8) != 0)
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "a binary Praat file, not of a TextGrid "
                        "(object class '%.*s')", (int)cn, (const char *)q);
    if ((rc = bin_double(&b, &x)) != EMOLIP_OK || (rc = bin_double(&b, &x)) != EMOLIP_OK ||
        (rc = bin_bytes(&b, 1, &q)) != EMOLIP_OK)
        return rc;
    if (!*q)
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "the TextGrid has no tiers");
    if ((rc = bin_u32(&b, &n)) != EMOLIP_OK)
        return rc;
    if (n > (size_t)(b.end - b.p))
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "binary TextGrid: %lu tiers are more than "
                        "the rest of the file holds", (unsigned long)n);
    if ((rc = tg_alloc_tiers(r, f, (long)n)) != EMOLIP_OK)
        return rc;
    for (long i = 0; i < f->ntiers && rc == EMOLIP_OK; i++) {
        tg_tier *tier = &f->tier[i];
        if ((rc = bin_bytes(&b, 1, &q)) != EMOLIP_OK ||
            (rc = bin_bytes(&b, cn = *q, &q)) != EMOLIP_OK)
            break;
        if (cn == 12 && memcmp(q, "IntervalTier", 12) == 0)
            tier->interval = 1;
        else if (cn == 8 && memcmp(q, "TextTier", 8) == 0)
            tier->interval = 0;
        else {
            rc = rd_error(r, 0, EMOLIP_ERR_PARSE, "binary TextGrid: unknown tier class "
                          "'%.*s'", (int)cn, (const char *)q);
            break;
        }
        uint32_t count;
        if ((rc = bin_w16(&b, &s)) != EMOLIP_OK)
            break;
        snprintf(tier->name, sizeof tier->name, "%s", s.data);
        if ((rc = bin_double(&b, &x)) != EMOLIP_OK || (rc = bin_double(&b, &x)) != EMOLIP_OK ||
            (rc = bin_u32(&b, &count)) != EMOLIP_OK)
            break;
        if (count > (size_t)(b.end - b.p)) {
            rc = rd_error(r, 0, EMOLIP_ERR_PARSE, "binary TextGrid: tier '%s': %lu intervals "
                          "are more than the rest of the file holds", tier->name,
                          (unsigned long)count);
            break;
        }
        for (uint32_t k = 0; k < count && rc == EMOLIP_OK; k++) {
            tg_interval *iv = tg_push(r, tier);
            if (!iv) {
                rc = EMOLIP_ERR_NOMEM;
                break;
            }
            if ((rc = bin_double(&b, &iv->xmin)) != EMOLIP_OK)
                break;
            iv->xmax = iv->xmin;
            if (tier->interval && (rc = bin_double(&b, &iv->xmax)) != EMOLIP_OK)
                break;
            if ((rc = bin_w16(&b, &s)) != EMOLIP_OK)
                break;
            rc = tg_keep_text(r, f, iv, s.data, s.len);
        }
    }
    rd_buf_free(&s);
    return rc;
}

/* ---- the phone tier ---- */

static int lc(int c)
{
    return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c;
}

static int same(const char *a, const char *b)
{
    while (*a && lc((unsigned char)*a) == lc((unsigned char)*b))
        a++, b++;
    return *a == '\0' && *b == '\0';
}

static int contains(const char *s, const char *word)
{
    size_t m = strlen(word);
    for (; *s; s++) {
        size_t k = 0;
        while (k < m && s[k] && lc((unsigned char)s[k]) == word[k])
            k++;
        if (k == m)
            return 1;
    }
    return 0;
}

/* "SPEAKER - phones": the length of SPEAKER, or 0 */
static size_t speaker_len(const char *name)
{
    const char *dash = strstr(name, " - ");
    return dash && dash > name ? (size_t)(dash - name) : 0;
}

/* What the name of a tier says: 3 phones, 2 something of phones, 0. */
static int name_score(const char *name)
{
    static const char *const exact[] = {"phones",   "phone",    "phonemes", "phoneme",
                                        "segments", "segment",  "mau",      "phonetic",
                                        "phonetics", "phon",    "phn",      "segs"};
    size_t sp = speaker_len(name);
    const char *base = sp ? name + sp + 3 : name;
    for (size_t i = 0; i < sizeof exact / sizeof exact[0]; i++)
        if (same(base, exact[i]))
            return 3;
    if (contains(base, "phon") || contains(base, "segment") || contains(base, "mau"))
        return 2;
    return 0;
}

/* A label with blanks trimmed into out (cap bytes); its length. */
static size_t trimmed(const char *text, char *out, size_t cap)
{
    while (*text == ' ' || *text == '\t' || *text == '\n' || *text == '\r')
        text++;
    size_t n = strlen(text);
    while (n > 0 && strchr(" \t\r\n", text[n - 1]))
        n--;
    if (cap) {
        size_t m = n < cap - 1 ? n : cap - 1;
        memcpy(out, text, m);
        out[m] = '\0';
    }
    return n;
}

static int is_pause(const char *label)
{
    static const char *const pauses[] = {"", "sil", "sp", "pau", "<p:>", "<p>", "#", "_",
                                         "h#", "<sil>", "silence", "pause", "sil0"};
    for (size_t i = 0; i < sizeof pauses / sizeof pauses[0]; i++)
        if (same(label, pauses[i]))
            return 1;
    return 0;
}

/* How much the labels of a tier look like phones: many short labels of
 * one token each. */
static double content_score(const tg_file *f, const tg_tier *t)
{
    double score = 0;
    for (long i = 0; i < t->n; i++) {
        char label[64];
        size_t n = trimmed(f->arena.data + t->iv[i].text, label, sizeof label);
        if (n == 0 || is_pause(label))
            continue;
        if (n <= 4 && !strpbrk(label, " \t"))
            score += 1;
        else if (n < EMOLIP_MAX_SYMBOL && !strpbrk(label, " \t"))
            score += 0.25;
    }
    return score;
}

static void tier_list(const tg_file *f, char *out, size_t cap, int intervals_only)
{
    size_t used = 0;
    out[0] = '\0';
    for (long i = 0; i < f->ntiers && used + 1 < cap; i++) {
        if (intervals_only && !f->tier[i].interval)
            continue;
        int n = snprintf(out + used, cap - used, "%s'%s'", used ? ", " : "", f->tier[i].name);
        if (n < 0)
            break;
        used += (size_t)n;
    }
    if (!used)
        snprintf(out, cap, "none");
}

static const tg_tier *tg_pick(rd *r, const tg_file *f, int *status)
{
    char names[1024];
    tier_list(f, names, sizeof names, 0);
    *status = EMOLIP_OK;
    if (r->tier) {
        const tg_tier *hit = NULL;
        for (int pass = 0; pass < 2 && !hit; pass++)
            for (long i = 0; i < f->ntiers && !hit; i++) {
                const char *name = f->tier[i].name;
                size_t sp = speaker_len(name);
                int match = pass == 0 ? strcmp(name, r->tier) == 0 : same(name, r->tier);
                /* "phones" among "SPEAKER - phones" with the speaker asked for */
                if (!match && sp && r->speaker && strlen(r->speaker) == sp &&
                    strncmp(name, r->speaker, sp) == 0)
                    match = pass == 0 ? strcmp(name + sp + 3, r->tier) == 0
                                      : same(name + sp + 3, r->tier);
                if (match)
                    hit = &f->tier[i];
            }
        /* "phones" among "SPEAKER - phones" of several speakers: the first's */
        const tg_tier *first_hit = NULL;
        int speakers_hit = 0;
        for (long i = 0; i < f->ntiers && !hit && !r->speaker; i++) {
            size_t sp = speaker_len(f->tier[i].name);
            if (sp && same(f->tier[i].name + sp + 3, r->tier)) {
                if (!first_hit)
                    first_hit = &f->tier[i];
                speakers_hit++;
            }
        }
        if (first_hit) {
            hit = first_hit;
            if (speakers_hit > 1 &&
                (*status = rd_warn(r, 0, "%d speakers have a tier '%s': the first's, '%s', "
                                   "is read; name another with --speaker", speakers_hit,
                                   r->tier, hit->name)) != EMOLIP_OK)
                return NULL;
        }
        /* a number: the tier of that place, from 1 */
        long long place;
        if (!hit && rd_whole(r->tier, &place) == 0 && place >= 1 && place <= f->ntiers)
            hit = &f->tier[place - 1];
        if (!hit) {
            *status = rd_error(r, 0, EMOLIP_ERR_NOT_FOUND, "no tier named '%s' (tiers: %s)",
                               r->tier, names);
            return NULL;
        }
        if (!hit->interval) {
            *status = rd_error(r, 0, EMOLIP_ERR_PARSE, "tier '%s' is a point tier, not an "
                               "interval tier", hit->name);
            return NULL;
        }
        return hit;
    }
    /* the speakers: tiers named "SPEAKER - ..." */
    char speakers[1024] = "", first[256] = "";
    size_t nspeakers = 0;
    for (long i = 0; i < f->ntiers; i++) {
        size_t sp = speaker_len(f->tier[i].name);
        if (!sp || !f->tier[i].interval)
            continue;
        int seen = 0;
        for (long k = 0; k < i && !seen; k++)
            seen = f->tier[k].interval && speaker_len(f->tier[k].name) == sp &&
                   strncmp(f->tier[k].name, f->tier[i].name, sp) == 0;
        if (seen)
            continue;
        if (!nspeakers)
            snprintf(first, sizeof first, "%.*s", (int)sp, f->tier[i].name);
        size_t used = strlen(speakers);
        snprintf(speakers + used, sizeof speakers - used, "%s'%.*s'", used ? ", " : "",
                 (int)sp, f->tier[i].name);
        nspeakers++;
    }
    const char *speaker = r->speaker;
    if (speaker) {
        int any = 0;
        for (long i = 0; i < f->ntiers && !any; i++) {
            size_t sp = speaker_len(f->tier[i].name);
            any = sp && sp == strlen(speaker) && strncmp(f->tier[i].name, speaker, sp) == 0;
        }
        if (!any) {
            *status = rd_error(r, 0, EMOLIP_ERR_NOT_FOUND, nspeakers
                               ? "no speaker named '%s' (speakers: %s)"
                               : "no speaker named '%s': no tier is named 'SPEAKER - phones' "
                                 "(tiers: %s)", speaker, nspeakers ? speakers : names);
            return NULL;
        }
    } else if (nspeakers > 1) {
        speaker = first;
    }
    /* the candidates: interval tiers of the speaker (or of none) */
    const tg_tier *best = NULL;
    int best_name = -1;
    double best_content = -1;
    int intervals = 0;
    for (long i = 0; i < f->ntiers; i++) {
        const tg_tier *t = &f->tier[i];
        if (!t->interval)
            continue;
        intervals++;
        size_t sp = speaker_len(t->name);
        if (speaker && !(sp == strlen(speaker) && strncmp(t->name, speaker, sp) == 0))
            continue;
        /* the emotion track's tiers are never the phones */
        if (same(t->name, "emotion") || same(t->name, "tension") || same(t->name, "articulation"))
            continue;
        int ns = name_score(t->name);
        double cs = content_score(f, t);
        if (ns > best_name || (ns == best_name && cs > best_content)) {
            best = t;
            best_name = ns;
            best_content = cs;
        }
    }
    if (!best) {
        *status = rd_error(r, 0, EMOLIP_ERR_PARSE, "the TextGrid has no interval tier%s "
                           "(tiers: %s)", speaker ? " of that speaker" : "", names);
        return NULL;
    }
    if (!r->speaker && nspeakers > 1 &&
        (*status = rd_warn(r, 0, "%zu speakers (%s): the phones of the first, '%s', are read; "
                           "name another with --speaker", nspeakers, speakers, first)) !=
            EMOLIP_OK)
        return NULL;
    if (best_name <= 0 && intervals > 1) {
        char iv_names[1024];
        tier_list(f, iv_names, sizeof iv_names, 1);
        if ((*status = rd_warn(r, 0, "no tier is named like phones (phones, phone, segments, "
                               "MAU, Phonetic ...): the phones are taken from '%s', whose "
                               "labels look most like phones (tiers: %s); name another with "
                               "--tier", best->name, iv_names)) != EMOLIP_OK)
            return NULL;
    }
    return best;
}

/* A chosen tier that holds mostly pauses animates a closed mouth. */
static int tg_check_tier(rd *r, const tg_file *f, const tg_tier *t)
{
    long pauses = 0;
    for (long i = 0; i < t->n; i++) {
        char label[64];
        trimmed(f->arena.data + t->iv[i].text, label, sizeof label);
        pauses += is_pause(label);
    }
    if (t->n >= 2 && (t->n - pauses) * 4 < t->n) {
        char names[1024];
        tier_list(f, names, sizeof names, 1);
        return rd_warn(r, 0, "the tier '%s' is mostly pauses (%ld of its %ld intervals): are "
                       "the phones on another tier? (tiers: %s; --tier names one)", t->name,
                       pauses, t->n, names);
    }
    return EMOLIP_OK;
}

static int tg_to_phones(rd *r, const tg_file *f, const tg_tier *tier)
{
    int rc;
    int64_t prev = 0;
    rd_reserve(r, 2 * (size_t)tier->n); /* each interval, and a silence before it */
    for (long i = 0; i < tier->n; i++) {
        const tg_interval *iv = &tier->iv[i];
        int64_t a = rd_ticks(iv->xmin, (double)RD_TICKS);
        int64_t b = rd_ticks(iv->xmax, (double)RD_TICKS);
        if (a < 0 || b < 0)
            return rd_error(r, iv->line, EMOLIP_ERR_PARSE, "interval time out of range");
        if (b < a)
            return rd_error(r, iv->line, EMOLIP_ERR_PARSE, "interval ends before it starts");
        if (a < prev)
            return rd_error(r, iv->line, EMOLIP_ERR_PARSE, "interval overlaps the one before");
        const char *text = f->arena.data + iv->text;
        char sym[EMOLIP_MAX_SYMBOL];
        size_t n = trimmed(text, sym, sizeof sym);
        if (n >= EMOLIP_MAX_SYMBOL)
            return rd_error(r, iv->text_line, EMOLIP_ERR_PARSE,
                            "label '%.40s...' is longer than %d bytes", sym,
                            EMOLIP_MAX_SYMBOL - 1);
        if (strpbrk(sym, " \t\r\n"))
            return rd_error(r, iv->text_line, EMOLIP_ERR_PARSE,
                            "label '%s' is not one phoneme (is '%s' a tier of words?)", sym,
                            tier->name);
        if (a > prev && (rc = rd_add(r, "", a - prev, iv->line)) != EMOLIP_OK)
            return rc;
        /* MAUS marks its pauses <p:> (and <p> in older files) */
        if (strcmp(sym, "<p:>") == 0 || strcmp(sym, "<p>") == 0)
            sym[0] = '\0';
        if ((rc = rd_add(r, sym, b - a, iv->text_line)) != EMOLIP_OK)
            return rc;
        prev = b;
    }
    return EMOLIP_OK;
}

static int tg_track(rd *r, const tg_file *f, const tg_tier *phones)
{
    static const char *const names[3] = {"emotion", "tension", "articulation"};
    const tg_tier *tier[3] = {NULL, NULL, NULL};
    int any = 0;
    for (int k = 0; k < 3; k++)
        for (long i = 0; i < f->ntiers && !tier[k]; i++)
            if (&f->tier[i] != phones && f->tier[i].interval && same(f->tier[i].name, names[k])) {
                tier[k] = &f->tier[i];
                any = 1;
                /* in time order, so that one walk finds each phone's */
                for (long j = 0; j < tier[k]->n; j++) {
                    const tg_interval *iv = &tier[k]->iv[j];
                    if (!(iv->xmin <= iv->xmax) ||
                        (j > 0 && iv->xmin < tier[k]->iv[j - 1].xmax - 1e-9))
                        return rd_error(r, iv->line, EMOLIP_ERR_PARSE, "tier '%s': intervals "
                                        "overlap or are out of order", tier[k]->name);
                }
            }
    if (!any)
        return EMOLIP_OK;
    emolip_phonemes *u = r->out;
    long pos[3] = {0, 0, 0};
    for (size_t i = 0; i < u->n; i++) {
        double mid = (double)(u->ph[i].start + rd_phone_ticks(u, i) / 2) / RD_TICKS;
        rd_expr x;
        rd_expr_clear(&x);
        int given = 0;
        for (int k = 0; k < 3; k++) {
            const tg_tier *tt = tier[k];
            if (!tt)
                continue;
            while (pos[k] < tt->n && tt->iv[pos[k]].xmax <= mid)
                pos[k]++;
            if (pos[k] >= tt->n || tt->iv[pos[k]].xmin > mid)
                continue;
            const tg_interval *iv = &tt->iv[pos[k]];
            char label[600];
            size_t n = trimmed(f->arena.data + iv->text, label, sizeof label);
            if (n == 0)
                continue;
            if (n >= sizeof label)
                return rd_error(r, iv->text_line, EMOLIP_ERR_PARSE,
                                "label longer than %d bytes", (int)sizeof label - 1);
            char why[256];
            if (k == 0) {
                if (rd_expr_emotion(&x, label, why, sizeof why) != 0)
                    return rd_error(r, iv->text_line, EMOLIP_ERR_PARSE, "tier 'emotion': %s",
                                    why);
                x.line = iv->text_line;
            } else if (rd_level(label, k == 2, k == 1 ? &x.tension : &x.articulation) != 0) {
                return rd_error(r, iv->text_line, EMOLIP_ERR_PARSE, k == 1
                                    ? "tier 'tension': '%s' is not light, normal, strong or a "
                                      "number from -1 to 1"
                                    : "tier 'articulation': '%s' is not hypo, medium, hyper "
                                      "or a number from -1 to 1",
                                label);
            }
            if (!x.line)
                x.line = iv->text_line;
            given = 1;
        }
        if (given) {
            int rc = rd_set_expr(r, i, &x);
            if (rc != EMOLIP_OK)
                return rc;
        }
    }
    return EMOLIP_OK;
}

int rd_read_textgrid(rd *r)
{
    tg_file f;
    memset(&f, 0, sizeof f);
    int rc;
    tg_lexer lx;
    memset(&lx, 0, sizeof lx);
    if ((size_t)(r->end - r->p) >= 12 && memcmp(r->p, "ooBinaryFile", 12) == 0) {
        rc = tg_read_binary(r, &f);
    } else {
        lx.r = r;
        lx.p = r->p;
        lx.end = r->end;
        lx.line = 1;
        rc = tg_read_text(&lx, &f);
    }
    if (rc == EMOLIP_OK) {
        const tg_tier *tier = tg_pick(r, &f, &rc);
        if (tier) {
            snprintf(r->out->tier, sizeof r->out->tier, "%s", tier->name);
            rc = tg_to_phones(r, &f, tier);
            if (rc == EMOLIP_OK)
                rc = tg_check_tier(r, &f, tier);
            if (rc == EMOLIP_OK)
                rc = tg_track(r, &f, tier);
        }
    }
    rd_buf_free(&lx.text);
    tg_free(&f);
    return rc;
}
