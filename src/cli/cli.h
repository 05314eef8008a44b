/* cli.h: what the parts of the emolip program share.
 *
 * The program is a thin layer over the public API of include/emolip.h:
 *   main.c      the one list of the commands, --help, --version
 *   options.c   the command-line options as a table of rows
 *   completion.c the shell completions and the manual, made from those two
 *   util.c      diagnostics (warnings once, --strict), progress line,
 *               buffers, numbers, cli_write_file; numbers.h: the number
 *               writer inlined into the writers' per-frame loops
 *   datadir.c   where the data lives: the library's search (emolip_data_*)
 *   readers.c   phoneme files, read by the library (emolip_phonemes_read,
 *               src/readers/): its warnings and hints as the program says
 *               them, what a text that is not phonemes is, the track
 *   anim.c      animations read back: .fap files, the program's JSON output
 *   batch.c     many inputs, a file each, -j at a time, with a summary
 *   engine.c    a session over the library: push phonemes, pull frames
 *   output.c    .fap, CSV, JSON and targets output
 *   rigout.c    the rig formats: blend-shape weights, Live Link Face CSV,
 *               Rhubarb mouth cues, viseme events (--rig)
 *   synth.c     the synth command
 *   chart.c     the charts of plot and evaluate
 *   plot.c      the plot command: SVG of the labial parameters
 *   info.c      the info and check commands
 *   json.c      the JSON writer, and a small reader (render, the JSON input)
 *   track.c     emotion tracks: the emotion and qualifiers that change
 *               while the agent speaks (file tiers and columns, the
 *               --emotion-track file, say's markup), and their bands
 * and three clusters, one folder each:
 *   frontend/   the phoneme front ends: festival.c (say: text through
 *               Festival), markup.c (say's SSML-style markup of emotion and
 *               qualifiers), listen.c (the listen command: PocketSphinx on
 *               recorded audio, pocketsphinx.c) and espeak.c (say --engine
 *               espeak-ng); their helpers (audio in wav.c, programs in
 *               process.c, saved segments in segments.c, text lines in
 *               textlines.c) are declared in frontend.h
 *   measure/    measured curves: measured.c (CSV and labels for the
 *               library), builddb.c (build-db), evaluate.c (evaluate)
 *   render/     render.c (the render command: the face in SVG, the HTML
 *               player), face.c (the face and its FAPs), player.c (the page)
 */
#ifndef EMOLIP_CLI_H
#define EMOLIP_CLI_H

#include "emolip.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#if defined(__GNUC__)
#define CLI_PRINTF(i, j) __attribute__((format(printf, i, j)))
#else
#define CLI_PRINTF(i, j)
#endif

/* Exit statuses. */
enum {
    CLI_EXIT_OK = 0,
    CLI_EXIT_FAIL = 1,  /* a runtime failure: I/O, memory, Festival */
    CLI_EXIT_USAGE = 2  /* bad usage or bad input */
};

/* ---- diagnostics and small tools (util.c) ---- */

/* "emolip: message" on standard error. Both return their exit status so
 * that "return cli_error(...)" reads well. */
int cli_error(int status, const char *fmt, ...) CLI_PRINTF(2, 3);
/* "emolip: hint: message" (after an error: what the input looks like, and
 * what takes it), unless quiet. */
void cli_hint(const char *fmt, ...) CLI_PRINTF(1, 2);
/* "emolip: warning: message", unless quiet; a text already given is not
 * given again (a second run of plot or render repeats the first's), and
 * every warning is counted, quiet or not. */
void cli_warning(const char *fmt, ...) CLI_PRINTF(1, 2);
/* "emolip: note: message" (what -v reports: a choice the program made),
 * unless quiet; given once, as a warning is, but not counted as one. */
void cli_note(const char *fmt, ...) CLI_PRINTF(1, 2);
/* --strict: a run that gave a warning ends with CLI_EXIT_USAGE
 * (cli_strict_status, which main applies to every command). */
void cli_set_strict(int strict);
long cli_warning_count(void);
int cli_strict_status(int status);
void cli_set_quiet(int quiet);
/* -v: also warn about the table's designed nearest-viseme fallbacks. */
void cli_set_verbose(int verbose);
int cli_verbose(void);
int cli_quiet(void);
/* A one-line progress report on standard error, shown only when it is a
 * terminal, not quiet, and the run has gone on for a while; updated at
 * most a few times a second. cli_progress_end erases it. */
void cli_progress(size_t utterances, double seconds);
void cli_progress_end(void);
/* The same for a free text ("a.wav: 12:00 of 58:30 audio"), with the same
 * rules for when it shows. */
void cli_progress_text(const char *fmt, ...) CLI_PRINTF(1, 2);

/* A growable byte buffer, always NUL-terminated once used. */
typedef struct cli_buf {
    char *data;
    size_t len, cap;
} cli_buf;

