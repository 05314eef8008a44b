/* output.c: the output files of say and synth.
 *
 *   fap      ASCII MPEG-4 .fap 2.1 through emolip_format_header/frames. The
 *            header holds the number of frames, which a stream only knows
 *            at its end: frames go to a temporary file first, so the count
 *            is exact even when the output is a pipe.
 *   csv      the labial parameters through emolip_format_header/frames,
 *            written as the blocks of frames come.
 *   json     one object: settings, "frames" (FAPs and labial parameters),
 *            "phonemes" (visemes, contexts, k, final targets, the emotion
 *            and qualifiers given, the blend used inside a transition).
 *            Frames are written as they come; phonemes wait in a temporary
 *            file.
 *   targets  TSV, one row per target point of every phoneme.
 *   and the formats written through a rig (--rig): rigout.c.
 *
 * A failed run leaves no partial output file behind. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "numbers.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- names and formats ---- */

int cli_output_format(const cli_opts *o)
{
    if (o->format != CLI_OUT_AUTO)
        return o->format;
    const char *p = o->output;
    if (o->rig) /* rigout.c refines JSON for a discrete rig */
        return p && cli_has_suffix(p, ".csv")   ? CLI_OUT_WEIGHTS_CSV
               : p && cli_has_suffix(p, ".tsv") ? CLI_OUT_RHUBARB_TSV
                                                : CLI_OUT_WEIGHTS_JSON;
    if (p && strcmp(p, "-") != 0) {
        if (cli_has_suffix(p, ".csv"))
            return CLI_OUT_CSV;
        if (cli_has_suffix(p, ".json"))
            return CLI_OUT_JSON;
        if (cli_has_suffix(p, ".tsv"))
            return CLI_OUT_TARGETS;
    }
    return CLI_OUT_FAP;
}

static int fap_name_char(char c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
           (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
}

/* The .fap name: --name as given (checked by the options), else the output
 * file's name with every other byte replaced by '_', else "emolip". */
static void fap_name(char *out, size_t cap, const cli_opts *o)
{
    const char *src = o->name;
    if (!src && o->output && strcmp(o->output, "-") != 0)
        src = cli_basename(o->output);
    if (!src || !*src)
        src = "emolip";
    size_t n = 0;
    for (; src[n] && n + 1 < cap; n++)
        out[n] = fap_name_char(src[n]) ? src[n] : '_';
    out[n] = '\0';
}

/* ---- writing ---- */

/* The stdio buffer of the output and temporary files. */
#define CLI_IO_BUFFER ((size_t)1 << 20)

/* Gives f a buffer of CLI_IO_BUFFER bytes, kept in *buf until f is closed
 * (glibc takes the size of setvbuf only with the caller's buffer). */
static void big_buffer(FILE *f, char **buf)
{
    *buf = malloc(CLI_IO_BUFFER);
    if (*buf && setvbuf(f, *buf, _IOFBF, CLI_IO_BUFFER) != 0) {
        free(*buf);
        *buf = NULL;
    }
}

static int write_failed(cli_output *out)
{
    if (errno == EPIPE)
        return CLI_EXIT_FAIL; /* the reader went away: nothing to say */
    return cli_error(CLI_EXIT_FAIL, "%s: write error: %s",
                     out->path ? out->path : "<stdout>", strerror(errno));
}

int cli_output_put(cli_output *out, FILE *f, const char *s, size_t n)
{
    if (fwrite(s, 1, n, f) != n)
        return f == out->out ? write_failed(out)
                             : cli_error(CLI_EXIT_FAIL,
                                         "temporary file: write error: %s",
                                         strerror(errno));
    return CLI_EXIT_OK;
}

static int put(cli_output *out, FILE *f, const char *s, size_t n)
{
    return cli_output_put(out, f, s, n);
}

static int put_buf(cli_output *out, FILE *f, cli_buf *b)
{
    int rc = b->data ? put(out, f, b->data, b->len) : CLI_EXIT_OK;
    b->len = 0;
    return rc;
}

/* Formats a block of frames with the library writer and writes the text:
 * one write a block (of the frames that fit in the buffer), not one a
 * frame. */
static int put_frames(cli_output *out, FILE *f, int format,
                      const emolip_frame *frames, size_t n)
{
    char text[32768]; /* far more than a frame's text, which is below 1 KiB */
    while (n > 0) {
        size_t len = 0, done = 0;
        int st = emolip_format_frames(format, frames, n, text, sizeof text, &len,
                                      &done);
        int rc = put(out, f, text, len);
        if (rc != CLI_EXIT_OK)
            return rc;
        if (st != EMOLIP_OK && (st != EMOLIP_ERR_BUFFER || done == 0))
            return cli_error(CLI_EXIT_FAIL, "frame %lld: %s",
                             (long long)frames[done].index, emolip_status_str(st));
        frames += done;
        n -= done;
    }
    return CLI_EXIT_OK;
}

static const char *kind_name(int kind)
{
    switch (kind) {
    case EMOLIP_KIND_PAUSE: return "pause";
    case EMOLIP_KIND_VOWEL: return "vowel";
    case EMOLIP_KIND_CONSONANT: return "consonant";
    default: return "unknown";
    }
}

static const char *source_name(int source)
{
    switch (source) {
    case EMOLIP_SOURCE_TABLE: return "table";
    case EMOLIP_SOURCE_NEAREST: return "nearest";
    case EMOLIP_SOURCE_UNKNOWN: return "unknown";
    default: return "?";
    }
}

static const char *viseme_name(const cli_output *out, int v)
{
    const char *name = v >= 0 ? emolip_db_viseme_name(out->e->db, v) : NULL;
    return name ? name : "-";
}

/* ---- fap ---- */

static int fap_frames(cli_output *out, const emolip_frame *f, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (f[i].index != out->nframes + (int64_t)i)
            return cli_error(CLI_EXIT_FAIL, "internal error: frame %lld "
                             "arrived as frame %lld", (long long)f[i].index,
                             (long long)(out->nframes + (int64_t)i));
    int rc = put_frames(out, out->direct ? out->out : out->tmp, EMOLIP_FORMAT_FAP, f, n);
    if (rc == CLI_EXIT_OK)
        out->nframes += (int64_t)n;
    return rc;
}

static int copy_file(cli_output *out, FILE *from)
{
    if (fflush(from) != 0 || fseek(from, 0, SEEK_SET) != 0)
        return cli_error(CLI_EXIT_FAIL, "temporary file: %s", strerror(errno));
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, from)) > 0) {
        int rc = put(out, out->out, buf, n);
        if (rc != CLI_EXIT_OK)
            return rc;
    }
    if (ferror(from))
        return cli_error(CLI_EXIT_FAIL, "temporary file: read error");
    return CLI_EXIT_OK;
}

