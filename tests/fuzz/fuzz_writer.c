/* fuzz_writer.c: the .fap and CSV writers' input (emolip_format_header,
 * emolip_format_frame, emolip_format_frames) with arbitrary frames, names,
 * frame rates, frame counts and buffer sizes.
 *
 * Input layout: a format byte, a buffer-size byte pair, an fps int32, an
 * nframes int64, a name length byte, the name, then the bytes of a frame
 * (zero-padded). Promises checked: the buffer is never written past cap
 * (ASan sees an exactly sized heap buffer), the text is NUL-terminated when
 * cap > 0, *len is the length the whole text needs, the same call with a
 * big enough buffer gives the same text, and what is written is plain
 * ASCII of the format's alphabet; a block of the frame three times (its
 * number counting up) gives the text of the three single calls, as many
 * whole frames as fit in cap. */
#include "fuzz_common.h"

typedef struct input {
    const uint8_t *p;
    size_t n;
} input;

static void take(input *in, void *out, size_t k)
{
    size_t m = k < in->n ? k : in->n;
    memset(out, 0, k);
    memcpy(out, in->p, m);
    in->p += m;
    in->n -= m;
}

static int allowed(int format, int header, char c)
{
    if (c == '\n' || c == ' ' || c == '-' || (c >= '0' && c <= '9'))
        return 1;
    if (format == EMOLIP_FORMAT_CSV)
        return c == ',' || c == '.' || (header && c >= 'A' && c <= 'z');
    /* .fap: the header holds "2.1" and the name token */
    return header && ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                      c == '.' || c == '_');
}

/* Calls the writer with a buffer of exactly cap bytes, then with one big
 * enough, and checks that both agree. */
static void check_call(int header, int format, const char *name, int fps,
                       int64_t nframes, const emolip_frame *f, size_t cap)
{
    char *small = cap ? malloc(cap) : NULL;
    if (cap && !small)
        return;
    size_t len = (size_t)-1;
    int rc = header ? emolip_format_header(format, name, fps, nframes, small, cap, &len)
                    : emolip_format_frame(format, f, small, cap, &len);
    FUZZ_CHECK(rc == EMOLIP_OK || rc < 0);
    if (rc != EMOLIP_OK && rc != EMOLIP_ERR_BUFFER) {
        /* refused: the buffer is emptied, nothing is reported */
        FUZZ_CHECK(len == 0);
        FUZZ_CHECK(cap == 0 || small[0] == '\0');
        free(small);
        return;
    }
    if (rc == EMOLIP_OK) {
        FUZZ_CHECK(cap > len && small[len] == '\0' && strlen(small) == len);
    } else {
        FUZZ_CHECK(cap <= len);
        if (cap > 0)
            FUZZ_CHECK(strlen(small) == cap - 1);
    }
    char *big = malloc(len + 1);
    FUZZ_CHECK(big != NULL);
    size_t len2 = 0;
    int rc2 = header ? emolip_format_header(format, name, fps, nframes, big, len + 1, &len2)
                     : emolip_format_frame(format, f, big, len + 1, &len2);
    FUZZ_CHECK(rc2 == EMOLIP_OK && len2 == len && strlen(big) == len);
    if (cap > 0)
        FUZZ_CHECK(memcmp(small, big, (len < cap - 1 ? len : cap - 1)) == 0);
    for (size_t i = 0; i < len; i++)
        FUZZ_CHECK(allowed(format, header, big[i]));
    FUZZ_CHECK(len > 0 && big[len - 1] == '\n');
    if (!header && format == EMOLIP_FORMAT_FAP) {
        /* two lines: 68 mask flags, then the index and one value per flag */
        int ones = 0;
        for (int i = 0; i < EMOLIP_NFAPS; i++)
            ones += f->mask[i] != 0;
        int fields = 1;
        const char *nl = strchr(big, '\n');
        FUZZ_CHECK(nl && nl - big == 2 * EMOLIP_NFAPS - 1);
        for (const char *c = nl + 1; *c; c++)
            fields += *c == ' ';
        FUZZ_CHECK(fields == 1 + ones);
    }
    free(big);
    free(small);
}

/* The frame three times in one emolip_format_frames call, against the
 * single calls: the same text, whole frames only, the same status. */
static void check_block(int format, const emolip_frame *f, size_t cap)
{
    emolip_frame b[3] = {*f, *f, *f};
    if (f->index >= 0 && f->index < INT64_MAX - 2) {
        b[1].index += 1;
        b[2].index += 2;
    }
    char want[3 * 1024];
    size_t ends[3], n = 0, good = 0;
    int single = EMOLIP_OK;
    for (int i = 0; i < 3 && single == EMOLIP_OK; i++) {
        size_t k = 0;
        single = emolip_format_frame(format, &b[i], want + n, sizeof want - n, &k);
        if (single == EMOLIP_OK) {
            n += k;
            ends[good++] = n;
        }
    }
    size_t fits = 0; /* whole frames and the NUL */
    while (fits < good && ends[fits] < cap)
        fits++;
    int expect = fits < good ? EMOLIP_ERR_BUFFER
                 : good < 3  ? single
                 : cap > 0   ? EMOLIP_OK
                             : EMOLIP_ERR_BUFFER;
    char *buf = cap ? malloc(cap) : NULL;
    if (cap && !buf)
        return;
    size_t len = 7, done = 7;
    int rc = emolip_format_frames(format, b, 3, buf, cap, &len, &done);
    FUZZ_CHECK(rc == expect && done == fits && len == (fits ? ends[fits - 1] : 0));
    if (cap > 0)
        FUZZ_CHECK(memcmp(buf, want, len) == 0 && buf[len] == '\0');
    free(buf);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    input in = {data, size};
    uint8_t sel;
    uint16_t cap16;
    int32_t fps;
    int64_t nframes;
    uint8_t namelen;
    take(&in, &sel, 1);
    take(&in, &cap16, 2);
    take(&in, &fps, 4);
    take(&in, &nframes, 8);
    take(&in, &namelen, 1);
    char name[256];
    take(&in, name, namelen);
    name[namelen] = '\0';
    emolip_frame f;
    take(&in, &f, sizeof f);

    /* formats: the two real ones mostly, sometimes a bad number */
    int format = sel & 3;
    if (format == 0)
        format = (int)(int8_t)sel;
    size_t cap = cap16 % 4096;
    if (sel & 0x80)
        cap = 4096 + cap16; /* room for any frame */
    check_call(1, format, (sel & 0x40) ? NULL : name, fps, nframes, &f, cap);
    check_call(0, format, name, fps, nframes, &f, cap);
    check_block(format, &f, cap);

    /* NULL arguments are refused, never dereferenced */
    size_t len = 7;
    FUZZ_CHECK(emolip_format_frame(format, NULL, NULL, 0, &len) == EMOLIP_ERR_ARG &&
               len == 0);
    FUZZ_CHECK(emolip_format_frame(format, &f, NULL, 16, NULL) == EMOLIP_ERR_ARG);
    FUZZ_CHECK(emolip_format_header(format, name, fps, nframes, NULL, 16, NULL) ==
               EMOLIP_ERR_ARG);
    size_t done = 7;
    FUZZ_CHECK(emolip_format_frames(format, NULL, 1, NULL, 0, &len, &done) ==
                   EMOLIP_ERR_ARG && len == 0 && done == 0);
    FUZZ_CHECK(emolip_format_frames(format, &f, 1, NULL, 16, NULL, NULL) == EMOLIP_ERR_ARG);
    return 0;
}
