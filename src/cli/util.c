/* util.c: diagnostics, the progress line, growable buffers, numbers and
 * files: the small tools every command uses. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "numbers.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ---- diagnostics ---- */

/* The program's only mutable global: how standard error is being used. */
static struct {
    int quiet;
    int verbose;
    int strict;
    long warnings;        /* warnings given (or, quiet, that would have been) */
    uint64_t *seen;       /* hashes of the warning texts given: an open set */
    size_t nseen, seencap;
    int progress_shown;   /* a progress line is on the terminal */
    int progress_checked; /* isatty has been asked */
    int progress_tty;
    double started;       /* monotonic seconds when progress began */
    double last;          /* last update */
} diag;

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void clear_progress(void)
{
    if (diag.progress_shown) {
        fputs("\r\033[K", stderr);
        diag.progress_shown = 0;
    }
}

int cli_error(int status, const char *fmt, ...)
{
    clear_progress();
    va_list ap;
    va_start(ap, fmt);
    fputs("emolip: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return status;
}

/* Adds a text's hash to the set of warnings given: 1 if it is new. */
static int first_time(const char *text)
{
    uint64_t h = 14695981039346656037ull; /* FNV-1a */
    for (const unsigned char *p = (const unsigned char *)text; *p; p++)
        h = (h ^ *p) * 1099511628211ull;
    h |= 1; /* 0 marks a free slot */
    if (2 * (diag.nseen + 1) > diag.seencap) {
        size_t cap = diag.seencap ? 2 * diag.seencap : 256;
        uint64_t *set = calloc(cap, sizeof *set);
        if (!set)
            return 1; /* without memory, every warning is said */
        for (size_t i = 0; i < diag.seencap; i++)
            if (diag.seen[i]) {
                size_t j = (size_t)(diag.seen[i] % cap);
                while (set[j])
                    j = (j + 1) % cap;
                set[j] = diag.seen[i];
            }
        free(diag.seen);
        diag.seen = set;
        diag.seencap = cap;
    }
    size_t j = (size_t)(h % diag.seencap);
    while (diag.seen[j]) {
        if (diag.seen[j] == h)
            return 0;
        j = (j + 1) % diag.seencap;
    }
    diag.seen[j] = h;
    diag.nseen++;
    return 1;
}

void cli_warning(const char *fmt, ...)
{
    char text[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (!first_time(text))
        return;
    diag.warnings++;
    if (diag.quiet)
        return;
    clear_progress();
    fprintf(stderr, "emolip: warning: %s\n", text);
}

void cli_note(const char *fmt, ...)
{
    char text[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (diag.quiet || !first_time(text))
        return;
    clear_progress();
    fprintf(stderr, "emolip: note: %s\n", text);
}

void cli_hint(const char *fmt, ...)
{
    if (diag.quiet)
        return;
    clear_progress();
    va_list ap;
    va_start(ap, fmt);
    fputs("emolip: hint: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

void cli_set_strict(int strict) { diag.strict = strict; }

long cli_warning_count(void) { return diag.warnings; }

int cli_strict_status(int status)
{
    free(diag.seen);
    diag.seen = NULL;
    diag.nseen = diag.seencap = 0;
    if (status != CLI_EXIT_OK || !diag.strict || diag.warnings == 0)
        return status;
    return cli_error(CLI_EXIT_USAGE, "%ld warning%s, and --strict makes them errors",
                     diag.warnings, diag.warnings == 1 ? "" : "s");
}

void cli_set_quiet(int quiet) { diag.quiet = quiet; }

void cli_set_verbose(int verbose) { diag.verbose = verbose; }

int cli_verbose(void) { return diag.verbose && !diag.quiet; }

int cli_quiet(void) { return diag.quiet; }

void cli_progress(size_t utterances, double seconds)
{
    if (diag.quiet)
        return;
    if (!diag.progress_checked) {
        diag.progress_checked = 1;
        diag.progress_tty = isatty(STDERR_FILENO);
        diag.started = now_seconds();
    }
    if (!diag.progress_tty || utterances < 2)
        return;
    double t = now_seconds();
    /* Only a run that lasts is worth a progress line. */
    if (t - diag.started < 0.5 || t - diag.last < 0.1)
        return;
    diag.last = t;
    char num[CLI_NUMBER_MAX];
    fprintf(stderr, "\r\033[Kemolip: %zu utterances, %s s of speech",
            utterances, cli_fixed(num, seconds, 1));
    diag.progress_shown = 1;
}

void cli_progress_text(const char *fmt, ...)
{
    if (diag.quiet)
        return;
    if (!diag.progress_checked) {
        diag.progress_checked = 1;
        diag.progress_tty = isatty(STDERR_FILENO);
        diag.started = now_seconds();
    }
    double t = now_seconds();
    if (!diag.progress_tty || t - diag.started < 0.5 || t - diag.last < 0.1)
        return;
    diag.last = t;
    va_list ap;
    va_start(ap, fmt);
    fputs("\r\033[Kemolip: ", stderr);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    diag.progress_shown = 1;
}

void cli_progress_end(void) { clear_progress(); }

/* ---- memory and buffers ---- */

void *cli_xrealloc(void *p, size_t size)
{
    void *q = realloc(p, size ? size : 1);
    if (!q) {
        cli_error(CLI_EXIT_FAIL, "out of memory");
        exit(CLI_EXIT_FAIL);
    }
    return q;
}

void cli_copy_text(char *dst, size_t cap, const char *s)
{
    size_t n = strlen(s);
    if (n >= cap)
        n = cap - 1;
    memcpy(dst, s, n);
    dst[n] = '\0';
}

static int buf_reserve(cli_buf *b, size_t extra)
{
    if (extra > SIZE_MAX / 2 - b->len)
        return -1;
    size_t need = b->len + extra + 1;
    if (need <= b->cap)
        return 0;
    size_t cap = b->cap ? b->cap : 256;
    while (cap < need)
        cap *= 2;
    char *p = realloc(b->data, cap);
    if (!p)
        return -1;
    b->data = p;
    b->cap = cap;
    return 0;
}

int cli_buf_add(cli_buf *b, const void *p, size_t n)
{
    if (buf_reserve(b, n) != 0)
        return -1;
    if (n)
        memcpy(b->data + b->len, p, n);
    b->len += n;
    b->data[b->len] = '\0';
    return 0;
}

int cli_buf_puts(cli_buf *b, const char *s) { return cli_buf_add(b, s, strlen(s)); }

int cli_buf_printf(cli_buf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0 || buf_reserve(b, (size_t)n) != 0)
        return -1;
    va_start(ap, fmt);
    vsnprintf(b->data + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
    return 0;
}

void cli_buf_free(cli_buf *b)
{
    free(b->data);
    b->data = NULL;
    b->len = b->cap = 0;
}

/* ---- files ---- */

void cli_remove_partial(const char *path)
{
    struct stat st;
    /* only a file this run made: never a device such as /dev/null, which
     * root could otherwise delete */
    if (path && stat(path, &st) == 0 && S_ISREG(st.st_mode))
        remove(path);
}

const char *cli_display_name(const char *path)
{
    return strcmp(path, "-") == 0 ? "<stdin>" : path;
}

/* Inputs larger than this are refused: no phoneme list comes close. */
#define MAX_INPUT_BYTES (256u * 1024u * 1024u)

int cli_read_all(const char *path, cli_buf *out)
{
    int is_stdin = strcmp(path, "-") == 0;
    FILE *f = is_stdin ? stdin : fopen(path, "rb");
    if (!f)
        return cli_error(CLI_EXIT_USAGE, "%s: %s", path, strerror(errno));
    /* Read straight into the buffer, sized at once for a regular file (and
     * a byte more, for the read that finds the end): a buffer that doubles
     * as it fills copies the text at each step, and every page it copies
     * to is one more page fault. */
    struct stat st;
    size_t want = 65536;
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0 &&
        (uintmax_t)st.st_size <= MAX_INPUT_BYTES)
        want = (size_t)st.st_size + 1;
    size_t n;
    int status = CLI_EXIT_OK;
    for (;;) {
        /* room for a byte besides the NUL, or more room */
        if (out->cap - out->len < 2 && buf_reserve(out, want) != 0) {
            status = cli_error(CLI_EXIT_FAIL, "%s: out of memory",
                               cli_display_name(path));
            break;
        }
        if ((n = fread(out->data + out->len, 1, out->cap - out->len - 1, f)) == 0)
            break;
        if (out->len + n > MAX_INPUT_BYTES) {
            status = cli_error(CLI_EXIT_USAGE, "%s: larger than %u MiB",
                               cli_display_name(path), MAX_INPUT_BYTES >> 20);
            break;
        }
        out->len += n;
        want = 65536;
    }
    if (status == CLI_EXIT_OK && ferror(f))
        status = cli_error(CLI_EXIT_FAIL, "%s: read error: %s",
                           cli_display_name(path), strerror(errno));
    if (status == CLI_EXIT_OK && cli_buf_add(out, "", 0) != 0)
        status = cli_error(CLI_EXIT_FAIL, "out of memory");
    if (!is_stdin)
        fclose(f);
    return status;
}

/* A whole file written at once: to a temporary file beside it, renamed over
 * it once complete, so that a failed write (or a reader) never sees half a
 * file and an input given as the output (build-db --merge) is read whole
 * first. What is not a regular file (a device, a pipe) is written to as it
 * is, never replaced. */
int cli_write_file(const char *path, const void *data, size_t len)
{
    if (!data)
        data = "";
    if (!path || strcmp(path, "-") == 0) {
        if (fwrite(data, 1, len, stdout) != len || fflush(stdout) != 0)
            return cli_error(CLI_EXIT_FAIL, "<stdout>: write error: %s", strerror(errno));
        return CLI_EXIT_OK;
    }
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        FILE *f = fopen(path, "wb");
        if (!f)
            return cli_error(CLI_EXIT_FAIL, "%s: %s", path, strerror(errno));
        int ok = fwrite(data, 1, len, f) == len;
        ok = fclose(f) == 0 && ok;
        return ok ? CLI_EXIT_OK
                  : cli_error(CLI_EXIT_FAIL, "%s: write error: %s", path, strerror(errno));
    }
    size_t n = strlen(path);
    char *tmp = cli_xrealloc(NULL, n + 16);
    snprintf(tmp, n + 16, "%s.tmpXXXXXX", path);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        int rc = cli_error(CLI_EXIT_FAIL, "%s: %s", path, strerror(errno));
        free(tmp);
        return rc;
    }
    /* mkstemp makes it 0600; a new file gets the usual mode */
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    FILE *f = fdopen(fd, "wb");
    int ok = f && fwrite(data, 1, len, f) == len;
    ok = f && fclose(f) == 0 && ok;
    if (!f)
        close(fd);
    if (ok && rename(tmp, path) != 0)
        ok = 0;
    int rc = CLI_EXIT_OK;
    if (!ok) {
        rc = cli_error(CLI_EXIT_FAIL, "%s: write error: %s", path, strerror(errno));
        remove(tmp);
    }
    free(tmp);
    return rc;
}

int cli_is_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

int cli_is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

const char *cli_basename(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

static int lower(int c) { return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c; }

int cli_strcasecmp(const char *a, const char *b)
{
    for (;; a++, b++) {
        int d = lower((unsigned char)*a) - lower((unsigned char)*b);
        if (d != 0 || !*a)
            return d;
    }
}

int cli_has_suffix(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && cli_strcasecmp(s + n - m, suffix) == 0;
}

/* ---- numbers ---- */

/* The digits of u, without leading zeros: its length first, then the
 * digits two at a time from the last. */
static char *put_unsigned(char *p, unsigned long long u)
{
    static const unsigned long long pow10[20] = {
        1ULL, 10ULL, 100ULL, 1000ULL, 10000ULL, 100000ULL, 1000000ULL, 10000000ULL,
        100000000ULL, 1000000000ULL, 10000000000ULL, 100000000000ULL,
        1000000000000ULL, 10000000000000ULL, 100000000000000ULL,
        1000000000000000ULL, 10000000000000000ULL, 100000000000000000ULL,
        1000000000000000000ULL, 10000000000000000000ULL};
    if (u < 10) {
        *p = (char)('0' + (int)u);
        return p + 1;
    }
    if (u < 100)
        return cli_put_pair(p, (unsigned)u);
    int n = 3;
    while (n < 20 && u >= pow10[n])
        n++;
    char *end = p + n, *q = end;
    for (; u >= 100; u /= 100)
        cli_put_pair(q -= 2, (unsigned)(u % 100));
    if (u >= 10)
        cli_put_pair(q - 2, (unsigned)u);
    else
        q[-1] = (char)('0' + (int)u);
    return end;
}

/* A scaled value whose whole part has five digits or more. */
char *cli_put_scaled_long(char *p, unsigned long long v, int decimals)
{
    unsigned long long whole = v / cli_pow10_32[decimals];
    p = put_unsigned(p, whole);
    return decimals ? cli_put_fraction(p, (uint32_t)(v - whole * cli_pow10_32[decimals]), decimals)
                    : p;
}

/* What the fast path of cli_put_fixed leaves: scaled values of 9e15 or
 * more, and those that are not finite. */
char *cli_put_fixed_far(char *p, double x, double scaled, int decimals)
{
    if (isfinite(x) && scaled < 9e18) {
        /* beyond where the fast rounding is exact: as printf */
        int n = snprintf(p, CLI_NUMBER_MAX, "%.*f", decimals, x);
        return p + (n > 0 && n < CLI_NUMBER_MAX ? n : 0);
    }
    const char *text = isfinite(x) ? (x < 0 ? "-1e999" : "1e999") : "nan";
    size_t n = strlen(text);
    memcpy(p, text, n);
    return p + n;
}

char *cli_put_fixed(char *p, double x, int decimals)
{
    return cli_put_fixed_inline(p, x, decimals, 0);
}

char *cli_put_json_number(char *p, double x, int decimals)
{
    return cli_put_fixed_inline(p, x, decimals, 1);
}

const char *cli_fixed(char *buf, double x, int decimals)
{
    *cli_put_fixed(buf, x, decimals) = '\0';
    return buf;
}

char *cli_put_int(char *p, long long v)
{
    unsigned long long u = v < 0 ? 0ULL - (unsigned long long)v : (unsigned long long)v;
    *p = '-';
    p += v < 0;
    /* indices and FAP values: most have one or two digits */
    if (u < 10) {
        *p = (char)('0' + (int)u);
        return p + 1;
    }
    return u < 100 ? cli_put_pair(p, (unsigned)u) : put_unsigned(p, u);
}

int cli_parse_number(const char *s, double *out)
{
    if (!s || !*s)
        return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(v))
        return -1;
    /* strtod also takes "nan", "inf" and hex; only decimals are numbers. */
    for (const char *p = s; *p; p++)
        if (!strchr("0123456789+-.eE", *p))
            return -1;
    *out = v;
    return 0;
}

char *cli_buf_room(cli_buf *b, size_t n)
{
    if (b->cap - b->len <= n) { /* len < cap once used: the NUL */
        size_t cap = b->cap ? b->cap : 256;
        while (cap - b->len <= n)
            cap *= 2;
        b->data = cli_xrealloc(b->data, cap);
        b->cap = cap;
    }
    return b->data + b->len;
}

void cli_buf_fixed(cli_buf *b, double x, int decimals)
{
    char *p = cli_buf_room(b, CLI_NUMBER_MAX);
    cli_buf_done(b, cli_put_fixed(p, x, decimals));
}

void cli_buf_int(cli_buf *b, long long v)
{
    char *p = cli_buf_room(b, CLI_INT_MAX);
    cli_buf_done(b, cli_put_int(p, v));
}

void cli_buf_text(cli_buf *b, const char *s)
{
    size_t n = strlen(s);
    memcpy(cli_buf_room(b, n), s, n + 1);
    b->len += n;
}

int cli_parse_integer(const char *s, long long *out)
{
    if (!s || !*s)
        return -1;
    char *end;
    errno = 0;
    long long v = strtoll(s, &end, 10);
    if (*end != '\0' || errno == ERANGE)
        return -1;
    *out = v;
    return 0;
}

/* ---- SVG ---- */

void cli_xml_text(cli_buf *b, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&': cli_buf_puts(b, "&amp;"); break;
        case '<': cli_buf_puts(b, "&lt;"); break;
        case '>': cli_buf_puts(b, "&gt;"); break;
        case '"': cli_buf_puts(b, "&quot;"); break;
        case '\'': cli_buf_puts(b, "&apos;"); break;
        default:
            if ((unsigned char)*s >= 0x20 || *s == '\t')
                cli_buf_add(b, s, 1);
        }
    }
}

void cli_svg_text(cli_buf *b, double x, double y, const char *cls,
                  const char *anchor, const char *text)
{
    char a[CLI_NUMBER_MAX], c[CLI_NUMBER_MAX];
    cli_buf_printf(b, "<text class=\"%s\" x=\"%s\" y=\"%s\" text-anchor=\"%s\">",
                   cls, cli_fixed(a, x, 2), cli_fixed(c, y, 2), anchor);
    cli_xml_text(b, text);
    cli_buf_puts(b, "</text>\n");
}

void cli_svg_line(cli_buf *b, const char *cls, double x1, double y1, double x2,
                  double y2)
{
    char a[CLI_NUMBER_MAX], c[CLI_NUMBER_MAX], d[CLI_NUMBER_MAX],
        e[CLI_NUMBER_MAX];
    cli_buf_printf(b, "<line class=\"%s\" x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\"/>\n",
                   cls, cli_fixed(a, x1, 2), cli_fixed(c, y1, 2), cli_fixed(d, x2, 2),
                   cli_fixed(e, y2, 2));
}
