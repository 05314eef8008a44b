/* test_numbers.c: the numbers and strings every text output of the program
 * is made of (src/cli/util.c, src/cli/json.c), against printf.
 *
 * cli_fixed is checked on random values of every magnitude and bit pattern,
 * ties and their neighbours, and the edges of its paths (zeros, the largest
 * and smallest doubles, 9e15 and 9e18 scaled, non-finite values), at every
 * number of decimals:
 *   - exactly against its definition (cli.h) written with printf's digits:
 *     round() of the double |x| x 10^d, then the whole part and the rest;
 *   - against printf "%.*f" itself: the same text, except where the
 *     definition says otherwise, and each exception is checked to be one:
 *     printf's "-0.00" for a negative value that rounds to zero, and a value
 *     within one unit of the scaled double's last bit of a tie (printf
 *     rounds the exact binary value, ties to even).
 * cli_put_json_number is the same but for null where x is not finite.
 * cli_put_int against "%lld"; the JSON string escapes against a plain
 * escaper, for every byte; the buffer helpers against the text they should
 * hold.
 *
 *   test_numbers [VALUES]   (default 300000 random values, 12 decimals each)
 */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "cli.h"

#include <float.h>
#include <limits.h>
#include <stdint.h>

static const double pow10_[10] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

static uint64_t rng = 0x9e3779b97f4a7c15ULL;
static uint64_t next(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}
static double unit(void) { return (double)(next() >> 11) / 9007199254740992.0; }

/* cli.h's definition of cli_fixed, with printf's digits. */
static void model(char *out, size_t cap, double x, int d)
{
    d = d < 0 ? 0 : d > 9 ? 9 : d;
    double a = fabs(x) * pow10_[d];
    if (!isfinite(x)) {
        snprintf(out, cap, "nan");
    } else if (a >= 9e18) {
        snprintf(out, cap, "%s", x < 0 ? "-1e999" : "1e999");
    } else if (a >= 9e15) {
        snprintf(out, cap, "%.*f", d, x);
    } else {
        unsigned long long v = (unsigned long long)round(a);
        unsigned long long p = (unsigned long long)pow10_[d];
        const char *sign = x < 0 && v != 0 ? "-" : "";
        if (d == 0)
            snprintf(out, cap, "%s%llu", sign, v);
        else
            snprintf(out, cap, "%s%llu.%0*llu", sign, v / p, d, v % p);
    }
}

static long checked, negative_zeros, ties;

/* A difference from printf that cli.h explains, or 0. */
static int explained(const char *ours, const char *theirs, double x, int d)
{
    if (theirs[0] == '-' && strcmp(ours, theirs + 1) == 0 &&
        strspn(ours, "0.") == strlen(ours)) {
        negative_zeros++;
        return 1;
    }
    /* the exact digits after the d-th: how far the exact scaled value is
     * from a tie, in units of the last digit, against the scaled double's
     * last bit */
    char exact[2048];
    int n = snprintf(exact, sizeof exact, "%.*f", d + 30, fabs(x));
    if (n <= 0 || (size_t)n >= sizeof exact)
        return 0;
    char tail[40] = "0.";
    memcpy(tail + 2, exact + n - 30, 30);
    tail[32] = '\0';
    double a = fabs(x) * pow10_[d];
    double ulp = nextafter(a, INFINITY) - a;
    if (fabs(strtod(tail, NULL) - 0.5) <= ulp + 1e-15) {
        ties++;
        return 1;
    }
    return 0;
}

static void check_fixed(double x, int d)
{
    char ours[CLI_NUMBER_MAX], want[CLI_NUMBER_MAX], theirs[2048];
    memset(ours, 'x', sizeof ours);
    cli_fixed(ours, x, d);
    model(want, sizeof want, x, d);
    CHECK_MSG(strcmp(ours, want) == 0, "cli_fixed(%.17g, %d) = %s, want %s", x, d, ours, want);
    /* the same through the appender, after text already there */
    cli_buf b = {0};
    cli_buf_text(&b, "x=");
    cli_buf_fixed(&b, x, d);
    CHECK_MSG(b.len == 2 + strlen(want) && strcmp(b.data + 2, want) == 0,
              "cli_buf_fixed(%.17g, %d) = %s", x, d, b.data);
    cli_buf_free(&b);
    /* JSON's: the same digits, null where there are none */
    char json[CLI_NUMBER_MAX];
    *cli_put_json_number(json, x, d) = '\0';
    CHECK_MSG(strcmp(json, isfinite(x) ? want : "null") == 0, "cli_put_json_number(%.17g, %d) = %s",
              x, d, json);
    checked++;
    int dd = d < 0 ? 0 : d > 9 ? 9 : d;
    if (!isfinite(x) || fabs(x) * pow10_[dd] >= 9e18)
        return;
    snprintf(theirs, sizeof theirs, "%.*f", dd, x);
    CHECK_MSG(strcmp(ours, theirs) == 0 || explained(ours, theirs, x, dd),
              "cli_fixed(%.17g, %d) = %s, printf %s", x, d, ours, theirs);
}