static int fap_header_text(const cli_output *out, int64_t nframes, char *head, size_t cap,
                           size_t *len)
{
    int st = emolip_format_header(EMOLIP_FORMAT_FAP, out->name, out->o->fps, nframes, head,
                                  cap, len);
    if (st != EMOLIP_OK)
        return cli_error(CLI_EXIT_FAIL, ".fap header: %s", emolip_status_str(st));
    return CLI_EXIT_OK;
}

/* The header first, when the number of frames is known and the output a
 * regular file that can be rewritten if the number was wrong. */
static int fap_begin(cli_output *out)
{
    struct stat st;
    if (out->expect < 0 || !out->path || fstat(fileno(out->out), &st) != 0 ||
        !S_ISREG(st.st_mode))
        return CLI_EXIT_OK;
    char head[512];
    int rc = fap_header_text(out, out->expect, head, sizeof head, &out->head_len);
    if (rc == CLI_EXIT_OK)
        rc = put(out, out->out, head, out->head_len);
    out->direct = rc == CLI_EXIT_OK;
    return rc;
}

/* Direct frames under a header that counted wrong: the frames move to the
 * temporary file and come back after the right header. */
static int fap_rewrite(cli_output *out)
{
    if (fflush(out->out) != 0)
        return write_failed(out);
    if (fseek(out->out, (long)out->head_len, SEEK_SET) != 0 || fseek(out->tmp, 0, SEEK_SET) != 0)
        return cli_error(CLI_EXIT_FAIL, "%s: %s", out->path, strerror(errno));
    FILE *keep = out->out;
    FILE *in = fopen(out->path, "rb");
    if (!in)
        return cli_error(CLI_EXIT_FAIL, "%s: %s", out->path, strerror(errno));
    int rc = CLI_EXIT_OK;
    if (fseek(in, (long)out->head_len, SEEK_SET) != 0)
        rc = cli_error(CLI_EXIT_FAIL, "%s: %s", out->path, strerror(errno));
    char buf[65536];
    size_t n;
    while (rc == CLI_EXIT_OK && (n = fread(buf, 1, sizeof buf, in)) > 0)
        rc = put(out, out->tmp, buf, n);
    if (rc == CLI_EXIT_OK && ferror(in))
        rc = cli_error(CLI_EXIT_FAIL, "%s: read error", out->path);
    fclose(in);
    char head[512];
    size_t len;
    if (rc == CLI_EXIT_OK)
        rc = fap_header_text(out, out->nframes, head, sizeof head, &len);
    if (rc == CLI_EXIT_OK && (fseek(keep, 0, SEEK_SET) != 0 || ftruncate(fileno(keep), 0) != 0))
        rc = cli_error(CLI_EXIT_FAIL, "%s: %s", out->path, strerror(errno));
    if (rc == CLI_EXIT_OK)
        rc = put(out, keep, head, len);
    return rc != CLI_EXIT_OK ? rc : copy_file(out, out->tmp);
}

