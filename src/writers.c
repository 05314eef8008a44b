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
 * does not fit, and the length it needs is reported; a block of frames
 * (emolip_format_frames) is written as whole frames, as many as fit, the
 * same text as one frame at a time. */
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

/* false for NaN and the infinities too */
static int fixed_ok(double x) { return fabs(x) < FIXED_MAX; }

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

/* ---- frames ---- */

/* A frame's text is written at full speed, without a bound check per byte
 * and with scratch bytes past its end (zeros, or characters written over
 * next), into room for the longest text a frame can have, then copied out
 * under the buffer rules (a block is written straight into the caller's
 * buffer where that has the room). The longest texts, without the NUL:
 * - .fap: the mask line, 68 flags, 67 blanks and LF: 136 bytes; the value
 *   line, the index (an int64 >= 0: at most 19 digits), at most 66 values
 *   (FAPs 1 and 2 are never masked) of at most a blank and 11 characters
 *   (-2147483648), and LF: 812; 948 in all (fap_room gives the bound of a
 *   given mask);
 * - CSV: 8 numbers below FIXED_MAX with four decimals (at most a sign, 15
 *   digits, the point and 4 decimals: 21), 7 commas and LF: 176. */
#define FAP_MASK_LINE (2 * EMOLIP_NFAPS)
#define FAP_INDEX_MAX 19
#define FAP_VALUE_MAX 12
#define FAP_FRAME_MAX (FAP_MASK_LINE + FAP_INDEX_MAX + (EMOLIP_NFAPS - 2) * FAP_VALUE_MAX + 1)
#define CSV_FRAME_MAX 176
#define FRAME_MAX FAP_FRAME_MAX

/* "00" to "99": the digits of a number two at a time. */
static const char digit_pairs[201] = "00010203040506070809"
                                     "10111213141516171819"
                                     "20212223242526272829"
                                     "30313233343536373839"
                                     "40414243444546474849"
                                     "50515253545556575859"
                                     "60616263646566676869"
                                     "70717273747576777879"
                                     "80818283848586878889"
                                     "90919293949596979899";

/* How many decimal digits v has. */
static int count_digits(uint64_t v)
{
    int n = 1;
    for (;;) {
        if (v < 10)
            return n;
        if (v < 100)
            return n + 1;
        if (v < 1000)
            return n + 2;
        if (v < 10000)
            return n + 3;
        v /= 10000;
        n += 4;
    }
}

/* The decimal digits of v at p, written from the last, two at a time;
 * returns the end. */
static char *put_digits(char *p, uint64_t v)
{
    char *end = p + count_digits(v), *q = end;
    while (v >= 100) {
        unsigned r = (unsigned)(v % 100);
        v /= 100;
        q -= 2;
        q[0] = digit_pairs[2 * r];
        q[1] = digit_pairs[2 * r + 1];
    }
    if (v >= 10) {
        q[-2] = digit_pairs[2 * v];
        q[-1] = digit_pairs[2 * v + 1];
    } else {
        q[-1] = (char)('0' + (int)v);
    }
    return end;
}

/* Most FAP values and labial parameters have one or two digits: those are
 * written by put_short without a branch that the digits decide (a number of
 * one digit is read from inside "0d" in digit_pairs, and a byte more is
 * written, which the caller writes over); longer ones by put_long. */
static char *put_short(char *p, unsigned v) /* v < 100 */
{
    unsigned one = v < 10;
    memcpy(p, digit_pairs + 2 * v + one, 2);
    return p + 2 - one;
}

static char *put_long(char *p, uint64_t v) /* v >= 100 */
{
    if (v < 1000) {
        p[0] = (char)('0' + (int)(v / 100));
        memcpy(p + 1, digit_pairs + 2 * (v % 100), 2);
        return p + 3;
    }
    return put_digits(p, v);
}

/* The text of a blank and a value from -99 to 99 (" -99", " 5"), made by
 * the compiler: up to 4 characters, zeros after them, its length in the
 * last byte. Most FAP values are in that range, and are written with a
 * load and a store of 8 bytes and no branch that the digits decide. */
#define SV_NEG(v) ((v) < 0)
#define SV_ABS(v) ((v) < 0 ? -(v) : (v))
#define SV_TWO(v) (SV_ABS(v) >= 10)
#define SV_FIRST(v) ('0' + (SV_TWO(v) ? SV_ABS(v) / 10 : SV_ABS(v)))
#define SV_LAST(v) ('0' + SV_ABS(v) % 10)
#define SV(v)                                                                  \
    {' ',                                                                      \
     SV_NEG(v) ? '-' : SV_FIRST(v),                                            \
     SV_NEG(v) ? SV_FIRST(v) : SV_TWO(v) ? SV_LAST(v) : 0,                    \
     SV_NEG(v) && SV_TWO(v) ? SV_LAST(v) : 0,                                  \
     0, 0, 0, 2 + SV_NEG(v) + SV_TWO(v)}
