/* textfile.c: what every parser shares: reading a file whole, splitting a
 * text buffer into lines and tokens, parsing numbers, and error text in a
 * caller's buffer. */
#include "internal.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>

int emo_err(char *err, size_t errcap, int status, const char *fmt, ...)
{
    if (err && errcap > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errcap, fmt, ap);
        va_end(ap);
    }
    return status;
}

int emo_fail(const emo_lines *r, char *err, size_t errcap, int status,
             const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return emo_err(err, errcap, status, "%s:%d: %s", r->source, r->line > 0 ? r->line : 1,
                   msg);
}

int emo_load_file(void *out, int have_out, const char *path, emo_load_mem_fn load_mem,
                  char *err, size_t errcap)
{
    if (err && errcap > 0)
        err[0] = '\0';
    if (!have_out)
        return emo_err(err, errcap, EMOLIP_ERR_ARG, "%s: no output pointer given",
                       path ? path : "(null)");
    char *data;
    size_t len;
    int rc = emo_read_file(path, &data, &len, err, errcap);
    if (rc != EMOLIP_OK)
        return rc;
    rc = load_mem(out, data, len, path, err, errcap);
    free(data);
    return rc;
}

int emo_load_check(int have_out, const char *data, size_t len,
                   const char *source, char *err, size_t errcap)
{
    if (err && errcap > 0)
        err[0] = '\0';
    if (!have_out)
        return emo_err(err, errcap, EMOLIP_ERR_ARG, "%s: no output pointer given",
                       source);
    if (!data && len > 0)
        return emo_err(err, errcap, EMOLIP_ERR_ARG, "%s: no data given", source);
    if (len > EMO_MAX_FILE_BYTES)
        return emo_err(err, errcap, EMOLIP_ERR_LIMIT, "%s: larger than %u bytes",
                       source, EMO_MAX_FILE_BYTES);
    return EMOLIP_OK;
}

void emo_strlcpy(char *dst, const char *src, size_t cap)
{
    if (cap == 0)
        return;
    size_t n = strlen(src);
    if (n >= cap)
        n = cap - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

/* The first block read; files grow the buffer by doubling from there. */
#define FIRST_BLOCK 65536

int emo_read_file(const char *path, char **data, size_t *len, char *err,
                  size_t errcap)
{
    *data = NULL;
    *len = 0;
    if (!path)
        return emo_err(err, errcap, EMOLIP_ERR_ARG, "no file name given");
    FILE *f = fopen(path, "rb");
    if (!f)
        return emo_err(err, errcap, EMOLIP_ERR_IO, "%s: cannot open: %s", path,
                       strerror(errno));
    size_t cap = FIRST_BLOCK, n = 0;
    char *buf = malloc(cap + 1);
    if (!buf) {
        fclose(f);
        return emo_err(err, errcap, EMOLIP_ERR_NOMEM, "%s: out of memory", path);
    }
    for (;;) {
        if (n == cap) {
            /* Once the first block is full, a seekable file tells its size:
             * one over the limit is refused before it is read and buffered.
             * Not before the first read, which is what fails on a directory;
             * and only when ftell works, as a failed fseek on a pipe would
             * drop what the stream had buffered (pipes are read up to the
             * limit instead). */
            if (n == FIRST_BLOCK && ftell(f) >= 0 && fseek(f, 0, SEEK_END) == 0) {
                long size = ftell(f);
                if (size > (long)EMO_MAX_FILE_BYTES) {
                    free(buf);
                    fclose(f);
                    return emo_err(err, errcap, EMOLIP_ERR_LIMIT,
                                   "%s: file larger than %u bytes", path,
                                   EMO_MAX_FILE_BYTES);
                }
                if (size < 0 || fseek(f, (long)n, SEEK_SET) != 0) {
                    free(buf);
                    fclose(f);
                    return emo_err(err, errcap, EMOLIP_ERR_IO, "%s: cannot seek",
                                   path);
                }
            }
            if (cap >= EMO_MAX_FILE_BYTES) {
                /* exactly at the limit is allowed */
                if (fgetc(f) == EOF && !ferror(f))
                    break;
                free(buf);
                fclose(f);
                return emo_err(err, errcap, EMOLIP_ERR_LIMIT,
                               "%s: file larger than %u bytes", path,
                               EMO_MAX_FILE_BYTES);
            }
            size_t ncap = cap * 2;
            if (ncap > EMO_MAX_FILE_BYTES)
                ncap = EMO_MAX_FILE_BYTES;
            char *nbuf = realloc(buf, ncap + 1);
            if (!nbuf) {
                free(buf);
                fclose(f);
                return emo_err(err, errcap, EMOLIP_ERR_NOMEM, "%s: out of memory",
                               path);
            }
            buf = nbuf;
            cap = ncap;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return emo_err(err, errcap, EMOLIP_ERR_IO, "%s: read error", path);
    }
    buf[n] = '\0';
    *data = buf;
    *len = n;
    return EMOLIP_OK;
}

void emo_lines_init(emo_lines *r, const char *data, size_t len,
                    const char *source)
{
    memset(r, 0, sizeof *r);
    r->data = data ? data : "";
    r->len = data ? len : 0;
    r->source = source ? source : "<memory>";
    if (r->len >= 3 && (unsigned char)r->data[0] == 0xEF &&
        (unsigned char)r->data[1] == 0xBB && (unsigned char)r->data[2] == 0xBF)
        r->pos = 3;
}

/* Returns 1 if s[0..n) is valid UTF-8. */
static int utf8_valid(const unsigned char *s, size_t n)
{
    size_t i = 0;
    while (i < n) {
        unsigned c = s[i];
        size_t k;
        if (c < 0x80) {
            i++;
            continue;
        } else if (c >= 0xC2 && c <= 0xDF) {
            k = 1;
        } else if (c >= 0xE0 && c <= 0xEF) {
            k = 2;
        } else if (c >= 0xF0 && c <= 0xF4) {
            k = 3;
        } else {
            return 0;
        }
        if (k >= n - i)
            return 0; /* truncated sequence */
        unsigned c1 = s[i + 1];
        if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 >= 0xA0) ||
            (c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 >= 0x90))
            return 0; /* overlong, surrogate or beyond U+10FFFF */
        for (size_t j = 1; j <= k; j++)
            if ((s[i + j] & 0xC0) != 0x80)
                return 0;
        i += k + 1;
    }
    return 1;
}

