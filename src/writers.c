/* writers.c: the text of the output files, the last stage of the pipeline.
 *
 * Two formats:
 * - the ASCII MPEG-4 .fap 2.1 file: a header line "2.1 NAME FPS NFRAMES",
 *   then per frame a mask line of 68 flags and a value line "INDEX v v ...";
 * - CSV of the labial parameters: "time,ULH,LLH,JAW,LW,UP,LP,LC", then one
 *   row per frame, seconds and millimetres with four decimals.
 *
 * Numbers are formatted here digit by digit, never with printf's %f: the
 * text must not depend on the C locale's decimal point (a program that calls
 * setlocale(LC_ALL, "") in a German locale would otherwise write "0,5000").
 * Buffers follow snprintf: the text is truncated and NUL-terminated when it
 * does not fit, and the length it needs is reported. */
#include "internal.h"

#include <math.h>
#include <string.h>

/* ---- a bounded text builder over a caller's buffer ---- */

typedef struct text_out {
    char *buf;
    size_t cap;
    size_t len; /* length the text needs so far, even past cap */
} text_out;

static void out_char(text_out *o, char c)
{
    if (o->len + 1 < o->cap)
        o->buf[o->len] = c;
    o->len++;
}

static void out_str(text_out *o, const char *s)
{
    while (*s)
        out_char(o, *s++);
}

/* The decimal digits of an unsigned number, at least min_digits of them
 * (zero-padded on the left). */
static void out_digits(text_out *o, uint64_t v, int min_digits)
{
    char tmp[24];
    int n = 0;
    do {
        tmp[n++] = (char)('0' + (int)(v % 10));
        v /= 10;
    } while (v > 0);
    while (n < min_digits)
        tmp[n++] = '0';
    while (n > 0)
        out_char(o, tmp[--n]);
}

static void out_int(text_out *o, int64_t v)
{
    if (v < 0) {
        out_char(o, '-');
        out_digits(o, (uint64_t)0 - (uint64_t)v, 1);
    } else {
        out_digits(o, (uint64_t)v, 1);
    }
}

/* Largest magnitude written in fixed notation: far beyond any displacement
 * in mm or any time in s, and small enough that x * 10^4 is exact in int64. */
#define FIXED_MAX 1e14

/* x with four decimals, rounded half away from zero; no sign on a value
 * that rounds to zero. The caller has checked that x is writable. */
static void out_fixed4(text_out *o, double x)
{
    double scaled = round(x * 10000.0);
    if (scaled == 0.0) {
        out_str(o, "0.0000");
        return;
    }
    if (scaled < 0) {
        out_char(o, '-');
        scaled = -scaled;
    }
    uint64_t v = (uint64_t)scaled;
    out_digits(o, v / 10000, 1);
    out_char(o, '.');
    out_digits(o, v % 10000, 4);
}

static int fixed_ok(double x) { return isfinite(x) && fabs(x) < FIXED_MAX; }

/* Ends the text: NUL-terminates (truncating if needed), reports the length
 * and says whether it fitted. */
static int out_finish(text_out *o, size_t *len)
{
    if (len)
        *len = o->len;
    if (o->cap == 0)
        return EMOLIP_ERR_BUFFER;
    if (o->len < o->cap) {
        o->buf[o->len] = '\0';
        return EMOLIP_OK;
    }
    o->buf[o->cap - 1] = '\0';
    return EMOLIP_ERR_BUFFER;
}

/* Common argument checks; on failure the buffer is emptied and *len is 0. */
static int reject(char *buf, size_t cap, size_t *len, int status)
{
    if (buf && cap > 0)
        buf[0] = '\0';
    if (len)
        *len = 0;
    return status;
}

static int buffer_ok(const char *buf, size_t cap) { return buf || cap == 0; }

/* ---- .fap ---- */

/* A .fap name is one token of [A-Za-z0-9._-]: players split the header on
 * blanks, and some take the name for a file name. */