#define SV10(v)                                                                \
    SV(v), SV((v) + 1), SV((v) + 2), SV((v) + 3), SV((v) + 4), SV((v) + 5),   \
        SV((v) + 6), SV((v) + 7), SV((v) + 8), SV((v) + 9)
#define SMALL_VALUE_MAX 99
static const char small_values[2 * SMALL_VALUE_MAX + 1][8] = {
    SV10(-99), SV10(-89), SV10(-79), SV10(-69), SV10(-59), SV10(-49), SV10(-39),
    SV10(-29), SV10(-19), SV10(-9),  SV10(1),   SV10(11),  SV10(21),  SV10(31),
    SV10(41),  SV10(51),  SV10(61),  SV10(71),  SV10(81),  SV(91),    SV(92),
    SV(93),    SV(94),    SV(95),    SV(96),    SV(97),    SV(98),    SV(99)};
#undef SV10
#undef SV
#undef SV_LAST
#undef SV_FIRST
#undef SV_TWO
#undef SV_ABS
#undef SV_NEG

/* A blank and a FAP value: at most FAP_VALUE_MAX bytes (8 are written). */
static char *put_value(char *p, int32_t v)
{
    uint32_t at = (uint32_t)v + SMALL_VALUE_MAX; /* wraps below -99 */
    if (at <= 2 * SMALL_VALUE_MAX) {
        memcpy(p, small_values[at], 8);
        return p + small_values[at][7];
    }
    p[0] = ' ';
    if (v < 0) {
        p[1] = '-';
        return put_long(p + 2, (uint32_t)0 - (uint32_t)v);
    }
    return put_long(p + 1, (uint32_t)v);
}

/* x * 10^4 rounded half away from zero, as round() does, for |x| below
 * FIXED_MAX: the truncation and the fraction it drops are exact. */
static int64_t round_scaled4(double x)
{
    double scaled = x * 10000.0;
    int64_t i = (int64_t)scaled;
    double frac = scaled - (double)i;
    if (frac >= 0.5)
        i++;
    else if (frac <= -0.5)
        i--;
    return i;
}

/* x with four decimals, rounded half away from zero; no sign on a value
 * that rounds to zero. The caller has checked that x is writable. */
static char *put_fixed4(char *p, double x)
{
    int64_t v = round_scaled4(x);
    uint64_t neg = (uint64_t)v >> 63;
    uint64_t u = ((uint64_t)v ^ (0 - neg)) + neg; /* |v|, without a branch */
    *p = '-'; /* kept only for a negative value */
    p += neg;
    uint64_t whole = u / 10000;
    unsigned d = (unsigned)(u - whole * 10000); /* the four decimals */
    p = whole < 100 ? put_short(p, (unsigned)whole) : put_long(p, whole);
    *p++ = '.';
    memcpy(p, digit_pairs + 2 * (d / 100), 2);
    memcpy(p + 2, digit_pairs + 2 * (d % 100), 2);
    return p + 4;
}

/* What the .fap text of one frame takes from the frame before it. A mask
 * changes only with the settings, so the frames of a block mostly share
 * one: its mask line and the list of the FAPs it masks are made once for
 * the run of frames that has it, and a frame with the same mask needs no
 * check of its flags. Frame numbers mostly count up by one: the digits of
 * the last are kept and counted up. */
typedef struct fap_run {
    int have_mask;               /* mask, line and set hold a checked mask */
    uint8_t mask[EMOLIP_NFAPS];
    char line[FAP_MASK_LINE];    /* its text, "m m ... m\n" */
    uint8_t set[EMOLIP_NFAPS];   /* the FAPs it masks (from 0), in order */
    int nset;
    int64_t index;               /* the last frame number written, or -1 */
    char digits[FAP_INDEX_MAX + 1]; /* its digits (ndigits of them) */
    int ndigits;
} fap_run;

static void fap_run_init(fap_run *r)
{
    r->have_mask = 0;
    r->nset = 0;
    r->index = -1;
    memset(r->digits, 0, sizeof r->digits); /* all of them are copied */
    r->ndigits = 0;
}

/* The engine never drives FAP 1 (viseme) or FAP 2 (expression): their values
 * are not single numbers, and a player that meets them masked reads 4 and 6
 * values. A mask that has them is refused rather than written wrong. */