int cli_buf_add(cli_buf *b, const void *p, size_t n); /* 0, or -1: no memory */
int cli_buf_puts(cli_buf *b, const char *s);
int cli_buf_printf(cli_buf *b, const char *fmt, ...) CLI_PRINTF(2, 3);
void cli_buf_free(cli_buf *b);

/* Reads a whole file ("-": standard input) into out. Prints the error and
 * returns an exit status on failure. */
int cli_read_all(const char *path, cli_buf *out);
/* Writes len bytes as the whole file path (NULL or "-": standard output),
 * atomically for a regular file: a failed write leaves what was there.
 * Prints the error and returns an exit status. */
int cli_write_file(const char *path, const void *data, size_t len);
/* Removes what a failed run wrote to path, if it is a regular file (an
 * output given as /dev/null stays a device). */
void cli_remove_partial(const char *path);
/* How files are named in messages: "<stdin>" for "-". */
const char *cli_display_name(const char *path);

/* Allocation that reports failure and exits with CLI_EXIT_FAIL. */
void *cli_xrealloc(void *p, size_t size);
/* s into dst[cap], cut to fit: for what is copied once a phoneme, where
 * snprintf would cost more than the rest of the work. */
void cli_copy_text(char *dst, size_t cap, const char *s);

/* x in fixed notation with the given decimals (0..9), independent of the
 * C locale: |x| x 10^decimals (the double product) rounded half away from
 * zero, as round() does, so that a tie such as 0.125 to 2 decimals gives
 * 0.13 where printf's "%.2f" gives 0.12; "-0" is never written (printf
 * writes -0.00 for -0.001). Otherwise printf's digits. buf holds at least
 * CLI_NUMBER_MAX bytes. Non-finite values are written "nan", scaled values
 * of 9e18 or more "1e999" or "-1e999". */
#define CLI_NUMBER_MAX 48
const char *cli_fixed(char *buf, double x, int decimals);

/* Writing into a buffer piece by piece without printf (which costs several
 * times the numbers' own work) and without a check each piece: the writers'
 * per-frame and per-phoneme loops make room once for the longest text an
 * item can take (cli_buf_room: n more bytes and the NUL, or the program
 * ends), write into it with the cli_put_* functions, each returning where
 * the next byte goes, and end the text there (cli_buf_done). */
#define CLI_INT_MAX 21 /* the longest cli_put_int: "-9223372036854775808" */
char *cli_buf_room(cli_buf *b, size_t n);
static inline void cli_buf_done(cli_buf *b, char *end)
{
    b->len = (size_t)(end - b->data);
    *end = '\0';
}
/* cli_fixed's text (at most CLI_NUMBER_MAX - 1 bytes, which it may also
 * use past the end it returns: a zero is copied whole from "0.000000000"),
 * a whole number (at most CLI_INT_MAX - 1), n bytes, a string literal. */
char *cli_put_fixed(char *p, double x, int decimals);
char *cli_put_int(char *p, long long v);
static inline char *cli_put_bytes(char *p, const void *s, size_t n)
{
    memcpy(p, s, n);
    return p + n;
}
#define CLI_PUT_TEXT(p, literal) cli_put_bytes((p), "" literal, sizeof(literal) - 1)
/* Appenders for a few pieces: cli_fixed's text, a whole number, a text.
 * Memory failures end the program (cli_xrealloc). */
void cli_buf_fixed(cli_buf *b, double x, int decimals);
void cli_buf_int(cli_buf *b, long long v);
void cli_buf_text(cli_buf *b, const char *s);

/* SVG writing shared by plot, evaluate and render: text escaped for XML
 * (control characters dropped), and <text> and <line> elements with
 * coordinates of two decimals whatever the locale. */
void cli_xml_text(cli_buf *b, const char *s);
void cli_svg_text(cli_buf *b, double x, double y, const char *cls,
                  const char *anchor, const char *text);
void cli_svg_line(cli_buf *b, const char *cls, double x1, double y1, double x2,
                  double y2);
/* Parses the whole string as a finite number (C locale, "." decimal
 * point); 0 on success, -1 otherwise. */
int cli_parse_number(const char *s, double *out);
int cli_parse_integer(const char *s, long long *out);

/* True if path names an existing regular file or directory. */
int cli_is_file(const char *path);
int cli_is_dir(const char *path);
/* The part of path after its last '/'. */
const char *cli_basename(const char *path);
/* Case-insensitive ASCII comparison, and "does s end with suffix". */
int cli_strcasecmp(const char *a, const char *b);
int cli_has_suffix(const char *s, const char *suffix);

/* ---- JSON (json.c) ---- */

/* A JSON string, escaped ('<', '>' and '&' too, for HTML pages); a number
 * with the given decimals, or null where it has none (JSON has no NaN). */