static int fap_close(cli_output *out)
{
    if (out->direct)
        return out->nframes == out->expect ? CLI_EXIT_OK : fap_rewrite(out);
    char head[512];
    size_t len;
    int rc = fap_header_text(out, out->nframes, head, sizeof head, &len);
    if (rc == CLI_EXIT_OK)
        rc = put(out, out->out, head, len);
    return rc != CLI_EXIT_OK ? rc : copy_file(out, out->tmp);
}

/* ---- csv ---- */

static int csv_begin(cli_output *out)
{
    char head[128];
    size_t len;
    int st = emolip_format_header(EMOLIP_FORMAT_CSV, NULL, 0, 0, head,
                                  sizeof head, &len);
    if (st != EMOLIP_OK)
        return cli_error(CLI_EXIT_FAIL, "CSV header: %s", emolip_status_str(st));
    return put(out, out->out, head, len);
}

static int csv_frames(cli_output *out, const emolip_frame *f, size_t n)
{
    int rc = put_frames(out, out->out, EMOLIP_FORMAT_CSV, f, n);
    if (rc == CLI_EXIT_OK)
        out->nframes += (int64_t)n;
    return rc;
}

/* ---- json ---- */

static int json_begin(cli_output *out)
{
    const cli_opts *o = out->o;
    const cli_settings *s = &o->set;
    cli_buf b = {0};
    cli_buf_printf(&b, "{\n\"generator\": \"emolip %s\",\n\"fps\": %d,\n",
                   emolip_version_string(), o->fps);
    cli_buf_puts(&b, "\"database\": ");
    cli_json_string(&b, emolip_db_name(out->e->db));
    cli_buf_puts(&b, ",\n\"language\": ");
    cli_json_string(&b, out->language ? out->language : emolip_lang_name(out->e->lang));
    cli_buf_puts(&b, ",\n\"emotion\": ");
    cli_json_string(&b, out->emotion ? out->emotion : "neutral");
    cli_buf_puts(&b, ",\n\"tension\": ");
    cli_json_number(&b, s->tension, 4);
    cli_buf_puts(&b, ",\n\"articulation\": ");
    cli_json_number(&b, s->articulation, 4);
    cli_buf_puts(&b, ",\n\"rate\": ");
    if (s->rate > 0)
        cli_json_number(&b, s->rate, 4);
    else
        cli_buf_puts(&b, "\"auto\"");
    cli_buf_printf(&b, ",\n\"coarticulation\": %s,\n\"correlation\": %s,\n",
                   s->coarticulation ? "true" : "false",
                   s->correlation ? "true" : "false");
    cli_buf_puts(&b, "\"frames\": [");
    int rc = put_buf(out, out->out, &b);
    cli_buf_free(&b);
    return rc;
}

/* A key written once a frame or a phoneme ("\"JAW\": ", "\"51\": "), made
 * once from the library's names and padded to a fixed size, so that it is
 * copied in one move (what lies past its length is written over by what
 * follows). */
#define JSON_KEY 16
typedef struct json_key {
    char text[JSON_KEY];
    size_t len;
} json_key;

/* The JSON format's state: the keys, the FAPs the frames drive, the buffer
 * every frame batch is written into, and the one the phonemes gather in on
 * their way to the temporary file (JSON_PHONEMES_PUT bytes at a time). */
#define JSON_PHONEMES_PUT ((size_t)64 << 10)
struct cli_jsonout {
    cli_buf text, phonemes;
    json_key lip[EMOLIP_NLIPS]; /* after the first, with the ", " before */
    json_key fap[EMOLIP_NFAPS], next_fap[EMOLIP_NFAPS]; /* the same */
    json_key emotion[EMOLIP_NEMOTIONS];
    /* the mask of the last frame (the frames of a run share theirs), the
     * FAPs it drives and the key each is written with */
    uint8_t mask[EMOLIP_NFAPS];
    int have_mask, ndriven;
    uint8_t driven[EMOLIP_NFAPS];
    const json_key *driven_key[EMOLIP_NFAPS];
};