static void check_all_decimals(double x)
{
    for (int d = -1; d <= 10; d++)
        check_fixed(x, d);
}

static void test_fixed_edges(void)
{
    const double edge[] = {0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1.5, 2.5, 0.125, -0.125,
                           0.375, 2.675, 1.005, 0.045, 1e-7, -1e-7, 5e-7, -5e-7,
                           DBL_MAX, -DBL_MAX, DBL_MIN, -DBL_MIN, DBL_TRUE_MIN,
                           -DBL_TRUE_MIN, 4503599627370496.0, 4503599627370496.5,
                           9007199254740992.0, 9007199254740993.0, 123456789.123456789,
                           3600.04, 86399.999999, -0.0000005, 0.0000015, 99.995,
                           INFINITY, -INFINITY, NAN, -NAN};
    for (size_t i = 0; i < sizeof edge / sizeof *edge; i++) {
        double x = edge[i];
        check_all_decimals(x);
        check_all_decimals(nextafter(x, INFINITY));
        check_all_decimals(nextafter(x, -INFINITY));
    }
    /* where the fast path ends (9e15 scaled) and where printf's ends (9e18) */
    for (int d = 0; d <= 9; d++)
        for (int s = -1; s <= 1; s += 2)
            for (double lim = 9e15; lim <= 9e18; lim *= 1000) {
                double x = s * lim / pow10_[d];
                for (int k = 0; k < 4; k++) {
                    check_fixed(x, d);
                    x = nextafter(x, 0.0);
                }
            }
    /* the ties of every number of decimals, and their neighbours */
    for (int d = 0; d <= 9; d++)
        for (int k = 0; k < 2000; k++) {
            double x = ((double)(next() % 2000000) - 1e6 + 0.5) / pow10_[d];
            check_fixed(x, d);
            check_fixed(nextafter(x, INFINITY), d);
            check_fixed(nextafter(x, -INFINITY), d);
        }
    /* "-0" never: negative values that round to zero */
    char buf[CLI_NUMBER_MAX];
    CHECK(strcmp(cli_fixed(buf, -0.0, 2), "0.00") == 0);
    CHECK(strcmp(cli_fixed(buf, -0.004, 2), "0.00") == 0);
    CHECK(strcmp(cli_fixed(buf, -0.005, 2), "-0.01") == 0);
    CHECK(strcmp(cli_fixed(buf, 0.125, 2), "0.13") == 0);
    CHECK(strcmp(cli_fixed(buf, -0.4, 0), "0") == 0);
    CHECK(strcmp(cli_fixed(buf, 2.5, 0), "3") == 0);
    CHECK(strcmp(cli_fixed(buf, 1.0 / 3.0, 6), "0.333333") == 0);
    CHECK(strcmp(cli_fixed(buf, 1.0 / 3.0, 12), "0.333333333") == 0);
    CHECK(strcmp(cli_fixed(buf, 12.5, -3), "13") == 0);
}

static void test_fixed_random(long count)
{
    for (long i = 0; i < count; i++) {
        uint64_t r = next();
        double x;
        switch (i % 5) {
        case 0: /* any bit pattern */
            memcpy(&x, &r, sizeof x);
            break;
        case 1: /* every magnitude from 1e-20 to 1e20 */
            x = (unit() - 0.5) * pow(10.0, (int)(r % 41) - 20);
            break;
        case 2: /* up to where printf takes over */
            x = (unit() - 0.5) * 2e16 / pow10_[r % 10];
            break;
        case 3: /* printf's range */
            x = (unit() - 0.5) * 2e19 / pow10_[r % 10];
            break;
        default: /* what the writers write: times, millimetres, weights */
            x = (double)(int64_t)(r % 20000001) / 1e4 - 1000.0;
            break;
        }
        check_all_decimals(x);
    }
}