void cli_json_string(cli_buf *b, const char *s);
void cli_json_number(cli_buf *b, double x, int decimals);
/* The same written at p (cli_buf_room): the string of n bytes takes at most
 * 6 n + 2 bytes, the number at most CLI_NUMBER_MAX - 1. */
char *cli_put_json_string(char *p, const char *s, size_t n);
char *cli_put_json_number(char *p, double x, int decimals);

enum {
    CLI_JSON_NULL,
    CLI_JSON_BOOL,
    CLI_JSON_NUM,
    CLI_JSON_STR,
    CLI_JSON_ARR,
    CLI_JSON_OBJ
};

/* A parsed value: a number (num, also 0/1 for a boolean), a string (str,
 * UTF-8, no NUL), an array or an object (n kids; an object's keys). */
typedef struct cli_json {
    int type;
    double num;
    char *str;
    size_t n, cap;
    struct cli_json *kid;
    char **key;
    int line;     /* where the value starts */
} cli_json;

/* Parses len bytes; prints "emolip: SRC:LINE: JSON: message" and returns
 * CLI_EXIT_USAGE for malformed text. */
int cli_json_parse(cli_json *root, const char *src, const char *text, size_t len);
void cli_json_free(cli_json *v);
/* The value of key in an object, or NULL (also for a non-object). */
const cli_json *cli_json_get(const cli_json *obj, const char *key);
/* 0 with *out if v is a whole number in lo..hi, else -1. */
int cli_json_whole(const cli_json *v, double lo, double hi, long long *out);

/* ---- phoneme lists (readers.c) ---- */

/* Times are resolved to 100 ns, HTK's unit, so that every input format
 * describing the same segmentation gives the same durations bit for bit. */
#define CLI_TICKS_PER_SECOND 10000000LL

typedef struct cli_phone {
    char symbol[EMOLIP_MAX_SYMBOL]; /* "" is a silence the reader added */
    int64_t ticks;                  /* duration in 100 ns */
    int line;                       /* line of the input it came from */
    int expr;                       /* what its part of the emotion track
                                       asks for: an index into the
                                       utterance's expr, -1 for nothing */
} cli_phone;

/* What a part of an utterance asks for (an emotion track, track.c): an
 * emotion, mixed with neutral by its intensity, and the qualifiers. A field
 * not given keeps the run's own (--emotion, --tension, --articulation). */
typedef struct cli_expr {
    char emotion[512];   /* a recorded emotion, an emotion file's name or a
                            path; "": not given */
    double intensity;    /* 0 .. 1: the share of the emotion, the rest
                            neutral; 1 */
    double tension;      /* -1 .. 1, or NAN: not given */
    double articulation; /* -1 .. 1, or NAN: not given */
    char where[160];     /* "FILE:LINE" it came from, for messages */
} cli_expr;

/* One utterance: the phonemes of one input file or one line of text. */
typedef struct cli_utt {
    cli_phone *phone;
    size_t n, cap;
    char source[512]; /* file name for messages */
    cli_expr *expr;   /* the distinct expressions its phonemes refer to */
    size_t nexpr, exprcap;
} cli_utt;

/* The input formats: the library's (emolip_phonemes_format_name), in its
 * order from 1. */
enum cli_in_format {
    CLI_IN_AUTO = 0,
    CLI_IN_SEGS,     /* Festival segments and xlabel: END COLOUR PHONE after '#' */
    CLI_IN_LAB,      /* HTK / MOCHA labels: START END PHONE */
    CLI_IN_TIMIT,    /* TIMIT .phn/.wrd: START END PHONE in samples */
    CLI_IN_MLF,      /* HTK master label files */
    CLI_IN_HTS,      /* HTS full-context labels */
    CLI_IN_PHO,      /* MBROLA: PHONE DURATION_MS [POS PITCH]... */
    CLI_IN_TEXTGRID, /* Praat TextGrid: long, short, chronological, binary */
    CLI_IN_PARTITUR, /* BAS Partitur (MAU tier) */
    CLI_IN_TSV,      /* PHONE<TAB>DURATION_MS */
    CLI_IN_JSON,     /* {"phonemes": [{"symbol", "duration"} ...]} */
    CLI_IN_GENTLE    /* Gentle's alignment JSON */
};

int cli_in_format_parse(const char *name);      /* -1 if unknown */
const char *cli_in_format_name(int format);

struct cli_opts;
/* Parses len bytes of text in format (CLI_IN_AUTO: from the extension of
 * source, else from the contents) into out, which must be empty; o (may
 * be NULL) gives --tier, --speaker, --utterance and --time-unit. The
 * library's warnings are printed; errors as "emolip: SOURCE:LINE:
 * message", with a hint; returns CLI_EXIT_OK or CLI_EXIT_USAGE. */