/* "\"NAME\": ", after ", " for any but the first of a list. */
static void json_key_make(json_key *k, const char *name, int first)
{
    size_t n = strlen(name), at = first ? 0 : 2;
    if (n > JSON_KEY - 6) { /* the library's names are a few letters */
        cli_error(CLI_EXIT_FAIL, "internal error: '%s' is too long for a JSON key", name);
        exit(CLI_EXIT_FAIL);
    }
    memcpy(k->text, ", \"", 3);
    memcpy(k->text + 3, name, n);
    memcpy(k->text + 3 + n, "\": ", 3);
    if (first)
        memmove(k->text, k->text + 2, n + 4);
    k->len = n + 4 + at;
}

static inline char *json_key_put(char *p, const json_key *k)
{
    memcpy(p, k->text, JSON_KEY);
    return p + k->len;
}

static struct cli_jsonout *json_state(cli_output *out)
{
    if (out->json)
        return out->json;
    struct cli_jsonout *j = cli_xrealloc(NULL, sizeof *j);
    memset(j, 0, sizeof *j);
    char num[CLI_INT_MAX + 1];
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        json_key_make(&j->lip[p], emolip_lip_name(p), p == 0);
    for (int i = 0; i < EMOLIP_NFAPS; i++) {
        *cli_put_int(num, i + 1) = '\0';
        json_key_make(&j->fap[i], num, 1);
        json_key_make(&j->next_fap[i], num, 0);
    }
    for (int e = 0; e < EMOLIP_NEMOTIONS; e++)
        json_key_make(&j->emotion[e], emolip_emotion_id_name(e), 1);
    return out->json = j;
}

static void json_free(cli_output *out)
{
    if (out->json) {
        cli_buf_free(&out->json->text);
        cli_buf_free(&out->json->phonemes);
    }
    free(out->json);
    out->json = NULL;
}

/* Room for a number or a key with the separators around it. */
#define JSON_NUMBER (4 + CLI_NUMBER_MAX)
#define JSON_KEYED (4 + JSON_KEY)

/* The longest frame: its punctuation and keys, a number for the time and
 * each lip, a whole number for the index, the phoneme and each FAP. */
#define JSON_FRAME_MAX                                                          \
    (96 + 2 * CLI_INT_MAX + JSON_NUMBER + EMOLIP_NLIPS * (JSON_KEYED + JSON_NUMBER) + \
     EMOLIP_NFAPS * (JSON_KEYED + CLI_INT_MAX))

static char *json_frame(char *p, struct cli_jsonout *j, const emolip_frame *f)
{
    if (!j->have_mask || memcmp(j->mask, f->mask, EMOLIP_NFAPS) != 0) {
        memcpy(j->mask, f->mask, EMOLIP_NFAPS);
        j->have_mask = 1;
        j->ndriven = 0;
        for (int i = 0; i < EMOLIP_NFAPS; i++)
            if (f->mask[i]) {
                j->driven_key[j->ndriven] = j->ndriven ? &j->next_fap[i] : &j->fap[i];
                j->driven[j->ndriven++] = (uint8_t)i;
            }
    }
    p = CLI_PUT_TEXT(p, "{\"index\": ");
    p = cli_put_int(p, f->index);
    p = CLI_PUT_TEXT(p, ", \"time\": ");
    p = CLI_PUT_JSON_NUMBER(p, f->time, 6);
    p = CLI_PUT_TEXT(p, ", \"phoneme\": ");
    p = cli_put_int(p, f->phoneme);
    p = CLI_PUT_TEXT(p, ", \"lip\": {");
    for (int l = 0; l < EMOLIP_NLIPS; l++) {
        p = json_key_put(p, &j->lip[l]);
        p = CLI_PUT_JSON_NUMBER(p, f->lip[l], 6);
    }
    p = CLI_PUT_TEXT(p, "}, \"fap\": {");
    for (int k = 0; k < j->ndriven; k++) {
        p = json_key_put(p, j->driven_key[k]);
        p = cli_put_int(p, f->fap[j->driven[k]]);
    }
    return CLI_PUT_TEXT(p, "}}");
}

static int json_frames(cli_output *out, const emolip_frame *f, size_t n)
{
    struct cli_jsonout *j = json_state(out);
    for (size_t i = 0; i < n; i++) {
        char *p = cli_buf_room(&j->text, JSON_FRAME_MAX);
        p = out->nframes ? CLI_PUT_TEXT(p, ",\n") : CLI_PUT_TEXT(p, "\n");
        cli_buf_done(&j->text, json_frame(p, j, &f[i]));
        out->nframes++;
    }
    return put_buf(out, out->out, &j->text);
}