int emo_utf8_valid(const char *s, size_t n)
{
    return utf8_valid((const unsigned char *)s, n);
}

/* A plain decimal ("-12.345", at most 15 digits) is its digits as a whole
 * number m over 10^k, both exact in a double: the one division rounds as
 * strtod rounds (correctly). Read from s up to end, or up to the NUL that
 * ends no digit when end is NULL (a constant the compiler specialises). */
static EMO_ALWAYS_INLINE size_t plain_decimal(const unsigned char *s, const unsigned char *end,
                                              double *out)
{
    static const double pow10[16] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                     1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
    const unsigned char *p = s;
    int neg = 0;
    if ((!end || p < end) && (*p == '-' || *p == '+'))
        neg = *p++ == '-';
    const unsigned char *whole = p;
    uint64_t m = 0; /* may wrap past 19 digits: more than 15 are refused */
    for (unsigned d; (!end || p < end) && (d = *p - (unsigned)'0') <= 9; p++)
        m = m * 10 + d;
    size_t digits = (size_t)(p - whole), decimals = 0;
    if ((!end || p < end) && *p == '.') {
        const unsigned char *frac = ++p;
        for (unsigned d; (!end || p < end) && (d = *p - (unsigned)'0') <= 9; p++)
            m = m * 10 + d;
        decimals = (size_t)(p - frac);
        digits += decimals;
    }
    if (digits == 0 || digits > 15)
        return 0;
    double v = (double)(int64_t)m; /* m < 10^15 */
    if (decimals > 0)
        v /= pow10[decimals];
    *out = neg ? -v : v;
    return (size_t)(p - s);
}

/* Eight bytes at a time: whether a word of text holds a NUL, a LF, a CR or
 * a byte above 0x7f. (w - 0x01...) & ~w sets the top bit of a byte that is
 * zero (and perhaps of bytes above it, never when none is zero); a byte
 * equal to c is zero in w ^ c. The answer does not depend on byte order. */
#define EMO_ONES 0x0101010101010101u
#define EMO_TOPS 0x8080808080808080u

static int word_has_odd_byte(uint64_t w)
{
    uint64_t lf = w ^ (EMO_ONES * '\n'), cr = w ^ (EMO_ONES * '\r');
    return ((((w - EMO_ONES) & ~w) | ((lf - EMO_ONES) & ~lf) | ((cr - EMO_ONES) & ~cr) | w) &
            EMO_TOPS) != 0;
}