int cli_parse_phonemes(cli_utt *out, const char *source, const char *text,
                       size_t len, int format, const struct cli_opts *o);
/* filecopy.c: appends the whole of from to to inside the system; 0 done,
 * -1 not possible here (nothing written: copy otherwise), -2 failed after
 * a part was written (errno says why). */
int cli_append_file(FILE *from, FILE *to);

/* memory.c: the allocator kept from giving freed memory back (at start),
 * and the pages an input of some size will need asked for at once. */
void cli_memory_init(void);
void cli_prefault(size_t bytes);

/* Reads a file ("-": standard input) and parses it. */
int cli_load_phonemes(cli_utt *out, const char *path, int format,
                      const struct cli_opts *o);
void cli_utt_free(cli_utt *u);
double cli_utt_seconds(const cli_utt *u);

/* ---- options (options.c) ---- */

enum cli_command {
    CLI_CMD_SAY = 1 << 0,
    CLI_CMD_SYNTH = 1 << 1,
    CLI_CMD_PLOT = 1 << 2,
    CLI_CMD_INFO = 1 << 3,
    CLI_CMD_CHECK = 1 << 4,
    CLI_CMD_RENDER = 1 << 5, /* render.c */
    /* build-db and evaluate (builddb.c, evaluate.c): high bits, clear of
       the commands added after check */
    CLI_CMD_BUILDDB = 1 << 12,
    CLI_CMD_EVALUATE = 1 << 13,
    CLI_CMD_LISTEN = 1 << 16 /* listen.c */
};

/* say --engine */
enum cli_engine_kind {
    CLI_ENGINE_FESTIVAL = 0,
    CLI_ENGINE_ESPEAK = 1
};

/* listen --recognize: what the recogniser looks for without a transcript */
enum cli_recognize {
    CLI_RECOGNIZE_WORDS = 0, /* words, then their dictionary phones aligned */
    CLI_RECOGNIZE_PHONES = 1 /* phones directly */
};

enum cli_out_format {
    CLI_OUT_AUTO = 0, /* from the output file's extension, else fap */
    CLI_OUT_FAP,
    CLI_OUT_CSV,
    CLI_OUT_JSON,
    CLI_OUT_TARGETS,
    /* through a rig (rigout.c) */
    CLI_OUT_WEIGHTS_CSV,  /* time and one column per control */
    CLI_OUT_WEIGHTS_JSON, /* controls and a weight list per frame */
    CLI_OUT_LIVELINK,     /* Unreal Live Link Face CSV (ARKit names) */
    CLI_OUT_RHUBARB_TSV,  /* Rhubarb Lip Sync mouth cues, TSV */
    CLI_OUT_RHUBARB_JSON, /* ... JSON */
    CLI_OUT_EVENTS        /* (time, id) viseme events, JSON */
};

/* What shapes the animation: the part of the options that --compare-with
 * may change for the second run of a plot. */
typedef struct cli_settings {
    char emotion[512];    /* name or file; "": neutral */
    double tension;       /* -1 .. 1 */
    double articulation;  /* -1 .. 1 */
    double rate;          /* 0: from the durations */
    double lead;          /* s; -1: the database's */
    double transition;    /* s of a change of emotion or qualifiers within
                             an utterance; -1: the library's default */
    int coarticulation;   /* 1 on */
    int correlation;      /* 1 on */
    int has_fapu;
    double fapu[3];       /* MNS0, MW0, ENS0 in mm */
} cli_settings;

/* The options of render (checked by render.c once the frames are known). */
typedef struct cli_render_opts {
    const char *frames; /* --frame LIST */
    const char *times;  /* --time LIST */
    const char *html;   /* --html FILE */
    int sheet;          /* --sheet */
    int every, count;   /* --every N, --count N; 0: not given */
    int crop;           /* --crop: 0 default, 1 full, 2 lower */
    int profile;        /* --profile */
    int points;         /* --points */
    const char *export_path; /* --export FILE */
} cli_render_opts;