/* The longest phoneme but for its strings: its punctuation and keys (1024
 * bytes hold them), a whole number for the index and the change, and a
 * number for the times, every k, rate and qualifier, the blend's matrix and
 * every target point. The strings (symbol, visemes, emotion) take at most
 * 6 bytes each of theirs (json_strings). */
#define JSON_PHONEME_MAX                                                        \
    (1024 + 2 * CLI_INT_MAX +                                                   \
     JSON_NUMBER * (9 + EMOLIP_NLIPS * (1 + EMOLIP_NEMOTIONS + 2 * EMOLIP_MAX_TARGETS)) + \
     JSON_KEYED * (2 * EMOLIP_NLIPS + EMOLIP_NEMOTIONS))

static size_t json_string_room(const char *s) { return 6 * strlen(s) + 4; }

static size_t json_visemes_room(const cli_output *out, const int32_t *v, int n)
{
    size_t room = 2;
    for (int i = 0; i < n; i++)
        room += v[i] < 0 ? 6 : json_string_room(viseme_name(out, v[i]));
    return room;
}

static char *json_visemes(char *p, const cli_output *out, const int32_t *v, int n)
{
    *p++ = '[';
    for (int i = 0; i < n; i++) {
        if (i)
            p = CLI_PUT_TEXT(p, ", ");
        if (v[i] < 0) {
            p = CLI_PUT_TEXT(p, "null");
        } else {
            const char *name = viseme_name(out, v[i]);
            p = cli_put_json_string(p, name, strlen(name));
        }
    }
    *p++ = ']';
    return p;
}

/* What the phoneme was given ("emotion", "intensity", "tension",
 * "articulation": the fields the JSON phoneme input reads back), and
 * inside a transition the blend its targets used. */
static char *json_expression(char *p, const struct cli_jsonout *j,
                             const cli_phoneme_more *more)
{
    if (more->given) {
        const cli_expr *x = more->given;
        p = CLI_PUT_TEXT(p, ", \"emotion\": ");
        p = cli_put_json_string(p, x->emotion, strlen(x->emotion));
        p = CLI_PUT_TEXT(p, ", \"intensity\": ");
        p = CLI_PUT_JSON_NUMBER(p, x->intensity, 4);
        p = CLI_PUT_TEXT(p, ", \"tension\": ");
        p = CLI_PUT_JSON_NUMBER(p, x->tension, 4);
        p = CLI_PUT_TEXT(p, ", \"articulation\": ");
        p = CLI_PUT_JSON_NUMBER(p, x->articulation, 4);
    }
    const emolip_phoneme_settings *u = more->used;
    if (!u || u->weight >= 1.0)
        return p;
    p = CLI_PUT_TEXT(p, ", \"blend\": {\"change\": ");
    p = cli_put_int(p, u->change);
    p = CLI_PUT_TEXT(p, ", \"weight\": ");
    p = CLI_PUT_JSON_NUMBER(p, u->weight, 6);
    p = CLI_PUT_TEXT(p, ", \"emotion\": {");
    int first = 1;
    for (int e = 0; e < EMOLIP_NEMOTIONS; e++) {
        int used = 0;
        for (int l = 0; l < EMOLIP_NLIPS; l++)
            used |= u->emotion[e][l] != 0.0;
        if (!used)
            continue;
        if (!first)
            p = CLI_PUT_TEXT(p, ", ");
        p = json_key_put(p, &j->emotion[e]);
        *p++ = '[';
        for (int l = 0; l < EMOLIP_NLIPS; l++) {
            if (l)
                p = CLI_PUT_TEXT(p, ", ");
            p = CLI_PUT_JSON_NUMBER(p, u->emotion[e][l], 6);
        }
        *p++ = ']';
        first = 0;
    }
    p = CLI_PUT_TEXT(p, "}, \"tension\": ");
    p = CLI_PUT_JSON_NUMBER(p, u->tension, 6);
    p = CLI_PUT_TEXT(p, ", \"articulation\": ");
    p = CLI_PUT_JSON_NUMBER(p, u->articulation, 6);
    return CLI_PUT_TEXT(p, "}");
}

/* A number written where the one before it in a column may be the same
 * (the lips of a viseme often share their target times): the value and
 * where its text is. */
typedef struct json_repeat {
    double x;
    const char *text;
    size_t len;
} json_repeat;