/* The length of the line at s[0..n), up to its first LF or CR; *odd is set
 * if it holds a NUL or a byte above 0x7f, which the caller then looks at
 * closely. Words without such bytes are passed over whole. */
static size_t line_length(const unsigned char *s, size_t n, int *odd)
{
    size_t i = 0;
    int o = 0;
    while (i < n) {
        if (n - i >= 8) {
            uint64_t w;
            memcpy(&w, s + i, 8);
            if (!word_has_odd_byte(w)) {
                i += 8;
                continue;
            }
        }
        for (size_t stop = n - i >= 8 ? i + 8 : n; i < stop; i++) {
            unsigned c = s[i];
            if (c == '\n' || c == '\r') {
                *odd = o;
                return i;
            }
            o |= c == 0 || c > 0x7f;
        }
    }
    *odd = o;
    return n;
}

int emo_lines_next(emo_lines *r, char *err, size_t errcap)
{
    while (r->pos < r->len) {
        size_t start = r->pos;
        int odd;
        size_t n = line_length((const unsigned char *)r->data + start, r->len - start, &odd);
        size_t end = start + n;
        /* advance past the line ending: LF, CRLF or CR */
        r->pos = end;
        if (r->pos < r->len && r->data[r->pos] == '\r')
            r->pos++;
        if (r->pos < r->len && r->data[r->pos] == '\n' &&
            (r->pos == end || r->data[r->pos - 1] == '\r'))
            r->pos++;
        r->line++;
        if (n > EMO_MAX_LINE)
            return emo_err(err, errcap, EMOLIP_ERR_LIMIT,
                           "%s:%d: line longer than %d bytes", r->source, r->line,
                           EMO_MAX_LINE);
        if (odd && memchr(r->data + start, '\0', n))
            return emo_err(err, errcap, EMOLIP_ERR_PARSE,
                           "%s:%d: NUL byte: not a text file", r->source, r->line);
        if (odd && !utf8_valid((const unsigned char *)r->data + start, n))
            return emo_err(err, errcap, EMOLIP_ERR_PARSE,
                           "%s:%d: invalid UTF-8 (convert the file from Latin-1?)",
                           r->source, r->line);
        memcpy(r->buf, r->data + start, n);
        r->buf[n] = '\0';
        char *hash = strchr(r->buf, '#');
        if (hash)
            *hash = '\0';
        r->ntok = 0;
        r->plain = 0;
        char *p = r->buf;
        for (;;) {
            while (*p == ' ' || *p == '\t')
                p++;
            if (!*p)
                break;
            if (r->ntok == EMO_MAX_TOKENS)
                return emo_err(err, errcap, EMOLIP_ERR_LIMIT,
                               "%s:%d: more than %d fields on a line", r->source,
                               r->line, EMO_MAX_TOKENS);
            int i = r->ntok++;
            r->tok[i] = p;
            /* the number a token starts with is the token's if a blank or
             * the end follows it */
            size_t k = plain_decimal((const unsigned char *)p, NULL, &r->num[i]);
            p += k;
            if (k > 0 && (*p == ' ' || *p == '\t' || !*p))
                r->plain |= (uint64_t)1 << i;
            /* a byte above ' ' (most of them) is a token's; below, ' ',
             * a tab or the NUL ends it */
            while ((unsigned char)*p > ' ' || (*p && *p != ' ' && *p != '\t'))
                p++;
            if (*p)
                *p++ = '\0';
        }
        if (r->ntok > 0)
            return 1;
    }
    return 0;
}

size_t emo_plain_decimal(const char *s, size_t n, double *out)
{
    const unsigned char *p = (const unsigned char *)s;
    return plain_decimal(p, p + n, out);
}

int emo_parse_double(const char *s, double *out)
{
    if (!s || !*s)
        return -1;
    double v;
    size_t n = plain_decimal((const unsigned char *)s, NULL, &v);
    if (n > 0 && s[n] == '\0') {
        *out = v;
        return 0; /* the usual case, at a fraction of strtod's cost */
    }
    /* decimal only: strtod would also take hexadecimal, "inf" and "nan" */
    for (const char *c = s; *c; c++)
        if (!strchr("0123456789+-.eE", *c))
            return -1;
    char *end;
    errno = 0;
    v = strtod(s, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

int emo_parse_int(const char *s, long *out)
{
    if (!s || !*s)
        return -1;
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (*end != '\0' || errno == ERANGE)
        return -1;
    *out = v;
    return 0;
}