typedef struct cli_opts {
    int command;            /* enum cli_command */
    const char *db;         /* --db */
    const char *lang;       /* --lang */
    cli_settings set;
    int fps;                /* --fps */
    int fps_given;          /* --fps was on the command line */
    int format;             /* enum cli_out_format */
    const char *rig;        /* --rig NAME|FILE */
    const char *format_rig; /* the rig a --format name implies, or NULL */
    const char *output;     /* -o; NULL or "-": standard output */
    const char *name;       /* --name */
    int in_format;          /* enum cli_in_format */
    const char *tier;       /* --tier */
    const char *speaker;    /* --speaker */
    const char *utterance;  /* --utterance */
    const char *time_unit;  /* --time-unit */
    const char *emotion_track; /* --emotion-track */
    const char *voice;      /* --voice */
    const char *wav;        /* --wav */
    const char *compare_emotion; /* --compare */
    const char *compare_with;    /* --compare-with */
    const char *title;      /* --title */
    const char *base;       /* build-db --base */
    const char *merge;      /* build-db --merge */
    const char *report;     /* build-db --report */
    const char *style;      /* build-db --style */
    const char *rest;       /* build-db, evaluate --rest */
    const char *span;       /* evaluate --span */
    const char *lag;        /* evaluate --lag */
    const char *json;       /* evaluate --json */
    const char *svg;        /* evaluate --svg */
    cli_render_opts render; /* render's own options (render.c) */
    const char *list;       /* synth --list: a file of input files; say
                               --list: a file of lines to say */
    int jobs;               /* -j: files made at a time with -o DIR/ */
    int strict;             /* --strict */
    int engine;             /* say --engine: enum cli_engine_kind */
    const char *segments;   /* say, listen --segments FILE */
    const char *text;       /* listen --text */
    const char *text_file;  /* listen --text-file */
    int recognize;          /* listen --recognize: enum cli_recognize */
    int quiet;              /* -q */
    int verbose;            /* -v */
    int help;               /* -h, --help */
    int nargs;
    char **args;            /* operands, in order */
} cli_opts;

/* Fills o with the defaults and the options of argv[0 .. argc-1] (the
 * arguments after the command name). Returns CLI_EXIT_OK, or prints the
 * error with a hint and returns CLI_EXIT_USAGE. o->args points into argv. */
int cli_parse_options(cli_opts *o, int command, int argc, char **argv);
/* Applies a --compare-with list, "key=value,key=value", to s. Keys are the
 * option names: emotion, tension, articulation, rate, fapu,
 * coarticulation (on|off), correlation (on|off). */
int cli_parse_settings(cli_settings *s, const char *spec);
/* A label for a settings list (for plot legends). */
void cli_describe_settings(const cli_settings *s, char *buf, size_t cap);
/* A value of a library parameter (EMOLIP_PARAM_*, EMOLIP_BUILD_*,
 * EMOLIP_EVAL_*) read by the library's settings table: a level or other
 * name in any case, or a number in range. Prints "OPT: 'ARG' is not ..."
 * with what it takes, and returns CLI_EXIT_USAGE, otherwise. */
int cli_param_parse(int param, const char *opt, const char *arg, double *out);
/* Prints the options of a command, for --help. */
void cli_print_options(FILE *f, int command);

/* The option table as data, for the manual and the shell completions. */
typedef struct cli_option_info {
    const char *name;   /* long name */
    char letter;        /* short name, or 0 */
    const char *arg;    /* the value's name, NULL for a flag */
    unsigned commands;  /* CLI_CMD_* of this row */
    const char *help;
    int data;           /* EMOLIP_DATA_* of a named value, or 0 */
    int param;          /* EMOLIP_PARAM_* of the value, or 0 */
    int is_file;        /* takes a file name */
    const char *choices[32]; /* the words it takes, if a fixed set */
    int nchoices;
} cli_option_info;
int cli_option_count(void);
/* Row i: 0, or -1 past the end. */
int cli_option_at(int i, cli_option_info *out);

/* ---- commands (main.c: the one list of them) ---- */

/* The command's name ("synth") for messages. */
const char *cli_command_name(int command);
/* Command i in order: its id, name, usage and summary; -1 past the end.
 * Hidden commands (completion) are not listed. */
int cli_command_at(int i, int *id, const char **name, const char **usage,
                   const char **summary);
/* The command's help text, before its options. */
const char *cli_command_about(int id);
/* The hidden commands "completion bash|zsh" and "manual" (completion.c):
 * the shell completions and the manual page, made from the command list
 * and the option table. */
int cli_cmd_generate(const char *what, int argc, char **argv);

/* ---- data files (datadir.c) ---- */

/* Resolve the default database, a language table ("it", "EN" or a path),
 * an emotion file ("light-joy" or a path) and a rig: a path is taken as
 * given; a name is found by the library (emolip_data_find: $EMOLIP_PATH,
 * the user's data directory, the shipped data, any letter case). On
 * failure they print the error, with the names known and the directories
 * searched, and return CLI_EXIT_USAGE. */
int cli_find_db(char *path, size_t cap, const char *given);
/* The same for any kind (EMOLIP_DATA_*); who leads the messages ("--lang",
 * "FILE:LINE"), what names the kind ("language table"). */
int cli_find_data(char *path, size_t cap, int kind, const char *given, const char *who,
                  const char *what);
int cli_find_lang(char *path, size_t cap, const char *given);
int cli_find_emotion(char *path, size_t cap, const char *given);
int cli_find_rig(char *path, size_t cap, const char *given); /* "arkit" */
/* cli_find_emotion with its messages led by who ("FILE:LINE") instead of
 * "--emotion". */
