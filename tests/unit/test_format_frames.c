/* test_format_frames.c: emolip_format_frames, the frames of a block in one
 * call, against emolip_format_frame called frame by frame: the same bytes
 * for many frames (random masks in runs, random and extreme values, frame
 * numbers counting up across carries and jumping), whole frames only in a
 * buffer that is short, and the same errors. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "emolip.h"

#include <stdint.h>

#define NFRAMES 3000

/* xorshift64*: the same frames on every run. */
static uint64_t rng_state = UINT64_C(0x9e3779b97f4a7c15);

static uint64_t rng(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * UINT64_C(2685821657736338717);
}

static int32_t random_value(void)
{
    static const int32_t edges[] = {0, 1, -1, 9, -9, 10, -10, 99, -99, 100, -100,
                                    999, -999, 1000, -1000, 9999, 10000,
                                    99999, 100000, 999999999, 1000000000,
                                    INT32_MAX, INT32_MIN, INT32_MIN + 1};
    switch (rng() % 4) {
    case 0: return edges[rng() % (sizeof edges / sizeof edges[0])];
    case 1: return (int32_t)(uint32_t)rng();
    case 2: return (int32_t)(rng() % 2001) - 1000;
    default: return (int32_t)(rng() % 19) - 9;
    }
}

static double random_mm(void)
{
    static const double edges[] = {0.0, -0.0, 0.00005, -0.00005, 0.00004,
                                   -0.00004, 0.99995, -0.99995, 9.99995,
                                   1e13, -1e13, 99999999999999.0, 1234.5678};
    switch (rng() % 4) {
    case 0: return edges[rng() % (sizeof edges / sizeof edges[0])];
    case 1: return ((double)(rng() % 2000001) - 1000000.0) / 10000.0;
    case 2: return ((double)(rng() % 20000001) - 10000000.0) / 100000.0 + 0.00005;
    default: return ((double)(int64_t)(rng() % 2000000000000ull) - 1e12) / 7.0;
    }
}

/* A mask of its own: each flag with probability 1/2, 1/8 or 7/8. */
static void random_mask(uint8_t *mask)
{
    unsigned odds = (unsigned)(rng() % 3);
    for (int i = 0; i < EMOLIP_NFAPS; i++) {
        unsigned r = (unsigned)(rng() % 8);
        mask[i] = (uint8_t)(odds == 0 ? r < 4 : odds == 1 ? r < 1 : r < 7);
    }
    mask[0] = mask[1] = 0;
}

/* Frames as a stream makes them, and worse: masks in runs of 1 to 200
 * frames (some empty, some full), frame numbers counting up (across
 * 9 -> 10, 99 -> 100, ...), sometimes repeating or jumping, up to INT64_MAX. */
static void make_frames(emolip_frame *f, size_t n)
{
    uint8_t mask[EMOLIP_NFAPS] = {0};
    size_t run = 0;
    int64_t index = 0;
    for (size_t i = 0; i < n; i++) {
        if (run == 0) {
            run = 1 + (size_t)(rng() % 200);
            int kind = (int)(rng() % 8);
            if (kind == 0)
                memset(mask, 0, sizeof mask);
            else if (kind == 1)
                memset(mask + 2, 1, sizeof mask - 2);
            else
                random_mask(mask);
        }
        run--;
        if (rng() % 50 == 0) {
            static const int64_t jumps[] = {0, 8, 98, 998, 9999998, 99999999999,
                                            INT64_MAX - 3, INT64_MAX, 123456789};
            index = jumps[rng() % (sizeof jumps / sizeof jumps[0])];
        } else if (rng() % 40 == 0) {
            /* the same number again, or an earlier one */
            index = index > 5 ? index - (int64_t)(rng() % 5) : index;
        } else if (index < INT64_MAX) {
            index++;
        }
        memset(&f[i], 0, sizeof f[i]);
        f[i].index = index;
        f[i].time = random_mm();
        f[i].phoneme = (int64_t)(rng() % 100) - 1;
        for (int p = 0; p < EMOLIP_NLIPS; p++)
            f[i].lip[p] = random_mm();
        memcpy(f[i].mask, mask, sizeof mask);
        for (int k = 0; k < EMOLIP_NFAPS; k++)
            f[i].fap[k] = random_value();
    }
}

