/* measured.h: what build-db and evaluate share (measured.c): measured
 * curves read from CSV, the labelled phonemes as database visemes, and the
 * rest offset of a recording. */
#ifndef EMOLIP_CLI_MEASURED_H
#define EMOLIP_CLI_MEASURED_H

#include "cli.h"

/* ---- measured curves ---- */

/* A CSV file: a header line "time,P,P,..." naming the time column and any
 * of the seven labial parameters (any order, any letter case, each once),
 * then one row per sample: the time in seconds, strictly increasing, and
 * the values in mm. Lines starting with '#' and blank lines are skipped. */
typedef struct cli_curves {
    char source[512];
    size_t n;
    double *t;
    double *v[EMOLIP_NLIPS]; /* NULL for a parameter the file lacks */
} cli_curves;

/* Reads and checks a file ("-": standard input). Errors are printed as
 * "emolip: FILE:LINE: message"; returns CLI_EXIT_OK or CLI_EXIT_USAGE. */
int cli_curves_load(cli_curves *c, const char *path);
int cli_curves_parse(cli_curves *c, const char *source, const char *text,
                     size_t len);
void cli_curves_free(cli_curves *c);
/* The lip opening ULH + LLH is available. */
int cli_curves_has_lo(const cli_curves *c);
/* Value of parameter p (or CLI_LO) at time t, interpolated linearly
 * between samples and held beyond the first and last. */
#define CLI_LO EMOLIP_NLIPS
double cli_curves_value(const cli_curves *c, int p, size_t i);
double cli_curves_at(const cli_curves *c, int p, double t);
/* Index of the first sample at or after t (n if none). */
size_t cli_curves_find(const cli_curves *c, double t);
/* Subtracts offset[p] from every sample of every present parameter. */
void cli_curves_shift(cli_curves *c, const double offset[EMOLIP_NLIPS]);

/* ---- the labels as visemes ---- */

typedef struct cli_seg {
    double start, end;   /* seconds */
    int kind;            /* emolip_kind */
    int viseme;          /* database viseme, -1 for a pause */
    int stress;          /* as the table says: 1, 0, or -1 (nothing) */
    int source;          /* emolip_source of the lookup */
    int line;            /* line of the label file */
    char symbol[EMOLIP_MAX_SYMBOL];
} cli_seg;

typedef struct cli_segs {
    cli_seg *s;
    size_t n, cap;
} cli_segs;

/* Looks every phoneme of u up in lang for db and lays the visemes out in
 * time: a phoneme of two visemes becomes two segments split as the table
 * says; a silence (an empty label, or a silence spelling the table does not
 * list: sil, sp, pau, #, _ ...) is a pause. Zero-length phonemes are left
 * out. Returns CLI_EXIT_OK or an exit status after printing the error. */
int cli_segments(cli_segs *out, const cli_utt *u, const emolip_lang *lang,
                 const emolip_db *db);
void cli_segs_free(cli_segs *s);

/* ---- rest offsets ---- */

enum cli_rest_mode {
    CLI_REST_NONE = 0, /* the curves are displacements from rest */
    CLI_REST_AUTO,     /* pause if one is labelled, else most closed lips */
    CLI_REST_PAUSE,    /* the labelled pause with the smallest lip opening */
    CLI_REST_INTERVAL  /* the mean over START,END */
};

typedef struct cli_rest {
    int mode;
    double start, end; /* CLI_REST_INTERVAL */
} cli_rest;

/* Parses none|auto|pause|START,END; prints the error and returns
 * CLI_EXIT_USAGE for anything else. spec NULL gives dflt. */
int cli_rest_parse(cli_rest *r, const char *spec, int dflt);

/* The measured rest of a recording, per parameter (0 for parameters the
 * file lacks):
 *   none      0
 *   START,END the mean of each parameter over the samples in [START, END]
 *   pause     over the middle half of a labelled pause (from a quarter of
 *             its duration after its start to a quarter before its end),
 *             the mean of each parameter; of the pauses holding samples,
 *             the one with the smallest mean lip opening (the model's rest
 *             is "lips lightly closed"), else the first
 *   auto      pause when a labelled pause holds samples, else every
 *             parameter's value at the sample of smallest lip opening
 *             (lips most closed), else none
 * how (cap bytes) describes what was used; *from, *to the interval (NaN
 * when there is none). Returns CLI_EXIT_OK or CLI_EXIT_USAGE (printed). */
int cli_rest_offsets(const cli_rest *r, const cli_curves *c,
                     const cli_segs *segs, double offset[EMOLIP_NLIPS],
                     char *how, size_t cap, double *from, double *to);

#endif /* EMOLIP_CLI_MEASURED_H */