int cli_find_emotion_for(char *path, size_t cap, const char *given,
                         const char *who);
/* The shipped data directory in use (emolip_data_dir). */
const char *cli_data_root(void);
/* The directories searched for named data, joined by sep, added to out. */
void cli_data_path(cli_buf *out, const char *sep);
/* The names of every file of a kind (EMOLIP_DATA_*) along the search path,
 * sorted, separated by spaces, added to out. */
void cli_data_names(int kind, cli_buf *out);

/* ---- emotion tracks (track.c) ---- */

/* An expression with nothing given. */
void cli_expr_clear(cli_expr *x);
/* Sets x's emotion from "NAME" or "NAME INTENSITY" (INTENSITY 0 to 1, or
 * a percentage "50%"), and where it came from. Returns 0, or -1 with the
 * reason in err. The name is checked (a recorded emotion, an emotion file
 * in the data directory, or a file) when it is used. */
int cli_expr_set_emotion(cli_expr *x, const char *text, char *err, size_t cap);
/* An intensity: a number from 0 to 1, or a percentage "50%": 0, or -1. */
int cli_share_parse(const char *text, double *out);
/* A tension (light normal strong) or articulation (hypo medium hyper)
 * level, by name in any case (and the library's aliases: medium or
 * neutral tension, normal articulation) or as a number from -1 to 1: 0, or
 * -1. */
int cli_level_parse(const char *text, int articulation, double *out);
/* Checks that x's emotion, if given, names something: 0, or prints
 * "emolip: WHERE: ..." and returns CLI_EXIT_USAGE. */
int cli_expr_check(const cli_expr *x);
/* 1 if a and b ask for the same. */
int cli_expr_same(const cli_expr *a, const cli_expr *b);
/* The index of x among u's expressions (added if new). */
int cli_utt_expr(cli_utt *u, const cli_expr *x);

/* An emotion track over time (--emotion-track FILE, TSV): spans of the
 * run's timeline, in 100 ns from the start of the first input. */
typedef struct cli_span {
    int64_t start, end;
    cli_expr x;
} cli_span;

typedef struct cli_track {
    cli_span *span; /* sorted, not overlapping */
    size_t n;
    char source[512];
} cli_track;

/* Reads "START END EMOTION [INTENSITY]" lines (seconds; '#' comments; an
 * optional header line naming the columns, which may add tension and
 * articulation). Prints the error and returns CLI_EXIT_USAGE on bad input. */
int cli_track_load(cli_track *t, const char *path);
int cli_track_parse(cli_track *t, const char *source, const char *text,
                    size_t len);
void cli_track_free(cli_track *t);
/* The span holding time `ticks`, or NULL. */
const cli_expr *cli_track_at(const cli_track *t, int64_t ticks);

/* The expression in force for a phoneme: the run's settings, then the
 * track's span at the phoneme's middle (mid, in ticks of the run's
 * timeline; track may be NULL), then the phoneme's own (own may be NULL),
 * each field given overriding the one before. The result has every field
 * given (an emotion "" means the run's --emotion, which may be neutral). */
void cli_expr_effective(const cli_settings *base, const cli_track *track,
                        int64_t mid, const cli_expr *own, cli_expr *out);

/* A band of a drawn emotion track: a stretch of time with one expression,
 * its label ("joy", "joy 50%, tension strong") and colour. */
typedef struct cli_band {
    double start, end; /* seconds */
    char label[160];
    char colour[8];    /* "#rrggbb" */
    double opacity;    /* 0.25 .. 1: the intensity */
} cli_band;

/* The bands of utterances played one after another, with the settings of
 * the run and its track (may be NULL): consecutive phonemes asking for the
 * same make one band. *out is NULL and *n 0 when nothing asks for anything
 * (no track at all): then there is nothing to draw. */
void cli_bands(const cli_utt *utts, size_t nutts, const cli_track *track,
               const cli_settings *base, cli_band **out, size_t *n);
/* The label and colour of an expression with every field given. */
void cli_expr_label(const cli_expr *x, char *label, size_t cap);
void cli_expr_colour(const cli_expr *x, char colour[8], double *opacity);

/* ---- say's markup (markup.c) ---- */

#define CLI_MARKUP_DEPTH 32

typedef struct cli_markup_open {
    int kind;      /* the element */
    int line, col; /* where it opened */
    cli_expr x;    /* what it asks for */
} cli_markup_open;

/* The elements open across the lines of an input (each line one
 * utterance). Start it zeroed. */
typedef struct cli_markup {
    cli_markup_open open[CLI_MARKUP_DEPTH];
    int depth;
    int in_comment;
} cli_markup;

/* 1 if text holds a tag ('<' before a letter, '/', '!' or '?'). A line
 * without one, outside every element, is plain text: said as it is. */