/* x with 6 decimals into p, or the text of the last one again when x is
 * the same (then its text is: equal values have one text, 0 and -0 too,
 * and a NaN is never equal); `again` 0 for the first of a column. */
static CLI_ALWAYS_INLINE char *json_number_again(char *p, json_repeat *r, double x, int again)
{
    if (again && x == r->x && r->len <= 16) {
        memmove(p, r->text, 16); /* in one move, within the room */
    } else {
        char *end = CLI_PUT_JSON_NUMBER(p, x, 6);
        r->x = x;
        r->len = (size_t)(end - p);
    }
    r->text = p;
    return p + r->len;
}

static char *json_phoneme(char *p, const cli_output *out, const struct cli_jsonout *j,
                          const emolip_phoneme_info *pi, const cli_phoneme_more *more)
{
    p = CLI_PUT_TEXT(p, "{\"index\": ");
    p = cli_put_int(p, pi->index);
    p = CLI_PUT_TEXT(p, ", \"symbol\": ");
    p = cli_put_json_string(p, pi->symbol, strlen(pi->symbol));
    p = CLI_PUT_TEXT(p, ", \"start\": ");
    p = CLI_PUT_JSON_NUMBER(p, pi->start, 6);
    p = CLI_PUT_TEXT(p, ", \"duration\": ");
    p = CLI_PUT_JSON_NUMBER(p, pi->duration, 6);
    p = CLI_PUT_TEXT(p, ", \"kind\": \"");
    const char *kind = kind_name(pi->kind), *source = source_name(pi->source);
    p = cli_put_bytes(p, kind, strlen(kind));
    p = CLI_PUT_TEXT(p, "\", \"source\": \"");
    p = cli_put_bytes(p, source, strlen(source));
    p = CLI_PUT_TEXT(p, "\", \"visemes\": ");
    p = json_visemes(p, out, pi->viseme, pi->nvisemes);
    p = pi->stressed ? CLI_PUT_TEXT(p, ", \"stressed\": true")
                     : CLI_PUT_TEXT(p, ", \"stressed\": false");
    if (pi->kind == EMOLIP_KIND_CONSONANT) {
        p = CLI_PUT_TEXT(p, ", \"context\": ");
        p = json_visemes(p, out, pi->context, 2);
        p = CLI_PUT_TEXT(p, ", \"k\": {");
        for (int l = 0; l < EMOLIP_NLIPS; l++) {
            p = json_key_put(p, &j->lip[l]);
            p = CLI_PUT_JSON_NUMBER(p, pi->k[l], 6);
        }
        *p++ = '}';
    }
    p = CLI_PUT_TEXT(p, ", \"rate_factor\": ");
    p = CLI_PUT_JSON_NUMBER(p, pi->rate_factor, 6);
    p = json_expression(p, j, more);
    p = CLI_PUT_TEXT(p, ", \"targets\": {");
    json_repeat time[EMOLIP_MAX_TARGETS], value[EMOLIP_MAX_TARGETS];
    for (int l = 0; l < EMOLIP_NLIPS; l++) {
        p = json_key_put(p, &j->lip[l]);
        *p++ = '[';
        for (int t = 0; t < pi->ntargets && t < EMOLIP_MAX_TARGETS; t++) {
            p = t ? CLI_PUT_TEXT(p, ", [") : CLI_PUT_TEXT(p, "[");
            p = json_number_again(p, &time[t], pi->target_time[l][t], l);
            p = CLI_PUT_TEXT(p, ", ");
            p = json_number_again(p, &value[t], pi->target_value[l][t], l);
            *p++ = ']';
        }
        *p++ = ']';
    }
    return CLI_PUT_TEXT(p, "}}");
}

static int json_phoneme_out(cli_output *out, const emolip_phoneme_info *pi,
                            const cli_phoneme_more *more)
{
    struct cli_jsonout *j = json_state(out);
    size_t room = JSON_PHONEME_MAX + json_string_room(pi->symbol) +
                  json_visemes_room(out, pi->viseme, pi->nvisemes) +
                  (pi->kind == EMOLIP_KIND_CONSONANT ? json_visemes_room(out, pi->context, 2)
                                                     : 0) +
                  (more->given ? json_string_room(more->given->emotion) : 0);
    char *p = cli_buf_room(&j->phonemes, room);
    p = out->nphonemes ? CLI_PUT_TEXT(p, ",\n") : CLI_PUT_TEXT(p, "\n");
    cli_buf_done(&j->phonemes, json_phoneme(p, out, j, pi, more));
    out->nphonemes++;
    return j->phonemes.len < JSON_PHONEMES_PUT ? CLI_EXIT_OK
                                               : put_buf(out, out->tmp, &j->phonemes);
}