/* The text of frames one call each, and where each frame's text ends. */
static char *one_by_one(int format, const emolip_frame *f, size_t n, size_t *ends)
{
    size_t cap = n * 1024 + 1, len = 0;
    char *text = malloc(cap);
    if (!text)
        return NULL;
    text[0] = '\0';
    for (size_t i = 0; i < n; i++) {
        size_t k = 0;
        int st = emolip_format_frame(format, &f[i], text + len, cap - len, &k);
        CHECK_STATUS(st, EMOLIP_OK);
        len += k;
        ends[i] = len;
    }
    return text;
}

static const char *format_name(int format)
{
    return format == EMOLIP_FORMAT_FAP ? "fap" : "csv";
}

/* All frames in one call, then in buffers of every kind of size: whole
 * frames each time, the same text in the end. */
static void test_same_text(int format, const emolip_frame *f, size_t n)
{
    size_t *ends = malloc(n * sizeof *ends);
    char *want = ends ? one_by_one(format, f, n, ends) : NULL;
    CHECK(want != NULL);
    if (!want) {
        free(ends);
        return;
    }
    size_t total = ends[n - 1];
    char *got = malloc(total + 64);
    CHECK(got != NULL);
    if (!got) {
        free(want);
        free(ends);
        return;
    }

    size_t len = 1, done = 1;
    memset(got, 'X', total + 64);
    CHECK_STATUS(emolip_format_frames(format, f, n, got, total + 1, &len, &done), EMOLIP_OK);
    CHECK_MSG(len == total && done == n, "%s: len %zu of %zu, done %zu of %zu",
              format_name(format), len, total, done, n);
    CHECK_MSG(memcmp(got, want, total) == 0 && got[total] == '\0', "%s: the text differs",
              format_name(format));
    CHECK(got[total + 1] == 'X');

    /* pieces: buffers from 1 byte to a few frames, chosen at random */
    size_t at = 0, from = 0;
    int ok = 1;
    while (from < n && ok) {
        size_t cap = 1 + (size_t)(rng() % (rng() % 4 == 0 ? 400 : 4000));
        char *piece = malloc(cap + 1);
        if (!piece)
            break;
        piece[cap] = 'X';
        int st = emolip_format_frames(format, f + from, n - from, piece, cap, &len, &done);
        size_t start = from ? ends[from - 1] : 0;
        size_t fits = from; /* the frames that fit whole, with the NUL */
        while (fits < n && ends[fits] - start < cap)
            fits++;
        ok = st == (fits == n ? EMOLIP_OK : EMOLIP_ERR_BUFFER) && done == fits - from &&
             len == (fits ? ends[fits - 1] : 0) - start &&
             memcmp(piece, want + start, len) == 0 && piece[len] == '\0' && piece[cap] == 'X';
        CHECK_MSG(ok, "%s: from frame %zu, cap %zu: status %d, done %zu (want %zu), len %zu",
                  format_name(format), from, cap, st, done, fits - from, len);
        at += len;
        from += done;
        free(piece);
    }
    CHECK(from == n && at == total);

    /* one byte short of a block: the last frame does not fit */
    for (size_t i = 0; i < 200; i++) {
        size_t a = (size_t)(rng() % n), b = a + 1 + (size_t)(rng() % 20);
        if (b > n)
            b = n;
        size_t start = a ? ends[a - 1] : 0, need = ends[b - 1] - start;
        CHECK_STATUS(emolip_format_frames(format, f + a, b - a, got, need, &len, &done),
                     EMOLIP_ERR_BUFFER);
        CHECK(done == b - a - 1 && len == (b - 1 > a ? ends[b - 2] - start : 0));
        CHECK(memcmp(got, want + start, len) == 0 && got[len] == '\0');
        CHECK_STATUS(emolip_format_frames(format, f + a, b - a, got, need + 1, &len, &done),
                     EMOLIP_OK);
        CHECK(done == b - a && len == need && memcmp(got, want + start, need) == 0 &&
              got[need] == '\0');
    }
    free(got);
    free(want);
    free(ends);
}