int cli_markup_has_tag(const char *text);
/* Takes one line of marked-up text: *plain gets the text to say and
 * (*at)[i] (grown as needed) the index into exprs->expr of what byte i of
 * it asks for, -1 for nothing. Prints "emolip: SOURCE:LINE:COL: markup:
 * ..." and returns CLI_EXIT_USAGE for malformed markup. */
int cli_markup_line(cli_markup *m, const char *source, int line, const char *text,
                    cli_buf *plain, cli_utt *exprs, int **at);
/* At the end of the input: an element still open is an error. */
int cli_markup_end(cli_markup *m, const char *source);

/* ---- the engine (engine.c) ---- */

typedef struct cli_engine {
    emolip_db *db;
    emolip_lang *lang;
    char db_path[1024];
    char lang_path[1024];
    char pause[EMOLIP_MAX_SYMBOL]; /* the table's pause symbol, or "" */
    char family[64]; /* --lang names a language with tables of several phone
                        sets (en: en, en-sampa, en-ipa ...): a run started
                        with cli_run_start_utt chooses among them; "" for a
                        table given by path or without a family */
} cli_engine;

/* Loads the database and the table the options name. */
int cli_engine_open(cli_engine *e, const cli_opts *o);
void cli_engine_close(cli_engine *e);
/* An emotion by recorded name, emotion file name, or path. */
int cli_emotion_open(emolip_emotion **out, const char *spec);

/* What the engine knows of a phoneme besides its emolip_phoneme_info: the
 * expression it was given (every field given) and the blend of settings
 * its targets used. */
typedef struct cli_phoneme_more {
    const cli_expr *given;
    const emolip_phoneme_settings *used;
} cli_phoneme_more;

/* Where a run's results go. Each callback returns CLI_EXIT_OK or an exit
 * status that stops the run. */
typedef struct cli_sink {
    int (*frames)(void *ctx, const emolip_frame *frames, size_t n);
    int (*phoneme)(void *ctx, const emolip_phoneme_info *info,
                   const cli_phoneme_more *more); /* or NULL */
    void *ctx;
} cli_sink;

/* One stream through one session: utterances are pushed one after another
 * and their frames form one timeline. */
typedef struct cli_run {
    emolip_session *s;
    const cli_engine *e;
    emolip_emotion *emotion;
    cli_sink sink;
    emolip_frame *batch;
    size_t batch_cap;
    int64_t unknown;      /* symbols not in the table so far */
    int64_t nearest;      /* lookups answered by the nearest viseme so far */
    cli_buf warned;       /* symbols already warned about, NUL-separated */
    size_t utterances;
    double seconds;
    /* the emotion track */
    cli_settings set;          /* the run's own settings (a copy) */
    const cli_track *track;    /* --emotion-track, or NULL */
    int64_t ticks;             /* the timeline so far */
    cli_expr cur;              /* the expression the session has */
    struct cli_run_emotion {   /* emotions made for expressions */
        char spec[512];
        double intensity;
        emolip_emotion *e;
    } *emo;
    size_t nemo;
    struct cli_run_given {     /* what each pushed phoneme was given, until
                                  its info is handed on */
        int64_t phoneme;
        cli_expr x;
    } *given;
    size_t ngiven, given_head, given_cap;
    int64_t pushed;            /* phonemes pushed */
    /* the table: the engine's, or the one chosen for the input */
    const emolip_lang *lang;
    emolip_lang *own_lang;     /* a chosen table the run loaded, or NULL */
    char pause[EMOLIP_MAX_SYMBOL];
    double known;              /* the share of symbols it knows; -1 if not chosen */
} cli_run;

int cli_run_start(cli_run *r, const cli_engine *e, const cli_settings *set,
                  int fps, cli_sink sink);
/* The same, choosing the table from the symbols of the utterances (the
 * first that has any) when --lang named a language (e->family): the
 * library's emolip_lang_choose; -v reports the choice. */
int cli_run_start_utt(cli_run *r, const cli_engine *e, const cli_settings *set,
                      int fps, cli_sink sink, const cli_utt *utts, size_t nutts);
/* The name of the table a run uses. */
const char *cli_run_lang_name(const cli_run *r);
int cli_run_push(cli_run *r, const cli_utt *u);
/* The --emotion-track of the run (kept; NULL for none), before the first
 * push. */
void cli_run_set_track(cli_run *r, const cli_track *track);
int cli_run_finish(cli_run *r);
void cli_run_free(cli_run *r);
/* Name of the emotion a run uses. */
const char *cli_run_emotion_name(const cli_run *r);

/* ---- output files (output.c) ---- */