/* The phonemes back from the temporary file after the frames, in pieces
 * as large as the stdio buffers, into the JSON buffer: stdio then reads
 * into it and writes from it directly, where copy_file's 64 KiB pieces go
 * through both its buffers (two copies of some 40 MB an hour). */
static int json_copy_phonemes(cli_output *out)
{
    struct cli_jsonout *j = json_state(out);
    int rc = put_buf(out, out->tmp, &j->phonemes);
    if (rc != CLI_EXIT_OK)
        return rc;
    int kernel = cli_append_file(out->tmp, out->out);
    if (kernel == 0)
        return CLI_EXIT_OK;
    if (kernel == -2)
        return write_failed(out);
    if (fflush(out->tmp) != 0 || fseek(out->tmp, 0, SEEK_SET) != 0)
        return cli_error(CLI_EXIT_FAIL, "temporary file: %s", strerror(errno));
    cli_buf *b = &j->text;
    char *piece = cli_buf_room(b, CLI_IO_BUFFER);
    size_t n;
    while (rc == CLI_EXIT_OK && (n = fread(piece, 1, CLI_IO_BUFFER, out->tmp)) > 0)
        rc = put(out, out->out, piece, n);
    if (rc != CLI_EXIT_OK)
        return rc;
    if (ferror(out->tmp))
        return cli_error(CLI_EXIT_FAIL, "temporary file: read error");
    return CLI_EXIT_OK;
}

static int json_close(cli_output *out)
{
    int rc = put(out, out->out, "\n],\n\"phonemes\": [", 17);
    if (rc == CLI_EXIT_OK)
        rc = json_copy_phonemes(out);
    if (rc == CLI_EXIT_OK)
        rc = put(out, out->out, "\n]\n}\n", 5);
    return rc;
}

/* ---- targets ---- */

static const char targets_header[] =
    "index\tsymbol\tviseme\tparam\tpoint\ttime\tvalue\tk\tcontext\n";

/* The viseme a target point belongs to. With two visemes (a diphthong, an
 * affricate) the points of the first come first, as many as the database
 * gives that viseme. */
static int point_viseme(const cli_output *out, const emolip_phoneme_info *pi,
                        int j)
{
    if (pi->nvisemes <= 0)
        return -1;
    if (pi->nvisemes == 1)
        return pi->viseme[0];
    int first = emolip_db_viseme_points(out->e->db, pi->viseme[0]);
    return pi->viseme[j < first ? 0 : 1];
}

static int targets_phoneme(cli_output *out, const emolip_phoneme_info *pi)
{
    cli_buf b = {0};
    char num[CLI_NUMBER_MAX];
    char context[2 * EMOLIP_MAX_SYMBOL + 2] = "";
    if (pi->kind == EMOLIP_KIND_CONSONANT)
        snprintf(context, sizeof context, "%s,%s",
                 viseme_name(out, pi->context[0]),
                 viseme_name(out, pi->context[1]));
    const char *mark = pi->source != EMOLIP_SOURCE_TABLE ? "*" : "";
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        for (int j = 0; j < pi->ntargets && j < EMOLIP_MAX_TARGETS; j++) {
            cli_buf_printf(&b, "%lld\t%s\t%s%s\t%s\t%d\t", (long long)pi->index,
                           pi->symbol, viseme_name(out, point_viseme(out, pi, j)),
                           mark, emolip_lip_name(p), j);
            cli_buf_printf(&b, "%s\t", cli_fixed(num, pi->target_time[p][j], 6));
            cli_buf_printf(&b, "%s\t",
                           cli_fixed(num, pi->target_value[p][j], 6));
            if (isfinite(pi->k[p]))
                cli_buf_puts(&b, cli_fixed(num, pi->k[p], 6));
            cli_buf_printf(&b, "\t%s\n", context);
        }
    out->nphonemes++;
    int rc = put_buf(out, out->out, &b);
    cli_buf_free(&b);
    return rc;
}

/* ---- the sink ---- */

static int sink_frames(void *ctx, const emolip_frame *f, size_t n)
{
    cli_output *out = ctx;
    if (cli_out_is_rig(out->format))
        return cli_rigout_frames(out, f, n);
    switch (out->format) {
    case CLI_OUT_FAP: return fap_frames(out, f, n);
    case CLI_OUT_CSV: return csv_frames(out, f, n);
    case CLI_OUT_JSON: return json_frames(out, f, n);
    default: out->nframes += (int64_t)n; return CLI_EXIT_OK;
    }
}