static int fap_mask_ok(const uint8_t *mask)
{
    if (mask[0] || mask[1])
        return 0;
    /* every flag 0 or 1: no bit above the lowest in any byte, eight flags at
     * a time (68 = 8 * 8 + 4) */
    uint64_t any = 0;
    for (int i = 0; i + 8 <= EMOLIP_NFAPS; i += 8) {
        uint64_t w;
        memcpy(&w, mask + i, 8);
        any |= w;
    }
    for (int i = EMOLIP_NFAPS / 8 * 8; i < EMOLIP_NFAPS; i++)
        any |= mask[i];
    return (any & ~UINT64_C(0x0101010101010101)) == 0;
}

static int same_mask(const uint8_t *a, const uint8_t *b)
{
    uint64_t diff = 0;
    for (int i = 0; i + 8 <= EMOLIP_NFAPS; i += 8) {
        uint64_t x, y;
        memcpy(&x, a + i, 8);
        memcpy(&y, b + i, 8);
        diff |= x ^ y;
    }
    for (int i = EMOLIP_NFAPS / 8 * 8; i < EMOLIP_NFAPS; i++)
        diff |= (uint64_t)(a[i] ^ b[i]);
    return diff == 0;
}

/* Takes a checked mask: its line and its list of masked FAPs, four flags
 * at a time (68 = 17 * 4). */