typedef struct cli_output {
    int format;          /* enum cli_out_format, resolved */
    const cli_engine *e;
    const cli_opts *o;
    const char *path;    /* NULL for standard output */
    FILE *out;
    FILE *tmp;           /* fap: frames until nframes is known; json:
                            phonemes until the frames are written */
    char *iobuf[2];      /* the stdio buffers of out and tmp */
    int64_t expect;      /* fap: the frames expected (cli_output_expect), or
                            -1; with a regular output file, the header is
                            written first and the frames go straight to it */
    int direct;          /* fap: frames written to out, not tmp */
    size_t head_len;     /* fap, direct: the length of the header written */
    char name[256];      /* .fap name token */
    int64_t nframes;
    int64_t nphonemes;
    const char *emotion; /* for the JSON header */
    const char *language; /* the table's name for the JSON header, when a run
                             chose another than the engine's (or NULL) */
    struct cli_rigout *rig; /* the rig formats' state (rigout.c) */
    struct cli_jsonout *json; /* the JSON format's keys and buffer (output.c) */
} cli_output;

int cli_output_format(const cli_opts *o); /* --format, else from -o */
int cli_output_open(cli_output *out, const cli_opts *o, const cli_engine *e);
/* The number of frames the run will make, when it is known before the
 * first (synth of one file: ceil(T x fps) + 1): a .fap file then gets its
 * header first and its frames without the temporary file. A wrong guess
 * costs a rewrite at the end, never a wrong file. Before cli_output_begin. */
void cli_output_expect(cli_output *out, int64_t frames);
/* Writes what must come before the frames (JSON header). */
int cli_output_begin(cli_output *out, const char *emotion);
cli_sink cli_output_sink(cli_output *out);
/* Completes the file when status is CLI_EXIT_OK; otherwise discards it
 * (a partial file is removed). Returns the final status. */
int cli_output_close(cli_output *out, int status);
/* True for the formats that need each phoneme's details (json, targets). */
int cli_output_wants_info(const cli_output *out);
/* Pushes what has been written so far to the reader (a pipe to a player
 * sees each utterance as soon as it is animated). */
int cli_output_flush(cli_output *out);

/* Writes n bytes to f (out->out or a temporary file), reporting a write
 * error. */
int cli_output_put(cli_output *out, FILE *f, const char *s, size_t n);

/* ---- many inputs, one output file each (batch.c) ---- */

/* True when -o names a directory: "DIR/", or one that exists. */
int cli_output_is_dir(const cli_opts *o);
/* Makes the directory (one level) unless it exists. */
int cli_output_make_dir(const char *dir);
/* The file extension of the output format: ".fap", ".csv" ... */
const char *cli_output_extension(const cli_opts *o);

/* A batch of items, each making one file: start (may be NULL) runs once
 * per process before its items (loading the data, starting Festival), item
 * makes item i, end (may be NULL) frees what start made. label[i] names
 * item i in messages and the summary ("a.lab", "<stdin>:3"). */
typedef struct cli_batch {
    size_t n;
    const char *const *label;
    const char *what;   /* "files", "lines": for the summary */
    int jobs;           /* -j */
    int strict;         /* --strict: an item that warns fails */
    int (*start)(void *ctx);
    int (*item)(void *ctx, size_t i);
    void (*end)(void *ctx);
    void *ctx;
} cli_batch;

/* Runs the items, jobs at a time, their messages in input order, and
 * ends with "emolip: N files into DIR: N written, N failed: ..." (unless
 * quiet). The worst status of the items. */
int cli_batch_run(const cli_batch *b, const char *dir);

/* ---- rigs (rigout.c) ---- */

/* True for the formats written through a rig. */
int cli_out_is_rig(int format);
/* A rig by name (rigs/NAME.rig along the data search path) or file,
 * loaded; errors printed. */
int cli_rig_open(emolip_rig **out, const char *spec, const char *option);
/* The rig formats' part of cli_output (output.c calls them for a format
 * cli_out_is_rig says yes to). */
int cli_rigout_open(cli_output *out);
int cli_rigout_begin(cli_output *out);
int cli_rigout_frames(cli_output *out, const emolip_frame *f, size_t n);
/* Completes the file when status is CLI_EXIT_OK; frees the state. */
int cli_rigout_close(cli_output *out, int status);

/* ---- commands ---- */

int cli_cmd_synth(const cli_opts *o);
int cli_cmd_say(const cli_opts *o);
int cli_cmd_plot(const cli_opts *o);
int cli_cmd_info(const cli_opts *o);
int cli_cmd_check(const cli_opts *o);
int cli_cmd_build_db(const cli_opts *o);  /* builddb.c */
int cli_cmd_evaluate(const cli_opts *o);  /* evaluate.c */
int cli_cmd_render(const cli_opts *o);    /* render.c */
int cli_cmd_listen(const cli_opts *o);    /* listen.c */

#endif /* EMOLIP_CLI_H */