static int sink_phoneme(void *ctx, const emolip_phoneme_info *pi,
                        const cli_phoneme_more *more)
{
    cli_output *out = ctx;
    return out->format == CLI_OUT_JSON ? json_phoneme_out(out, pi, more)
                                       : targets_phoneme(out, pi);
}

cli_sink cli_output_sink(cli_output *out)
{
    cli_sink s = {sink_frames, NULL, out};
    if (cli_output_wants_info(out))
        s.phoneme = sink_phoneme;
    return s;
}

int cli_output_wants_info(const cli_output *out)
{
    return out->format == CLI_OUT_JSON || out->format == CLI_OUT_TARGETS;
}

int cli_output_flush(cli_output *out)
{
    if (out->out && fflush(out->out) != 0)
        return write_failed(out);
    return CLI_EXIT_OK;
}

/* ---- open and close ---- */

int cli_output_open(cli_output *out, const cli_opts *o, const cli_engine *e)
{
    memset(out, 0, sizeof *out);
    out->expect = -1;
    out->format = cli_output_format(o);
    out->e = e;
    out->o = o;
    fap_name(out->name, sizeof out->name, o);
    if (o->rig && !cli_out_is_rig(out->format) && o->command != CLI_CMD_RENDER)
        return cli_error(CLI_EXIT_USAGE, "--rig: the output format is not written "
                         "through a rig; give a rig format (--format weights-csv, "
                         "weights-json, livelink-csv, rhubarb-tsv, rhubarb-json or "
                         "events-json)");
    if (cli_out_is_rig(out->format)) {
        int rc = cli_rigout_open(out); /* before a file is made */
        if (rc != CLI_EXIT_OK)
            return rc;
    }
    if (out->format == CLI_OUT_FAP || out->format == CLI_OUT_JSON) {
        out->tmp = tmpfile();
        if (!out->tmp)
            return cli_error(CLI_EXIT_FAIL, "cannot create a temporary file: "
                             "%s", strerror(errno));
        /* an hour of .fap text is about 20 MB: written in 4 KiB pieces
         * (stdio's default), the system calls cost more than the text */
        big_buffer(out->tmp, &out->iobuf[1]);
    }
    if (o->output && strcmp(o->output, "-") != 0) {
        out->path = o->output;
        out->out = fopen(out->path, "wb");
        if (out->out)
            big_buffer(out->out, &out->iobuf[0]);
        if (!out->out) {
            int rc = cli_error(CLI_EXIT_FAIL, "%s: %s", out->path,
                               strerror(errno));
            if (out->tmp)
                fclose(out->tmp);
            out->tmp = NULL;
            free(out->iobuf[1]);
            out->iobuf[1] = NULL;
            cli_rigout_close(out, rc);
            return rc;
        }
    } else {
        out->out = stdout;
    }
    return CLI_EXIT_OK;
}

void cli_output_expect(cli_output *out, int64_t frames)
{
    out->expect = frames;
}

int cli_output_begin(cli_output *out, const char *emotion)
{
    out->emotion = emotion;
    if (cli_out_is_rig(out->format))
        return cli_rigout_begin(out);
    switch (out->format) {
    case CLI_OUT_FAP: return fap_begin(out);
    case CLI_OUT_CSV: return csv_begin(out);
    case CLI_OUT_JSON: return json_begin(out);
    case CLI_OUT_TARGETS:
        return put(out, out->out, targets_header, sizeof targets_header - 1);
    default: return CLI_EXIT_OK;
    }
}

int cli_output_close(cli_output *out, int status)
{
    if (!out->out) {
        json_free(out);
        return cli_rigout_close(out, status);
    }
    status = cli_rigout_close(out, status);
    if (status == CLI_EXIT_OK) {
        if (out->format == CLI_OUT_FAP)
            status = fap_close(out);
        else if (out->format == CLI_OUT_JSON)
            status = json_close(out);
    }
    if (out->tmp)
        fclose(out->tmp);
    out->tmp = NULL;
    if (fflush(out->out) != 0 && status == CLI_EXIT_OK)
        status = write_failed(out);
    if (out->path) {
        if (fclose(out->out) != 0 && status == CLI_EXIT_OK)
            status = write_failed(out);
        if (status != CLI_EXIT_OK)
            cli_remove_partial(out->path);
    }
    out->out = NULL;
    free(out->iobuf[0]);
    free(out->iobuf[1]);
    out->iobuf[0] = out->iobuf[1] = NULL;
    json_free(out);
    return status;
}
