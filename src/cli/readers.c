/* readers.c: the phoneme files of the program, read by the library
 * (emolip_phonemes_read, src/readers/): the file's text, its name for
 * messages and extension, --in-format, --tier, --speaker, --utterance and
 * --time-unit go in; phonemes with durations (cli_utt), the warnings and
 * the emotion track (TextGrid tiers, TSV columns and JSON fields, as
 * cli_expr) come out. What is left here is what only the program says:
 * which command takes a file that is not phonemes, and the option that
 * reads a file in the format it looks like. The engine looks an emotion
 * name up when it first needs it, which names the file and line in its
 * message. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include <sys/stat.h>

/* ---- formats: the library's, numbered from 1 (0 is CLI_IN_AUTO) ---- */

int cli_in_format_parse(const char *name)
{
    const char *canon = emolip_phonemes_format_find(name);
    for (size_t k = 0; canon && emolip_phonemes_format_name(k); k++)
        if (strcmp(emolip_phonemes_format_name(k), canon) == 0)
            return (int)k + 1;
    return -1;
}

const char *cli_in_format_name(int format)
{
    const char *name = format > 0 ? emolip_phonemes_format_name((size_t)format - 1) : NULL;
    return name ? name : "auto";
}

/* ---- the utterance ---- */

void cli_utt_free(cli_utt *u)
{
    free(u->phone);
    u->phone = NULL;
    u->n = u->cap = 0;
    free(u->expr);
    u->expr = NULL;
    u->nexpr = u->exprcap = 0;
}

double cli_utt_seconds(const cli_utt *u)
{
    /* summed as doubles: exact below 2^53 ticks, 28 years */
    double t = 0.0;
    for (size_t i = 0; i < u->n; i++)
        t += (double)u->phone[i].ticks;
    return t / (double)CLI_TICKS_PER_SECOND;
}

enum {
    SNIFF_FAP = 100, /* an MPEG-4 .fap animation */
    SNIFF_DATA,      /* an emolip data file: database, table, emotion, rig */
    SNIFF_CURVES,    /* measured curves: time,ULH,... */
    SNIFF_AUDIO,     /* a WAV file */
    SNIFF_BINARY,    /* bytes that are not text */
    SNIFF_EMPTY      /* nothing but blanks */
};

/* Says what a text that is not phonemes (emolip_phonemes_sniff's name) is, and what takes it;
 * CLI_EXIT_USAGE. */
static int not_phonemes(const char *source, const char *what, const char *text, size_t len)
{
    int kind = strcmp(what, "fap") == 0           ? SNIFF_FAP
               : strcmp(what, "emolip-data") == 0 ? SNIFF_DATA
               : strcmp(what, "curves") == 0      ? SNIFF_CURVES
               : strcmp(what, "wav") == 0         ? SNIFF_AUDIO
               : strcmp(what, "binary") == 0      ? SNIFF_BINARY
                                                  : SNIFF_EMPTY;
    switch (kind) {
    case SNIFF_FAP:
        cli_error(CLI_EXIT_USAGE, "%s: an MPEG-4 .fap animation, not phonemes with "
                  "durations", source);
        cli_hint("render draws it (emolip render %s --html page.html); synth and plot read "
                 "phonemes: Festival segments, HTK/MOCHA/TIMIT labels, MBROLA .pho, TextGrid, "
                 "TSV, JSON and the others of --in-format", source);
        break;
    case SNIFF_DATA: {
        char word[32] = "";
        const char *q = strstr(text, "emolip-");
        sscanf(q ? q : text, "%31s", word);
        cli_error(CLI_EXIT_USAGE, "%s: an emolip data file (%s), not phonemes", source, word);
        cli_hint("%s", strcmp(word, "emolip-lang") == 0 ? "give a language table with --lang "
                 "FILE; check one with 'emolip check FILE'"
                 : strcmp(word, "emolip-db") == 0 ? "give a database with --db FILE"
                 : strcmp(word, "emolip-emotion") == 0 ? "give an emotion with --emotion FILE"
                 : strcmp(word, "emolip-rig") == 0 ? "give a rig with --rig FILE"
                                                     : "see 'emolip check FILE'");
        break;
    }
    case SNIFF_CURVES:
        cli_error(CLI_EXIT_USAGE, "%s: measured curves (time and labial parameters), not "
                  "phonemes", source);
        cli_hint("build-db and evaluate take curves with their labels: emolip evaluate %s "
                 "LABELS", source);
        break;
    case SNIFF_AUDIO:
        cli_error(CLI_EXIT_USAGE, "%s: audio (WAV), not phonemes with durations", source);
        cli_hint("say makes phonemes from text with Festival; synth reads phonemes with "
                 "durations (from an aligner: HTK labels, a TextGrid)");
        break;
    case SNIFF_BINARY:
        cli_error(CLI_EXIT_USAGE, "%s: not text", source);
        break;
    default:
        cli_error(CLI_EXIT_USAGE, "%s: empty: no phonemes", source);
        break;
    }
    (void)len;
    return CLI_EXIT_USAGE;
}

/* The library's message: its first line an error, a "hint:" line after it
 * a hint, whose format named for the library ('read it as format "lab"')
 * becomes the option that names it. */
static int report(int status, const char *err)
{
    const char *nl = strchr(err, '\n');
    int code = status == EMOLIP_ERR_NOMEM ? CLI_EXIT_FAIL : CLI_EXIT_USAGE;
    cli_error(code, "%.*s", nl ? (int)(nl - err) : (int)strlen(err), err);
    if (nl && strncmp(nl + 1, "hint: ", 6) == 0) {
        const char *hint = nl + 7;
        const char *as = strstr(hint, "read it as format \"");
        if (as) {
            const char *name = as + 19;
            size_t n = strcspn(name, "\"");
            cli_hint("%.*sread it with --in-format %.*s", (int)(as - hint), hint, (int)n,
                     name);
        } else {
            cli_hint("%s", hint);
        }
    }
    return code;
}