static void test_empty_and_arguments(void)
{
    emolip_frame f[2];
    make_frames(f, 2);
    char buf[4096];
    size_t len = 7, done = 7;

    /* n = 0: an empty text, which needs a byte for its NUL */
    buf[0] = 'X';
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_FAP, f, 0, buf, sizeof buf, &len, &done),
                 EMOLIP_OK);
    CHECK(buf[0] == '\0' && len == 0 && done == 0);
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_CSV, NULL, 0, buf, 1, &len, &done),
                 EMOLIP_OK);
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_CSV, NULL, 0, NULL, 0, &len, &done),
                 EMOLIP_ERR_BUFFER);
    CHECK(len == 0 && done == 0);
    /* cap 0: nothing fits */
    len = done = 7;
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_FAP, f, 2, NULL, 0, &len, &done),
                 EMOLIP_ERR_BUFFER);
    CHECK(len == 0 && done == 0);
    /* a byte: the NUL alone */
    buf[0] = 'X';
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_CSV, f, 2, buf, 1, &len, &done),
                 EMOLIP_ERR_BUFFER);
    CHECK(buf[0] == '\0' && len == 0 && done == 0);
    /* len and done may be NULL */
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_FAP, f, 2, buf, sizeof buf, NULL, NULL),
                 EMOLIP_OK);

    /* arguments: nothing written */
    static const int formats[] = {0, 3, 99, -1};
    for (size_t i = 0; i < sizeof formats / sizeof formats[0]; i++) {
        len = done = 7;
        buf[0] = 'X';
        CHECK_STATUS(emolip_format_frames(formats[i], f, 2, buf, sizeof buf, &len, &done),
                     EMOLIP_ERR_ARG);
        CHECK(buf[0] == '\0' && len == 0 && done == 0);
    }
    len = done = 7;
    buf[0] = 'X';
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_FAP, NULL, 1, buf, sizeof buf, &len, &done),
                 EMOLIP_ERR_ARG);
    CHECK(buf[0] == '\0' && len == 0 && done == 0);
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_CSV, f, 2, NULL, 16, &len, &done),
                 EMOLIP_ERR_ARG);
    CHECK(len == 0 && done == 0);
}

/* A frame refused by emolip_format_frame stops the block at that frame,
 * with the same status; the frames before it are written. */
static void test_refused_frames(void)
{
    enum { N = 12 };
    emolip_frame f[N];
    char buf[16384], one[2048];
    for (int at = 0; at < N; at += 5) {
        for (int what = 0; what < 9; what++) {
            make_frames(f, N);
            for (int i = 0; i < N; i++) { /* one mask: the refusal is in a run */
                memcpy(f[i].mask, f[0].mask, sizeof f[i].mask);
                f[i].mask[40] = 1;
            }
            int format = what < 5 ? EMOLIP_FORMAT_FAP : EMOLIP_FORMAT_CSV;
            int want = what < 5 ? EMOLIP_ERR_ARG : EMOLIP_ERR_RANGE;
            emolip_frame *bad = &f[at];
            switch (what) {
            case 0: bad->index = -1; break;
            case 1: bad->index = INT64_MIN; break;
            case 2: bad->mask[0] = 1; break;
            case 3: bad->mask[1] = 1; break;
            case 4: bad->mask[40] = 2; break;
            case 5: bad->time = NAN; break;
            case 6: bad->lip[3] = INFINITY; break;
            case 7: bad->lip[6] = -1e14; break;
            default: bad->time = 1e300; break;
            }
            size_t len = 0, k = 0;
            CHECK_STATUS(emolip_format_frame(format, bad, one, sizeof one, &k), want);
            size_t want_len = 0;
            for (int i = 0; i < at; i++) {
                CHECK_STATUS(emolip_format_frame(format, &f[i], one, sizeof one, &k),
                             EMOLIP_OK);
                want_len += k;
            }
            size_t done = 99;
            CHECK_STATUS(emolip_format_frames(format, f, N, buf, sizeof buf, &len, &done),
                         want);
            CHECK_MSG(done == (size_t)at && len == want_len && buf[len] == '\0',
                      "refusal %d at %d: done %zu, len %zu of %zu", what, at, done, len,
                      want_len);
        }
    }
    /* the frame after a refused mask is checked again, not taken from the run */
    make_frames(f, 2);
    memcpy(f[1].mask, f[0].mask, sizeof f[1].mask);
    f[1].mask[1] = 1;
    size_t len, done;
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_FAP, f, 2, buf, sizeof buf, &len, &done),
                 EMOLIP_ERR_ARG);
    CHECK(done == 1);
}