static void fap_run_mask(fap_run *r, const uint8_t *mask)
{
    /* for the sixteen patterns of four flags (0 or 1): their text
     * "m m m m ", which of the four are set, and how many */
    static const char four[16][8] = {
        "0 0 0 0 ", "1 0 0 0 ", "0 1 0 0 ", "1 1 0 0 ", "0 0 1 0 ", "1 0 1 0 ",
        "0 1 1 0 ", "1 1 1 0 ", "0 0 0 1 ", "1 0 0 1 ", "0 1 0 1 ", "1 1 0 1 ",
        "0 0 1 1 ", "1 0 1 1 ", "0 1 1 1 ", "1 1 1 1 "};
    static const uint8_t which[16][4] = {
        {0}, {0}, {1}, {0, 1}, {2}, {0, 2}, {1, 2}, {0, 1, 2}, {3}, {0, 3}, {1, 3},
        {0, 1, 3}, {2, 3}, {0, 2, 3}, {1, 2, 3}, {0, 1, 2, 3}};
    static const uint8_t count[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    memcpy(r->mask, mask, EMOLIP_NFAPS);
    int n = 0;
    for (int i = 0; i < EMOLIP_NFAPS; i += 4) {
        unsigned b = (unsigned)(mask[i] | mask[i + 1] << 1 | mask[i + 2] << 2 |
                                mask[i + 3] << 3);
        memcpy(r->line + 2 * i, four[b], 8);
        /* the four places plus i, a byte each (no carry: below 256); those
         * past count[b] are overwritten by the next, or lie past nset. n <= i,
         * so the four bytes stay inside set. */
        uint32_t at;
        memcpy(&at, which[b], 4);
        at += UINT32_C(0x01010101) * (uint32_t)i;
        memcpy(r->set + n, &at, 4);
        n += count[b];
    }
    r->line[FAP_MASK_LINE - 1] = '\n'; /* the last blank */
    r->nset = n;
    r->have_mask = 1;
}

/* Whether a frame can be written as .fap, its mask taken into the run:
 * checked only when it differs from the last. */
static int fap_run_ok(fap_run *r, const emolip_frame *f)
{
    if (f->index < 0)
        return 0;
    if (r->have_mask && same_mask(f->mask, r->mask))
        return 1;
    if (!fap_mask_ok(f->mask))
        return 0;
    fap_run_mask(r, f->mask);
    return 1;
}

/* The room the text of a frame under the run's mask may take. */
static size_t fap_room(const fap_run *r)
{
    return FAP_MASK_LINE + FAP_INDEX_MAX + (size_t)r->nset * FAP_VALUE_MAX + 1;
}

/* The frame number's digits at p: the last one's counted up when it is the
 * next (FAP_INDEX_MAX + 1 bytes are written; the digits are the first). */
static char *put_index(fap_run *r, char *p, int64_t index)
{
    if (r->index >= 0 && index - 1 == r->index) {
        int i = r->ndigits - 1;
        while (i >= 0 && r->digits[i] == '9')
            r->digits[i--] = '0';
        if (i >= 0) {
            r->digits[i]++;
        } else { /* 99 + 1: one digit more (never past 19: INT64_MAX has 19) */
            memmove(r->digits + 1, r->digits, (size_t)r->ndigits);
            r->digits[0] = '1';
            r->ndigits++;
        }
    } else if (index != r->index) {
        r->ndigits = (int)(put_digits(r->digits, (uint64_t)index) - r->digits);
    }
    r->index = index;
    memcpy(p, r->digits, sizeof r->digits);
    return p + r->ndigits;
}

/* The mask line and the value line of a frame that fap_run_ok took, at p
 * (fap_room(r) bytes); returns the length. */
static size_t fap_frame_text(fap_run *r, char *p0, const emolip_frame *f)
{
    memcpy(p0, r->line, FAP_MASK_LINE);
    char *p = put_index(r, p0 + FAP_MASK_LINE, f->index);
    const uint8_t *set = r->set;
    for (int k = 0, n = r->nset; k < n; k++)
        p = put_value(p, f->fap[set[k]]);
    *p++ = '\n';
    return (size_t)(p - p0);
}

static int csv_frame_ok(const emolip_frame *f)
{
    if (!fixed_ok(f->time))
        return 0;
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        if (!fixed_ok(f->lip[p]))
            return 0;
    return 1;
}

/* The CSV row at p (CSV_FRAME_MAX bytes); returns the length. */
static size_t csv_frame_text(char *p0, const emolip_frame *f)
{
    char *p = put_fixed4(p0, f->time);
    for (int i = 0; i < EMOLIP_NLIPS; i++) {
        *p++ = ',';
        p = put_fixed4(p, f->lip[i]);
    }
    *p++ = '\n';
    return (size_t)(p - p0);
}

/* Checks a frame for its format (fap: run is the .fap state) and says the
 * room its text may take, or returns the status that refuses it. */
static int frame_check(int fap, fap_run *run, const emolip_frame *f, size_t *room)
{
    if (fap) {
        if (!fap_run_ok(run, f))
            return EMOLIP_ERR_ARG;
        *room = fap_room(run);
    } else {
        if (!csv_frame_ok(f))
            return EMOLIP_ERR_RANGE;
        *room = CSV_FRAME_MAX;
    }
    return EMOLIP_OK;
}

static size_t frame_text(int fap, fap_run *run, char *p, const emolip_frame *f)
{
    return fap ? fap_frame_text(run, p, f) : csv_frame_text(p, f);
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

/* The arguments both frame calls share: a format of frames, a buffer. */
static int frame_call_ok(int format, const char *buf, size_t cap)
{
    return (format == EMOLIP_FORMAT_FAP || format == EMOLIP_FORMAT_CSV) && buffer_ok(buf, cap);
}

int emolip_format_frame(int format, const emolip_frame *frame, char *buf,
                        size_t cap, size_t *len)
{
    int fap = format == EMOLIP_FORMAT_FAP;
    if (!frame || !frame_call_ok(format, buf, cap))
        return reject(buf, cap, len, EMOLIP_ERR_ARG);
    fap_run run;
    fap_run_init(&run);
    size_t max = 0;
    int st = frame_check(fap, &run, frame, &max);
    if (st != EMOLIP_OK)
        return reject(buf, cap, len, st);

    /* in room, then as snprintf: what fits, NUL-terminated, and no byte of
     * buf past the NUL touched (the writers leave scratch past the text) */
    char room[FRAME_MAX + 1];
    size_t n = frame_text(fap, &run, room, frame);
    if (len)
        *len = n;
    if (cap == 0)
        return EMOLIP_ERR_BUFFER;
    size_t keep = n < cap ? n : cap - 1;
    memcpy(buf, room, keep);
    buf[keep] = '\0';
    return n < cap ? EMOLIP_OK : EMOLIP_ERR_BUFFER;
}

int emolip_format_frames(int format, const emolip_frame *frames, size_t n,
                         char *buf, size_t cap, size_t *len, size_t *done)
{
    if (done)
        *done = 0;
    int fap = format == EMOLIP_FORMAT_FAP;
    if ((!frames && n > 0) || !frame_call_ok(format, buf, cap))
        return reject(buf, cap, len, EMOLIP_ERR_ARG);

    fap_run run;
    fap_run_init(&run);
    char room[FRAME_MAX + 1];
    size_t at = 0, i = 0; /* at < cap, but for cap == 0 */
    int st = EMOLIP_OK;
    for (; i < n; i++) {
        const emolip_frame *f = &frames[i];
        size_t max = 0;
        st = frame_check(fap, &run, f, &max);
        if (st != EMOLIP_OK)
            break;
        if (cap - at > max) { /* surely fits, with its NUL */
            at += frame_text(fap, &run, buf + at, f);
            continue;
        }
        size_t k = frame_text(fap, &run, room, f);
        if (k >= cap - at) { /* whole frames only */
            st = EMOLIP_ERR_BUFFER;
            break;
        }
        memcpy(buf + at, room, k);
        at += k;
    }
    if (cap > 0)
        buf[at] = '\0';
    else if (st == EMOLIP_OK)
        st = EMOLIP_ERR_BUFFER; /* not even the NUL fits */
    if (len)
        *len = at;
    if (done)
        *done = i;
    return st;
}
