/* numbers.h: the fixed-point writer of cli_put_fixed and
 * cli_put_json_number (cli.h), inlined where the per-frame and per-phoneme
 * loops of the writers call it (output.c, rigout.c): there a number costs
 * no call, and with the decimals a constant, no check of them and no
 * choice among them. util.c's two functions are the same code behind a
 * call, for everything else. What is rare stays out of line in util.c: a
 * whole part of five digits or more, the printf range, what is not
 * finite. */
#ifndef EMOLIP_CLI_NUMBERS_H
#define EMOLIP_CLI_NUMBERS_H

#include "cli.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

char *cli_put_scaled_long(char *p, unsigned long long v, int decimals);
char *cli_put_fixed_far(char *p, double x, double scaled, int decimals);

#if defined(__GNUC__)
#define CLI_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define CLI_ALWAYS_INLINE inline
#endif

/* "00" to "99": two digits at a time. */
static const char cli_digit_pairs[201] = "0001020304050607080910111213141516171819"
                                         "2021222324252627282930313233343536373839"
                                         "4041424344454647484950515253545556575859"
                                         "6061626364656667686970717273747576777879"
                                         "8081828384858687888990919293949596979899";

static CLI_ALWAYS_INLINE char *cli_put_pair(char *p, unsigned r)
{
    memcpy(p, cli_digit_pairs + 2 * r, 2);
    return p + 2;
}

static const uint32_t cli_pow10_32[10] = {1, 10, 100, 1000, 10000, 100000, 1000000,
                                          10000000, 100000000, 1000000000};

/* The point and `decimals` digits of f (below 10^decimals), the last two
 * first: inlined with a constant `decimals`, unrolled. */
static CLI_ALWAYS_INLINE char *cli_put_fraction(char *p, uint32_t f, int decimals)
{
    *p++ = '.';
    switch (decimals) {
    case 6:
        cli_put_pair(p + 4, f % 100);
        f /= 100;
        cli_put_pair(p + 2, f % 100);
        cli_put_pair(p, f / 100);
        return p + 6;
    case 4:
        cli_put_pair(p + 2, f % 100);
        cli_put_pair(p, f / 100);
        return p + 4;
    case 2:
        cli_put_pair(p, f);
        return p + 2;
    default: {
        int i = decimals;
        for (; i >= 2; i -= 2, f /= 100)
            cli_put_pair(p + i - 2, f % 100);
        if (i)
            p[0] = (char)('0' + (int)f);
        return p + decimals;
    }
    }
}

/* v (below 9e15) scaled down by 10^decimals: the whole part, the point and
 * `decimals` digits. Inlined for each usual number of decimals, the
 * divisions are by constants and nothing is called but at the end, so that
 * the common numbers, whose whole part has four digits or fewer (seconds
 * of an hour, millimetres, weights), save no register. */
static CLI_ALWAYS_INLINE char *cli_put_scaled(char *p, unsigned long long v, int decimals)
{
    unsigned long long whole = v / cli_pow10_32[decimals];
    if (whole >= 10000)
        return cli_put_scaled_long(p, v, decimals);
    uint32_t w = (uint32_t)whole, f = (uint32_t)(v - whole * cli_pow10_32[decimals]);
    if (w < 10) {
        *p++ = (char)('0' + (int)w);
    } else if (w < 100) {
        p = cli_put_pair(p, w);
    } else if (w < 1000) {
        *p++ = (char)('0' + (int)(w / 100));
        p = cli_put_pair(p, w % 100);
    } else {
        p = cli_put_pair(p, w / 100);
        p = cli_put_pair(p, w % 100);
    }
    return decimals ? cli_put_fraction(p, f, decimals) : p;
}

/* cli_put_fixed (json 0) and cli_put_json_number (json 1). */
static CLI_ALWAYS_INLINE char *cli_put_fixed_inline(char *p, double x, int decimals, int json)
{
    static const double scale[10] = {1e0, 1e1, 1e2, 1e3, 1e4,
                                     1e5, 1e6, 1e7, 1e8, 1e9};
    if ((unsigned)decimals > 9)
        decimals = decimals < 0 ? 0 : 9;
    if (x == 0.0) { /* most weights of a rig: 0, or -0, as 0.0000 */
        memcpy(p, "0.000000000", 11);
        return p + (decimals ? decimals + 2 : 1);
    }
    double a = fabs(x) * scale[decimals];
    if (!(a < 9e15)) /* also NaN */
        return json && !isfinite(x) ? CLI_PUT_TEXT(p, "null")
                                    : cli_put_fixed_far(p, x, a, decimals);
    /* |x| * 10^decimals rounded half away from zero, as round() does: the
     * truncation and the fraction it leaves are exact below 2^53 */
    long long scaled = (long long)a;
    if (a - (double)scaled >= 0.5)
        scaled++;
    unsigned long long v = (unsigned long long)scaled;
    *p = '-'; /* never "-0" */
    p += x < 0 && v != 0;
    /* the writers' usual decimals, each its own copy */
    switch (decimals) {
    case 6: return cli_put_scaled(p, v, 6);
    case 4: return cli_put_scaled(p, v, 4);
    case 2: return cli_put_scaled(p, v, 2);
    default: return cli_put_scaled(p, v, decimals);
    }
}


/* cli_put_fixed and cli_put_json_number, inlined: for constant decimals. */
#define CLI_PUT_FIXED(p, x, decimals) cli_put_fixed_inline((p), (x), (decimals), 0)
#define CLI_PUT_JSON_NUMBER(p, x, decimals) cli_put_fixed_inline((p), (x), (decimals), 1)

#endif /* EMOLIP_CLI_NUMBERS_H */