static void test_int(void)
{
    const long long edge[] = {0, 1, -1, 9, 10, -10, 99, 100, -100, 999, 1000,
                              2147483647, -2147483647 - 1, 4294967296LL,
                              999999999999999999LL, 1000000000000000000LL,
                              LLONG_MAX, LLONG_MIN, LLONG_MIN + 1};
    char ours[CLI_INT_MAX + 8], want[64];
    for (size_t i = 0; i < sizeof edge / sizeof *edge + 200000; i++) {
        long long v = i < sizeof edge / sizeof *edge ? edge[i]
                                                     : (long long)next() >> (next() % 64);
        *cli_put_int(ours, v) = '\0';
        snprintf(want, sizeof want, "%lld", v);
        CHECK_MSG(strcmp(ours, want) == 0, "cli_put_int(%lld) = %s", v, ours);
        CHECK(strlen(ours) < CLI_INT_MAX);
    }
    /* every power of ten and its neighbours */
    for (unsigned long long p = 1; p <= 1000000000000000000ULL; p *= 10)
        for (long long d = -1; d <= 1; d++)
            for (int s = -1; s <= 1; s += 2) {
                long long v = s * ((long long)p + d);
                *cli_put_int(ours, v) = '\0';
                snprintf(want, sizeof want, "%lld", v);
                CHECK_MSG(strcmp(ours, want) == 0, "cli_put_int(%lld) = %s", v, ours);
            }
}

/* JSON's escapes as json.c documents them, one byte at a time. */
static void plain_escape(char *out, const char *s)
{
    *out++ = '"';
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            out += sprintf(out, "\\%c", *p);
        else if (*p < 0x20 || *p == 0x7f || *p == '<' || *p == '>' || *p == '&')
            out += sprintf(out, "\\u%04x", *p);
        else
            *out++ = (char)*p;
    }
    strcpy(out, "\"");
}

static void test_json(void)
{
    char s[64], want[6 * sizeof s + 3];
    for (int i = 0; i < 20000; i++) {
        size_t n = i < 256 ? 1 : next() % (sizeof s - 1);
        for (size_t k = 0; k < n; k++)
            s[k] = (char)(i < 256 ? (i ? i : 'a') : (int)(next() % 255) + 1);
        s[n] = '\0';
        plain_escape(want, s);
        cli_buf b = {0};
        cli_json_string(&b, s);
        CHECK_MSG(strcmp(b.data, want) == 0 && b.len == strlen(want), "%s vs %s", b.data, want);
        CHECK(b.len <= 6 * n + 2);
        cli_buf_free(&b);
    }
    cli_buf b = {0};
    cli_json_number(&b, NAN, 6);
    cli_buf_text(&b, ",");
    cli_json_number(&b, -INFINITY, 2);
    cli_buf_text(&b, ",");
    cli_json_number(&b, -0.0000004, 6);
    cli_buf_text(&b, ",");
    cli_json_string(&b, "");
    CHECK(strcmp(b.data, "null,null,0.000000,\"\"") == 0);
    cli_buf_free(&b);
}

/* Room made once, pieces written into it, the text ended: across many
 * growths of the buffer, what is there is what was written. */
static void test_buffer(void)
{
    cli_buf b = {0}, want = {0};
    for (int i = 0; i < 20000; i++) {
        char *p = cli_buf_room(&b, 2 * CLI_NUMBER_MAX + CLI_INT_MAX + 8);
        CHECK(b.cap > b.len + 2 * CLI_NUMBER_MAX + CLI_INT_MAX + 8);
        p = CLI_PUT_TEXT(p, "[");
        p = cli_put_int(p, i - 10000);
        p = CLI_PUT_TEXT(p, ", ");
        p = cli_put_fixed(p, i / 7.0, 4);
        p = cli_put_bytes(p, ", ", 2);
        p = cli_put_json_number(p, i % 3 ? -i / 3.0 : NAN, 6);
        p = CLI_PUT_TEXT(p, "]");
        cli_buf_done(&b, p);
        char row[200], t[CLI_NUMBER_MAX];
        snprintf(row, sizeof row, "[%d, %s, ", i - 10000, cli_fixed(t, i / 7.0, 4));
        cli_buf_puts(&want, row);
        cli_buf_puts(&want, i % 3 ? cli_fixed(t, -i / 3.0, 6) : "null");
        cli_buf_puts(&want, "]");
    }
    CHECK(b.len == want.len && strcmp(b.data, want.data) == 0);
    CHECK(b.data[b.len] == '\0');
    cli_buf_free(&b);
    cli_buf_free(&want);
}

int main(int argc, char **argv)
{
    long count = argc > 1 ? atol(argv[1]) : 300000;
    test_fixed_edges();
    test_fixed_random(count);
    test_int();
    test_json();
    test_buffer();
    printf("cli_fixed: %ld values checked; printf differs by its \"-0\" %ld times "
           "and on a tie %ld times\n", checked, negative_zeros, ties);
    return check_report("test_numbers");
}