static int fap_name_ok(const char *name)
{
    if (!name || !*name)
        return 0;
    for (const char *p = name; *p; p++) {
        char c = *p;
        int ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                 (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
        if (!ok)
            return 0;
    }
    return 1;
}

static int fap_header(text_out *o, const char *name, int fps, int64_t nframes)
{
    if (!fap_name_ok(name))
        return EMOLIP_ERR_ARG;
    if (fps < 1 || fps > 1000 || nframes < 0)
        return EMOLIP_ERR_RANGE;
    out_str(o, "2.1 ");
    out_str(o, name);
    out_char(o, ' ');
    out_int(o, fps);
    out_char(o, ' ');
    out_int(o, nframes);
    out_char(o, '\n');
    return EMOLIP_OK;
}

/* The engine never drives FAP 1 (viseme) or FAP 2 (expression): their values
 * are not single numbers, and a player that meets them masked reads 4 and 6
 * values. A frame that masks them is refused rather than written wrong. */
static int fap_mask_ok(const emolip_frame *f)
{
    if (f->mask[0] || f->mask[1])
        return 0;
    for (int i = 0; i < EMOLIP_NFAPS; i++)
        if (f->mask[i] > 1)
            return 0;
    return 1;
}

static int fap_frame(text_out *o, const emolip_frame *f)
{
    if (f->index < 0 || !fap_mask_ok(f))
        return EMOLIP_ERR_ARG;
    for (int i = 0; i < EMOLIP_NFAPS; i++) {
        if (i > 0)
            out_char(o, ' ');
        out_char(o, f->mask[i] ? '1' : '0');
    }
    out_char(o, '\n');
    out_int(o, f->index);
    for (int i = 0; i < EMOLIP_NFAPS; i++) {
        if (f->mask[i]) {
            out_char(o, ' ');
            out_int(o, f->fap[i]);
        }
    }
    out_char(o, '\n');
    return EMOLIP_OK;
}

/* ---- CSV ---- */

static int csv_header(text_out *o)
{
    out_str(o, "time");
    for (int p = 0; p < EMOLIP_NLIPS; p++) {
        out_char(o, ',');
        out_str(o, emolip_lip_name(p));
    }
    out_char(o, '\n');
    return EMOLIP_OK;
}

static int csv_frame(text_out *o, const emolip_frame *f)
{
    if (!fixed_ok(f->time))
        return EMOLIP_ERR_RANGE;
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (!fixed_ok(f->lip[p]))
            return EMOLIP_ERR_RANGE;
    out_fixed4(o, f->time);
    for (int p = 0; p < EMOLIP_NLIPS; p++) {
        out_char(o, ',');
        out_fixed4(o, f->lip[p]);
    }
    out_char(o, '\n');
    return EMOLIP_OK;
}

/* ---- public entry points ---- */

int emolip_format_header(int format, const char *name, int fps,
                         int64_t nframes, char *buf, size_t cap, size_t *len)
{
    if (!buffer_ok(buf, cap))
        return reject(buf, cap, len, EMOLIP_ERR_ARG);
    text_out o = {buf, cap, 0};
    int rc;
    switch (format) {
    case EMOLIP_FORMAT_FAP:
        rc = fap_header(&o, name, fps, nframes);
        break;
    case EMOLIP_FORMAT_CSV:
        rc = csv_header(&o);
        break;
    default:
        rc = EMOLIP_ERR_ARG;
        break;
    }
    if (rc != EMOLIP_OK)
        return reject(buf, cap, len, rc);
    return out_finish(&o, len);
}

int emolip_format_frame(int format, const emolip_frame *frame, char *buf,
                        size_t cap, size_t *len)
{
    if (!frame || !buffer_ok(buf, cap))
        return reject(buf, cap, len, EMOLIP_ERR_ARG);
    text_out o = {buf, cap, 0};
    int rc;
    switch (format) {
    case EMOLIP_FORMAT_FAP:
        rc = fap_frame(&o, frame);
        break;
    case EMOLIP_FORMAT_CSV:
        rc = csv_frame(&o, frame);
        break;
    default:
        rc = EMOLIP_ERR_ARG;
        break;
    }
    if (rc != EMOLIP_OK)
        return reject(buf, cap, len, rc);
    return out_finish(&o, len);
}