/* A known text, as printf writes it: a block of frames with one mask and
 * frame numbers that carry. */
static void test_known_text(void)
{
    emolip_frame f[3];
    memset(f, 0, sizeof f);
    static const int64_t index[3] = {9, 10, 11};
    for (int i = 0; i < 3; i++) {
        f[i].index = index[i];
        f[i].time = (double)index[i] / 25.0;
        f[i].mask[2] = f[i].mask[67] = 1;
        f[i].fap[2] = -5 * i;
        f[i].fap[67] = INT32_MIN + i;
        f[i].lip[0] = -0.00005 * i;
    }
    char want[4096], got[4096];
    size_t n = 0;
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < EMOLIP_NFAPS; k++)
            n += (size_t)snprintf(want + n, sizeof want - n, "%d%c", f[i].mask[k],
                                  k + 1 < EMOLIP_NFAPS ? ' ' : '\n');
        n += (size_t)snprintf(want + n, sizeof want - n, "%lld %d %d\n",
                              (long long)f[i].index, (int)f[i].fap[2], (int)f[i].fap[67]);
    }
    size_t len = 0, done = 0;
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_FAP, f, 3, got, sizeof got, &len, &done),
                 EMOLIP_OK);
    CHECK_MSG(len == n && strcmp(got, want) == 0, "got:\n%s", got);
    CHECK_STATUS(emolip_format_frames(EMOLIP_FORMAT_CSV, f, 3, got, sizeof got, &len, &done),
                 EMOLIP_OK);
    CHECK_MSG(strcmp(got, "0.3600,0.0000,0.0000,0.0000,0.0000,0.0000,0.0000,0.0000\n"
                          "0.4000,-0.0001,0.0000,0.0000,0.0000,0.0000,0.0000,0.0000\n"
                          "0.4400,-0.0001,0.0000,0.0000,0.0000,0.0000,0.0000,0.0000\n") == 0,
              "got:\n%s", got);
}

/* emolip_format_frame writes the text and its NUL, nothing past them, as
 * snprintf; emolip_format_frames stays inside cap. */
static void test_bytes_past_the_text(void)
{
    emolip_frame f[4];
    make_frames(f, 4);
    for (int format = EMOLIP_FORMAT_FAP; format <= EMOLIP_FORMAT_CSV; format++) {
        for (int i = 0; i < 4; i++) {
            char buf[2048];
            size_t len = 0;
            memset(buf, 'X', sizeof buf);
            CHECK_STATUS(emolip_format_frame(format, &f[i], buf, sizeof buf, &len), EMOLIP_OK);
            size_t untouched = 0;
            for (size_t k = len + 1; k < sizeof buf; k++)
                untouched += buf[k] == 'X';
            CHECK_MSG(untouched == sizeof buf - len - 1, "%s frame %d: %zu bytes past the NUL "
                      "written", format_name(format), i, sizeof buf - len - 1 - untouched);
        }
        char block[4096];
        size_t len = 0, done = 0;
        memset(block, 'X', sizeof block);
        CHECK_STATUS(emolip_format_frames(format, f, 4, block, 3000, &len, &done), EMOLIP_OK);
        CHECK(done == 4 && block[len] == '\0');
        for (size_t k = 3000; k < sizeof block; k++)
            CHECK(block[k] == 'X');
    }
}

int main(void)
{
    emolip_frame *f = malloc(NFRAMES * sizeof *f);
    CHECK(f != NULL);
    if (f) {
        make_frames(f, NFRAMES);
        test_same_text(EMOLIP_FORMAT_FAP, f, NFRAMES);
        test_same_text(EMOLIP_FORMAT_CSV, f, NFRAMES);
        free(f);
    }
    test_empty_and_arguments();
    test_refused_frames();
    test_known_text();
    test_bytes_past_the_text();
    return check_report("test_format_frames");
}