/* The emotion track of phoneme i, as the engine takes it. */
static void track_of(const emolip_phonemes *p, size_t i, const char *source, cli_utt *u,
                     cli_phone *ph)
{
    double intensity = 1.0;
    int line = 0;
    const char *emotion = emolip_phonemes_emotion(p, i, &intensity, &line);
    double tension = emolip_phonemes_level(p, i, EMOLIP_PARAM_TENSION);
    double articulation = emolip_phonemes_level(p, i, EMOLIP_PARAM_ARTICULATION);
    if (!emotion && isnan(tension) && isnan(articulation))
        return;
    cli_expr x;
    cli_expr_clear(&x);
    if (emotion) {
        snprintf(x.emotion, sizeof x.emotion, "%s", emotion);
        x.intensity = intensity;
    }
    x.tension = tension;
    x.articulation = articulation;
    snprintf(x.where, sizeof x.where, "%s:%d", source, line ? line : ph->line);
    ph->expr = cli_utt_expr(u, &x);
}

/* Reads the text with the library's reader into *out (the first half of
 * cli_parse_phonemes; its warnings are said). */
static int read_phonemes(emolip_phonemes **out, const char *source, const char *text,
                         size_t len, int format, const cli_opts *o)
{
    *out = NULL;
    const char *seen = emolip_phonemes_sniff(text, len);
    /* what is not phonemes (bytes that are not text: the library, which
     * names the line of a NUL byte in a file of a known format) */
    if (seen && (strcmp(seen, "fap") == 0 || strcmp(seen, "emolip-data") == 0 ||
                 strcmp(seen, "curves") == 0 || strcmp(seen, "wav") == 0 ||
                 strcmp(seen, "empty") == 0))
        return not_phonemes(source, seen, text, len);
    const char *options[16];
    size_t k = 0;
    options[k++] = "source";
    options[k++] = source;
    if (o && o->tier) {
        options[k++] = "tier";
        options[k++] = o->tier;
    }
    if (o && o->speaker) {
        options[k++] = "speaker";
        options[k++] = o->speaker;
    }
    if (o && o->utterance) {
        options[k++] = "utterance";
        options[k++] = o->utterance;
    }
    if (o && o->time_unit) {
        options[k++] = "time_unit";
        options[k++] = o->time_unit;
    }
    options[k] = NULL;
    emolip_phonemes *p = NULL;
    char err[2048];
    int st = emolip_phonemes_read(&p, text, len,
                                  format == CLI_IN_AUTO ? NULL : cli_in_format_name(format),
                                  options, err, sizeof err);
    if (st != EMOLIP_OK) {
        int code = report(st, err);
        if (!seen && format == CLI_IN_AUTO && strstr(err, "cannot tell the input format"))
            cli_hint("name it with --in-format FORMAT (emolip synth --help lists them)");
        return code;
    }
    for (size_t w = 0; w < emolip_phonemes_warning_count(p); w++)
        cli_warning("%s", emolip_phonemes_warning(p, w, NULL));
    *out = p;
    return CLI_EXIT_OK;
}

/* The second half: the phonemes read become the utterance (and p is
 * freed). */
static void take_phonemes(cli_utt *out, const char *source, emolip_phonemes *p)
{
    size_t n = emolip_phonemes_count(p);
    out->phone = cli_xrealloc(NULL, (n ? n : 1) * sizeof *out->phone);
    out->cap = n ? n : 1;
    for (size_t i = 0; i < n; i++) {
        cli_phone *ph = &out->phone[out->n++];
        cli_copy_text(ph->symbol, sizeof ph->symbol, emolip_phonemes_symbol(p, i));
        ph->ticks = emolip_phonemes_duration_ticks(p, i);
        ph->line = emolip_phonemes_line(p, i);
        ph->expr = -1;
        track_of(p, i, source, out, ph);
    }
    emolip_phonemes_free(p);
}

int cli_parse_phonemes(cli_utt *out, const char *source, const char *text, size_t len,
                       int format, const cli_opts *o)
{
    snprintf(out->source, sizeof out->source, "%s", source);
    emolip_phonemes *p = NULL;
    int rc = read_phonemes(&p, source, text, len, format, o);
    if (rc == CLI_EXIT_OK)
        take_phonemes(out, source, p);
    return rc;
}

int cli_load_phonemes(cli_utt *out, const char *path, int format, const cli_opts *o)
{
    const char *source = cli_display_name(path);
    snprintf(out->source, sizeof out->source, "%s", source);
    cli_buf text = {0};
    emolip_phonemes *p = NULL;
    /* the text, the phonemes read and their copy: about 8 bytes for each of
     * the text's, with the output's buffers (for a large file: a small one's
     * pages are few, and an output as small touches little of its buffers) */
    struct stat st;
    if (strcmp(path, "-") != 0 && stat(path, &st) == 0 && st.st_size >= (128 << 10) &&
        (uintmax_t)st.st_size < SIZE_MAX / 16)
        cli_prefault((size_t)st.st_size * 8 + ((size_t)2 << 20));
    int rc = cli_read_all(path, &text);
    if (rc == CLI_EXIT_OK)
        rc = read_phonemes(&p, source, text.data ? text.data : "", text.len, format, o);
    /* the text goes first: the utterance's copy reuses its memory */
    cli_buf_free(&text);
    if (rc == CLI_EXIT_OK)
        take_phonemes(out, source, p);
    return rc;
}
