/*
 * internal.h: what the stages of the library share. Not installed.
 *
 * Pipeline order of the sources (follow one phoneme from input to frame):
 *   textfile.c       line reader, file loader and error text shared by every
 *                    parser
 *   data_files.c     where the data files are: the shipped data directory,
 *                    the user's search path, named files found along it
 *   settings.c       the settings table: every parameter's name, range,
 *                    default and named values
 *   database.c       the viseme database: parser and accessors
 *   lang_table.c     phoneme-to-viseme tables and the nearest-viseme fallback
 *   emotion.c        7x7 emotion matrices; targets of an emotion
 *   blend.c          settings that change while the agent speaks: the
 *                    blend of old and new in force at a time
 *   coarticulation.c vowel and consonant context rules
 *   speech_rate.c    rate factor from the durations
 *   expressivity.c   tension and articulation qualifiers
 *   curves.c         monotone cubic Hermite curves
 *   fap.c            labial parameters to FAPs, correlation rules
 *   session.c        streaming: push, lookahead, pull
 *   writers.c        .fap and CSV text
 *   retarget.c       rigs: frames to other rigs' controls and mouth cues
 *   status.c         versions, status strings, static names
 * and, around the model, the database's other side and the measurements:
 *   database_write.c the .emodb writer (the parser's inverse)
 *   recordings.c     measured curves and their labels: segments, rest offsets
 *   database_build.c a database from recordings (the model's section 3)
 *   evaluation.c     generated against measured curves (the model's section 6)
 * and before the model, the phoneme files it reads (src/readers/, see
 * src/readers/readers.h): phonemes.c, lines.c, textgrid.c, json.c
 */
#ifndef EMOLIP_INTERNAL_H
#define EMOLIP_INTERNAL_H

#include "emolip.h"

#include <stddef.h>
#include <stdint.h>

#define EMO_NL EMOLIP_NLIPS
#define EMO_NE EMOLIP_NEMOTIONS

/* A small helper of a hot loop that must be inlined, so that the compiler
 * specialises it for its constant arguments. */
#if defined(__GNUC__)
#define EMO_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define EMO_ALWAYS_INLINE inline
#endif

/* A rare path (an error, a growth) kept out of its caller, so that the
 * caller's usual case pays nothing for it. */
#if defined(__GNUC__)
#define EMO_NOINLINE __attribute__((noinline))
#else
#define EMO_NOINLINE
#endif

/* Before a loop over a fixed number of lanes (2 to 4 turns): unrolled, as
 * -O2 leaves such loops rolled. */
#if defined(__clang__)
#define EMO_UNROLL _Pragma("unroll 4")
#elif defined(__GNUC__)
#define EMO_UNROLL _Pragma("GCC unroll 4")
#else
#define EMO_UNROLL
#endif

/* A function formatting like printf: argument fmt is its format, the
 * variable arguments start at first. */
#if defined(__GNUC__)
#define EMO_PRINTF(fmt, first) __attribute__((format(printf, fmt, first)))
#else
#define EMO_PRINTF(fmt, first)
#endif

/* Limits that protect memory; documented in data/FORMAT.md. */
#define EMO_MAX_VISEMES 64
#define EMO_MAX_CONTEXTS 8 /* vowel contexts of the consonants */
#define EMO_MAX_SLOTS 8    /* 2 stress variants or up to 8 contexts */
#define EMO_MAX_POINTS 3
#define EMO_MAX_GROUPS 16
#define EMO_MAX_RATE_POINTS 16
#define EMO_MAX_FAPMAP 64
#define EMO_MAX_NAME 32
#define EMO_MAX_FILE_BYTES (64u * 1024u * 1024u)
#define EMO_MAX_LINE 4096
/* A cluster of consonants longer than this without a vowel or a pause is
 * closed as if a pause followed, so that the lookahead stays bounded. */
#define EMO_MAX_CLUSTER 32

/* ---- articulatory features (shared by databases and language tables) ---- */

typedef enum emo_place {
    EMO_PLACE_NONE = 0,
    EMO_PLACE_BILABIAL,
    EMO_PLACE_LABIODENTAL,
    EMO_PLACE_DENTAL,
    EMO_PLACE_ALVEOLAR,
    EMO_PLACE_POSTALVEOLAR,
    EMO_PLACE_RETROFLEX,
    EMO_PLACE_PALATAL,
    EMO_PLACE_VELAR,
    EMO_PLACE_UVULAR,
    EMO_PLACE_GLOTTAL,
    EMO_PLACE_LABIOVELAR,
    EMO_PLACE_COUNT_
} emo_place;

typedef enum emo_manner {
    EMO_MANNER_NONE = 0,
    EMO_MANNER_STOP,
    EMO_MANNER_NASAL,
    EMO_MANNER_FRICATIVE,
    EMO_MANNER_AFFRICATE,
    EMO_MANNER_APPROXIMANT,
    EMO_MANNER_LATERAL,
    EMO_MANNER_TRILL,
    EMO_MANNER_TAP,
    EMO_MANNER_COUNT_
} emo_manner;

/* Features of a vowel or consonant. Vowels use height, back, round, nasal;
 * consonants use place, manner, voice and round (lip rounding, as in w and
 * the postalveolars). A field a file leaves out is -1 ("not given"). */
typedef struct emo_features {
    int kind;      /* emolip_kind */
    double height; /* vowels: 0 close .. 1 open */
    double back;   /* vowels: 0 front .. 1 back */
    int round;     /* 0 or 1 */
    int nasal;     /* vowels: 0 or 1 */
    int place;     /* emo_place */
    int manner;    /* emo_manner */
    int voice;     /* 0 or 1 */
} emo_features;

/* Feature names as they appear in files; both parsers use these. */
int emo_place_parse(const char *s);   /* -1 if unknown */
int emo_manner_parse(const char *s);  /* -1 if unknown */
/* Vowel height and backness accept names (close, near-close, close-mid,
 * mid, open-mid, near-open, open; front, near-front, central, near-back,
 * back) or a number in [0, 1]. Return 0 on success, -1 if unknown. */
int emo_height_parse(const char *s, double *out);
int emo_back_parse(const char *s, double *out);
/* Distance between two feature sets of the same kind; documented in
 * lang_tables/FORMAT.md. Lip-visible features weigh most. */
double emo_feature_distance(const emo_features *a, const emo_features *b);

/* ---- the database ---- */

typedef struct emo_point {
    double time;  /* fraction of the phoneme's duration, 0..1 */
    double value; /* mm */
} emo_point;

typedef struct emo_viseme {
    char name[EMO_MAX_NAME];
    int kind;          /* EMOLIP_KIND_VOWEL or EMOLIP_KIND_CONSONANT */
    emo_features feat;
    int rank;          /* vowels: influence rank (u 5 > o 4 > i 3 > e 2 > a 1) */
    unsigned charmask; /* vowels: bit p set if parameter p characterises it */
    int context;       /* vowels: context number, or -1 */
    int npoints;       /* 3 for vowels, 1 for consonants */
    int nslots;        /* 2 for vowels (0 unstressed, 1 stressed), ncontexts
                          for consonants */
} emo_viseme;

/* A consonant group of the rules "consonants over vowels" and "consonants
 * over consonants": members pull the given parameters of an adjacent vowel's
 * near target point (weight w_vowel) or of an adjacent consonant in the same
 * cluster (weight w_cons) toward their own value. */
typedef struct emo_group {
    uint64_t members;  /* bit v set for viseme v */
    unsigned params;   /* bit p for parameter p */
    double w_vowel;
    double w_cons;
    char name[EMO_MAX_NAME]; /* as in the file, for the writer */
} emo_group;

typedef struct emo_fapmap {
    int fap;      /* 1..68 */
    int lip;      /* source labial parameter */
    double coef;  /* FAP value = coef * lip_mm / (FAPU_mm / 1024) */
    int unit;     /* 0 MNS, 1 MW, 2 ENS */
} emo_fapmap;

/* Every constant of the rules, as data. Field meanings: data/FORMAT.md. */
typedef struct emo_rules {
    /* coarticulation */
    double steepness[4];   /* b for a rank difference of 1, 2, 3, >= 4 */
    int ngroups;
    emo_group group[EMO_MAX_GROUPS];
    /* speech rate: piecewise-linear factor of the duration ratio
     * (actual / reference), clamped at both ends; rate_floor bounds it. */
    int nrate;
    double rate_x[EMO_MAX_RATE_POINTS];
    double rate_y[EMO_MAX_RATE_POINTS];
    double rate_floor;
    /* pauses: rest is reached pause_release seconds after a pause starts
     * and held until pause_prepare before it ends; a shorter pause reaches
     * rest once, at the point dividing it in the ratio release : prepare
     * (format version 1: both are its pause-hold) */
    double pause_release, pause_prepare;
    /* timing: every target comes `lead` seconds before its acoustic time
     * (visible articulation leads the sound); a vowel shorter than
     * vowel_single seconds has its apex only */
    double lead;
    double vowel_single;
    /* inertia: time constant (s) of the pull of each target toward the
     * line joining its neighbours (0: none) */
    double inertia;
    /* 1: the two vowels of a diphthong make one opening gesture */
    double diphthong_glide;
    /* correlation rules (section 8 of the model) */
    double compress_outer;   /* rule 1: outer lips move by this x overlap */
    double compress_inner;   /* rule 1: inner lips move back by this x overlap */
    double compress_slow;    /* rule 1: extra gain per unit of slowness */
    double stretch_thin;     /* rule 2: outer lips toward inner, x LW (mm/mm) */
    double bilabial_protrusion; /* rule 3: fraction of protrusion removed at
                                   full closure */
    double closure_ref;      /* rule 3: overlap (mm) counted as full closure */
    double nose_lower;       /* rule 4: nose tip lowered, x UP (mm/mm) */
    double nostril_spread;   /* rule 5: nostril spread, x LW (mm/mm) */
    /* tension (-1 light .. 1 strong) */
    double tension_thin;     /* outer lips toward inner at strong tension,
                                x lip opening (mm/mm) */
    double tension_smooth;   /* weight of the pull toward neighbours */
    double tension_light;    /* light tension acts with this fraction */
    /* articulation (-1 hypo .. 1 hyper) */
    double artic_hypo;       /* targets scaled by 1 - artic_hypo at hypo */
    double artic_hyper;      /* targets scaled by 1 + artic_hyper at hyper */
    double artic_hyper_open; /* extra gain of ULH, LLH, JAW at hyper */
    /* FAP mapping and face */
    int nfapmap;
    emo_fapmap fapmap[EMO_MAX_FAPMAP];
    double fapu[3];          /* default MNS0, MW0, ENS0 in mm */
} emo_rules;

struct emolip_db {
    int format_version;
    char name[EMO_MAX_NAME * 2];
    char *provenance;          /* NUL-terminated, owned */
    int nvisemes;
    emo_viseme vis[EMO_MAX_VISEMES];
    int ncontexts;
    int context_viseme[EMO_MAX_CONTEXTS];
    int has_emotion[EMO_NE];
    /* targets: EMO_NE x nvisemes x EMO_MAX_SLOTS x EMO_NL x EMO_MAX_POINTS */
    emo_point *pts;
    /* reference durations (s): EMO_NE x nvisemes x EMO_MAX_SLOTS */
    double *dur;
    emo_rules rules;
};

static inline emo_point *emo_db_point(const emolip_db *db, int e, int v,
                                      int slot, int p, int i)
{
    size_t k = ((((size_t)e * (size_t)db->nvisemes + (size_t)v) * EMO_MAX_SLOTS +
                 (size_t)slot) * EMO_NL + (size_t)p) * EMO_MAX_POINTS + (size_t)i;
    return &db->pts[k];
}

static inline double *emo_db_dur(const emolip_db *db, int e, int v, int slot)
{
    return &db->dur[((size_t)e * (size_t)db->nvisemes + (size_t)v) * EMO_MAX_SLOTS +
                    (size_t)slot];
}

/* ---- language tables ---- */

typedef struct emo_entry {
    char symbol[EMOLIP_MAX_SYMBOL];
    int kind;                        /* emolip_kind */
    int nvisemes;                    /* 0 pause, 1, 2 */
    char viseme[2][EMO_MAX_NAME];    /* database viseme names */
    double split;                    /* fraction of the duration to the first */
    int stress;                      /* 1, 0, or -1 not given */
    emo_features feat[2];            /* features of each part */
} emo_entry;

struct emolip_lang {
    char name[EMO_MAX_NAME];
    char phoneset[128];
    int nentries;
    emo_entry *entries;              /* sorted by symbol for bsearch */
    int *file_order;                 /* index into entries, in file order */
    int default_entry;               /* entry used for unknown symbols */
    int fold_case;                   /* match symbols case-insensitively */
    int strip_stress;                /* drop trailing stress digits 0-2 */
    int marks;                       /* EMO_MARKS_*: the rule for marks */
    int pause_entry;                 /* the first pause in file order, or -1 */
};

/* The rules a table's 'marks' line names (lang_tables/FORMAT.md). */
enum { EMO_MARKS_NONE = 0, EMO_MARKS_IPA = 1, EMO_MARKS_XSAMPA = 2 };

/* ---- emotions ---- */

struct emolip_emotion {
    char name[EMO_MAX_NAME * 2];
    double m[EMO_NE][EMO_NL];
};

/* Validates a matrix; on failure writes the message (naming the column)
 * into err and returns EMOLIP_ERR_RANGE. */
int emo_matrix_check(const double m[EMO_NE][EMO_NL], char *err, size_t errcap);

/* ---- text files and errors (textfile.c) ---- */

/* Formats into a caller buffer, always NUL-terminated when errcap > 0;
 * err may be NULL. Returns status, so "return emo_err(...)" reads well. */
int emo_err(char *err, size_t errcap, int status, const char *fmt, ...)
    EMO_PRINTF(4, 5);

/* The checks every _load_mem makes first (the caller has set *out to NULL):
 * clears err, refuses a missing output pointer, NULL data with len > 0 and
 * len over the file limit. */
int emo_load_check(int have_out, const char *data, size_t len,
                   const char *source, char *err, size_t errcap);

/* Reads a whole file (at most EMO_MAX_FILE_BYTES) into a new NUL-terminated
 * buffer; *len excludes the NUL. */
int emo_read_file(const char *path, char **data, size_t *len, char *err,
                  size_t errcap);
/* What every emolip_*_load(out, path, err, errcap) does: clears err and the
 * output (out may be NULL: ERR_ARG), reads the file and hands its text to
 * the matching _load_mem, named by path in messages. load_mem is called as
 * load_mem(out, data, len, path, err, errcap). */
typedef int (*emo_load_mem_fn)(void *out, const char *data, size_t len,
                               const char *source, char *err, size_t errcap);
int emo_load_file(void *out, int have_out, const char *path, emo_load_mem_fn load_mem,
                  char *err, size_t errcap);

/* A line reader over a text buffer: handles LF, CRLF and CR, a UTF-8 BOM,
 * '#' comments and blank lines, splits on blanks. A token that is a plain
 * decimal is read as one as the line is split (emo_lines_number), so that
 * the bytes of a number are read once. */
#define EMO_MAX_TOKENS 64
typedef struct emo_lines {
    const char *data;
    size_t len, pos;
    const char *source;   /* for messages */
    int line;             /* current line number, from 1 */
    char buf[EMO_MAX_LINE + 1];
    int ntok;
    char *tok[EMO_MAX_TOKENS];
    uint64_t plain;             /* bit i: tok[i] is a plain decimal, of value num[i] */
    double num[EMO_MAX_TOKENS];
} emo_lines;

void emo_lines_init(emo_lines *r, const char *data, size_t len,
                    const char *source);
/* Advances to the next line with at least one token. Returns 1 with tok and
 * ntok set, 0 at the end, or a negative status (line too long, NUL byte,
 * too many tokens, invalid UTF-8) with the message in err. */
int emo_lines_next(emo_lines *r, char *err, size_t errcap);
/* Parses a finite double; 0 on success, -1 otherwise. */
int emo_parse_double(const char *s, double *out);
/* emo_parse_double(r->tok[i], out), for a token of the current line. */
static inline int emo_lines_number(const emo_lines *r, int i, double *out)
{
    if (r->plain & (uint64_t)1 << i) {
        *out = r->num[i];
        return 0;
    }
    return emo_parse_double(r->tok[i], out);
}
/* The loaders' error: "source:line: message" for the reader's current line
 * (line 1 before the first) into err, and status returned. */
int emo_fail(const emo_lines *r, char *err, size_t errcap, int status,
             const char *fmt, ...) EMO_PRINTF(5, 6);
/* The usual case of emo_parse_double, read from a text that need not end
 * in a NUL: the plain decimal at the start of s[0..n) (an optional sign,
 * digits and at most one '.', 1 to 15 digits in all). Returns the bytes it
 * takes, with *out the value emo_parse_double gives those bytes alone, or
 * 0 (and *out untouched) when s does not start with one. Whatever follows
 * is the caller's to judge: "1.5x" takes 3 bytes, and emo_parse_double
 * refuses it. */
size_t emo_plain_decimal(const char *s, size_t n, double *out);
int emo_parse_int(const char *s, long *out);
/* Copies at most cap-1 bytes and NUL-terminates. */
void emo_strlcpy(char *dst, const char *src, size_t cap);

/* status.c: parameter number of "ULH" ... "LC", or -1. */
int emo_lip_parse(const char *s);

/* ---- model stages ---- */

/* emotion.c: target point i of viseme v, slot, parameter p for the matrix
 * emotion m (sum of rows), times combined with the same weights. */
emo_point emo_emotion_point(const emolip_db *db, const double m[EMO_NE][EMO_NL],
                            int v, int slot, int p, int i);
double emo_emotion_duration(const emolip_db *db, const double m[EMO_NE][EMO_NL],
                            int v, int slot);
/* emo_emotion_point for a column that is recorded emotion e alone (weight
 * 1, the others 0): the same value, without the sum over the rows. */
static inline emo_point emo_recorded_value(const emo_point *pt)
{
    /* 0.0 + x as the sum over the rows gives it (-0.0 becomes 0.0) */
    emo_point out = {0.0 + pt->time, 0.0 + pt->value};
    if (out.time < 0.0)
        out.time = 0.0;
    if (out.time > 1.0)
        out.time = 1.0;
    return out;
}
static inline emo_point emo_recorded_point(const emolip_db *db, int e, int v,
                                           int slot, int p, int i)
{
    return emo_recorded_value(emo_db_point(db, e, v, slot, p, i));
}

/* emo_emotion_point for one column of weights, w[e] the weight of recorded
 * emotion e on parameter p (a blend of matrices, see blend.c): the same
 * arithmetic as emo_emotion_point on a matrix whose column p is w. */
emo_point emo_column_point(const emolip_db *db, const double w[EMO_NE], int v,
                           int slot, int p, int i);

/* ---- settings that change while the agent speaks (blend.c) ---- */

/* The session settings that may change between pushes. */
typedef struct emo_expr {
    double m[EMO_NE][EMO_NL]; /* the emotion matrix */
    double tension;           /* -1 .. 1 */
    double articulation;      /* -1 .. 1 */
    double rate;              /* 0 (from the durations) or 0.1 .. 10 */
} emo_expr;

/* One change of those settings: they hold for the phonemes pushed from
 * `phoneme` on, and the blend from the settings before them reaches them
 * `transition` seconds after `at`, the start of that phoneme. */
typedef struct emo_change {
    int64_t phoneme;
    double at, transition;
    emo_expr x;
    /* derived from x (the session's derive step) */
    int single[EMO_NL];                 /* the recorded emotion that column p
                                           of x.m is alone, or -1 */
    double gain[EMO_NL];                /* articulation gain of each parameter */
    double ref_dur[EMO_MAX_VISEMES][2]; /* reference durations of a viseme
                                           (slot 0, 1) for x.m; NaN until
                                           first needed */
} emo_change;

/* The changes of an utterance, numbered from 0 (the settings at its start);
 * those no time still to be computed can need are dropped from the front. */
typedef struct emo_changes {
    emo_change *ch;  /* changes base .. base + n - 1 */
    size_t n, cap;
    int64_t base;
} emo_changes;

static inline emo_change *emo_change_at(const emo_changes *c, int64_t i)
{
    return &c->ch[i - c->base];
}

/* The time from which change i is in force alone: the end of its
 * transition; for the first change kept, -1 (before any time). */
static inline double emo_change_settled(const emo_changes *c, int64_t i)
{
    if (i <= c->base)
        return -1.0;
    const emo_change *ch = emo_change_at(c, i);
    return ch->at + ch->transition;
}

/* A blend: the settings in force at one time as weights of the changes
 * they mix, the newest first. At most EMO_MAX_BLEND changes take part: in
 * the rare stream that overlaps more transitions, the oldest taken counts
 * as complete. */
#define EMO_MAX_BLEND 8
typedef struct emo_blend {
    int n;                          /* 1: one change alone (weight 1) */
    const emo_change *ch[EMO_MAX_BLEND];
    double w[EMO_MAX_BLEND];        /* > 0, summing to 1 */
} emo_blend;

/* How far change c has gone at time t: 0 before `at`, rising smoothly
 * (3x^2 - 2x^3 of x = (t - at) / transition) to 1 at the end of its
 * transition; a transition of 0 is a step at `at`. */
double emo_change_weight(const emo_change *c, double t);
/* The blend at time t for a phoneme pushed under change `last`: each
 * change k in turn mixes the blend before it with its own settings by its
 * weight at t, (1 - w_k) x before + w_k x its own, from the newest back to
 * the first whose weight is 1. */
void emo_blend_at(const emo_changes *c, int64_t last, double t, emo_blend *out);
/* The blended weights of column p of the emotion matrix. */
void emo_blend_column(const emo_blend *b, int p, double w[EMO_NE]);
/* The whole blended matrix, and the blended qualifiers. */
void emo_blend_matrix(const emo_blend *b, double m[EMO_NE][EMO_NL]);
double emo_blend_tension(const emo_blend *b);
double emo_blend_articulation(const emo_blend *b);

/* A segment: one viseme of a pushed phoneme (a phoneme with two visemes,
 * a diphthong or an affricate, becomes two segments), or a pause. Target
 * points are kept in time order: for a vowel P2, P1 (the apex), P3, less
 * those the rules vowel-single and diphthong-glide leave out. Times are acoustic: the session moves them by the
 * lead when they go to the tracks. */
typedef struct emo_seg {
    int64_t phoneme;   /* index of the pushed phoneme */
    int part;          /* 0, or 1 for the second viseme of a phoneme */
    int nparts;        /* 1 or 2 */
    int kind;          /* emolip_kind */
    int viseme;        /* database viseme, -1 for a pause */
    int stressed;      /* vowels: slot used (1 stressed, 0 unstressed) */
    int source;        /* emolip_source of the lookup */
    double start, dur; /* seconds */
    double ratio;      /* duration / reference duration (speech rate) */
    double rate;       /* speech-rate factor applied to the targets */
    int npts;          /* points per parameter */
    int apex;          /* vowels: index of the apex P1 among the points */
    int glide;         /* vowels: 1 the first, 2 the second vowel of a
                          diphthong (diphthong-glide keeps one opening
                          gesture: no P3 in the first, no P2 in the second);
                          0 otherwise */
    double t[EMO_NL][EMO_MAX_POINTS]; /* absolute times */
    double v[EMO_NL][EMO_MAX_POINTS]; /* values in mm */
    double k[EMO_NL];  /* consonants: weight of ctx[0]; NaN otherwise */
    int ctx[2];        /* consonants: vowel visemes of the two contexts */
    int64_t pt0;       /* once final: absolute index of its first point in
                          the tracks (the same in every parameter's) */
    int64_t change;    /* the setting change (blend.c) its phoneme was pushed
                          under; from emo_change_settled on it is in force
                          alone, a point before takes the blend at its time */
    char symbol[EMOLIP_MAX_SYMBOL]; /* of the pushed phoneme */
} emo_seg;

/* coarticulation.c */
/* The influence function f(t) = a / (1 + exp(-b t)) + c with f(0) = 0 and
 * f(1) = 1; a depends on b alone, and emo_logistic(b, t) is
 * emo_logistic_of(emo_logistic_a(b), b, t). */
double emo_logistic(double b, double t);
double emo_logistic_a(double b);
double emo_logistic_of(double a, double b, double t);
/* What the rules of a database give every stretch, worked out once by each
 * session (the database itself stays as it was loaded). */
typedef struct emo_coart_plan {
    double influence_a[4];            /* emo_logistic_a of each steepness */
    unsigned groups[EMO_MAX_VISEMES]; /* the groups of each viseme (bit i:
                                         group i) */
    int reference; /* 1: the reference paths alone (emo_session_reference) */
} emo_coart_plan;
void emo_coart_plan_init(emo_coart_plan *plan, const emolip_db *db);
/* Fills the consonant targets of the stretch V1 C[0..n-1] V2 (v1 or v2 NULL
 * at a pause or the utterance boundary) and applies the consonant rules to
 * the near target points of the vowels and to adjacent consonants. With
 * coarticulation off, each consonant takes the mean of its contexts and no
 * rule applies. plan is made for db. */
void emo_coarticulate(const emolip_db *db, const emo_coart_plan *plan,
                      const emo_changes *chg, emo_seg *v1, emo_seg *c, int n,
                      emo_seg *v2, int coarticulation);
/* The raw targets of a vowel segment (its three points per parameter);
 * reference 1 takes the reference path alone (emo_session_reference). */
void emo_vowel_targets(const emolip_db *db, const emo_changes *chg, emo_seg *v,
                       int reference);
/* Both take each segment's emotion from chg: the matrix of the change it
 * was pushed under, or, for a point before that change is in force alone,
 * the blend at the time that matrix gives the point. */

/* session.c: on (1), a session takes the reference paths alone, none of
 * the shortcuts meant to give the same frames faster (the tests compare
 * the two); off (0) by default. */
void emo_session_reference(emolip_session *s, int on);

/* speech_rate.c: the factor for a duration ratio (actual / reference). */
double emo_rate_factor(const emo_rules *r, double ratio);

/* expressivity.c */
/* Gain of parameter p at articulation alpha (-1 hypo .. 1 hyper). */
double emo_articulation_gain(const emo_rules *r, double alpha, int p);
/* Tension tau (-1 light .. 1 strong) applied to a target value given its
 * neighbours' values in the same parameter's sequence. */
double emo_tension_value(const emo_rules *r, double tau, double prev,
                         double cur, double next);
/* Inertia: the value (t1, v1) of a track between (t0, v0) and (t2, v2)
 * takes, pulled toward the line joining them with the weight
 * 1 / (1 + ((t2 - t0) / tau)^2): lips cannot reach a target its
 * neighbours leave too little time for. */
static inline double emo_inertia_value(double tau, double t0, double v0, double t1,
                                       double v1, double t2, double v2)
{
    double h = t2 - t0;
    if (!(h > 0.0))
        return v1;
    double line = v0 + (v2 - v0) * (t1 - t0) / h;
    double x = h / tau;
    return v1 + (line - v1) / (1.0 + x * x);
}
/* The final value of target points x between their neighbours a and b
 * (times t, raw values v), lane by lane (EMO_LANES lanes of each array):
 * emo_inertia_value with the rules' inertia if it is > 0, then
 * emo_tension_value with taux where it is not 0, to the bit. */
void emo_final_value8(const emo_rules *r, const double *ta, const double *va,
                      const double *tx, const double *vx, const double *taux,
                      const double *tb, const double *vb, double *out);
/* Outer-lip thinning (mm) at tension tau for a lip opening lo (mm); inline,
 * as every frame's FAPs call it. */
static inline double emo_tension_thinning(const emo_rules *r, double tau, double lo)
{
    tau = tau < -1.0 ? -1.0 : tau > 1.0 ? 1.0 : tau;
    double t = tau >= 0.0 ? tau : tau * r->tension_light;
    return lo > 0.0 ? t * r->tension_thin * lo : 0.0;
}

/* curves.c: monotone cubic Hermite (Fritsch-Carlson). */
/* Tangent at the middle point of three (x0 < x1 < x2). */
double emo_curve_tangent(double x0, double y0, double x1, double y1, double x2,
                         double y2);
/* The same from the slopes of the two intervals (emo_curve_slope of each),
 * which neighbouring tangents share: emo_curve_tangent is this of those. */
double emo_curve_slope(double x0, double y0, double x1, double y1);
double emo_curve_tangent_of(double x0, double x1, double x2, double d0, double d1);
/* Value at x in [x0, x1] of the Hermite cubic with end tangents m0, m1. */
double emo_curve_eval(double x0, double y0, double m0, double x1, double y1,
                      double m1, double x);

/* The seven labial parameters side by side: arrays of EMO_LANES doubles,
 * lane p parameter p, and one more lane so that lanes.h takes them two by
 * two (it must hold values valid for the operation, such as a copy of lane
 * 0). */
#define EMO_LANES 8
/* emo_curve_slope, emo_curve_tangent_of and emo_curve_eval in every lane,
 * to the bit (x0 < x1 in every lane of emo_curve_eval8). */
void emo_curve_slope8(const double *x0, const double *y0, const double *x1,
                      const double *y1, double *d);
void emo_curve_tangent8(const double *x0, const double *x1, const double *x2,
                        const double *d0, const double *d1, double *m);
void emo_curve_eval8(const double *x0, const double *y0, const double *m0,
                     const double *x1, const double *y1, const double *m1, double x,
                     double *out);
/* The same four lanes at a time (lanes.h), to be called only where
 * emo_lanes_avx() says the processor runs AVX code; they exist where
 * EMO_LANES_AVX is 1. */
void emo_curve_slope8_avx(const double *x0, const double *y0, const double *x1,
                          const double *y1, double *d);
void emo_curve_tangent8_avx(const double *x0, const double *x1, const double *x2,
                            const double *d0, const double *d1, double *m);
void emo_curve_eval8_avx(const double *x0, const double *y0, const double *m0,
                         const double *x1, const double *y1, const double *m1,
                         double x, double *out);
void emo_final_value8_avx(const emo_rules *r, const double *ta, const double *va,
                          const double *tx, const double *vx, const double *taux,
                          const double *tb, const double *vb, double *out);
typedef struct emo_fap_plan emo_fap_plan; /* fap.c, below */
/* The lane functions a session calls: those of emo_lane_ops_best(), AVX
 * where the processor has it, else SSE2 or plain C (the same bits). */
typedef struct emo_lane_ops {
    void (*slope8)(const double *, const double *, const double *, const double *,
                   double *);
    void (*tangent8)(const double *, const double *, const double *, const double *,
                     const double *, double *);
    void (*eval8)(const double *, const double *, const double *, const double *,
                  const double *, const double *, double, double *);
    void (*final_value8)(const emo_rules *, const double *, const double *,
                         const double *, const double *, const double *,
                         const double *, const double *, double *);
    /* emo_fap_compute_planned or its AVX version (fap.c) */
    void (*fap_compute)(const emo_fap_plan *, const emo_rules *, const double *,
                        double, double, int, int32_t *);
} emo_lane_ops;
const emo_lane_ops *emo_lane_ops_best(void);

/* fap.c */
/* The mask of the FAPs a database drives (its mapping and the rules). */
void emo_fap_mask(const emo_rules *r, uint8_t mask[EMOLIP_NFAPS]);
/* FAP values of one frame from its labial parameters (mm): the mapping, then
 * (if correlation) the correlation rules, and the tension thinning. ratio is
 * the duration ratio of the phoneme sounding (rule 1 is stronger when slow).
 * fapu holds MNS0, MW0, ENS0 in mm. */
void emo_fap_compute(const emo_rules *r, const double fapu[3],
                     const double lip[EMO_NL], double ratio, double tau,
                     int correlation, int32_t fap[EMOLIP_NFAPS]);
/* What emo_fap_compute works out from the rules and the face alone, made
 * once per session instead of at every frame.
 *
 * The FAPs a frame moves fall into classes whose values are computed by the
 * same operations on the same operands, so that they are equal to the bit:
 * the same mapping terms in the same order (a term is coef x lip x unit,
 * and many FAPs share one, such as FAPs 8, 9, 55 and 56 of the default
 * database, ULH x -0.8 MNS) and the same role in the correlation rules (the
 * outer lips, upper and lower alike; the inner lips; protrusion under rule
 * 3; the nostrils; the nose). A frame computes each distinct term once,
 * each class once and rounds each class once, then writes the rounded
 * value to every FAP of the class: 16 values instead of 26 for the default
 * database, and 9 products instead of 23. */
enum emo_fap_role {
    EMO_FAP_ROLE_NONE = 0, /* the mapping alone */
    EMO_FAP_ROLE_OUTER,    /* FAPs 51 52 55-58: rules 1, 2 and tension thinning */
    EMO_FAP_ROLE_INNER,    /* FAPs 4 5 8-11: rule 1 moves them back */
    EMO_FAP_ROLE_PROTRUDE, /* FAPs 16 17: rule 3 scales them */
    EMO_FAP_ROLE_NOSTRIL,  /* FAPs 61 62: rule 5 */
    EMO_FAP_ROLE_NOSE,     /* FAP 63: rule 4 */
    EMO_FAP_NROLES
};
#define EMO_FAP_CLASS_LANES (EMOLIP_NFAPS + 4) /* classes, and lanes after */
struct emo_fap_plan {
    double unit[3];             /* FAP units per mm: 1024 / MNS0, MW0, ENS0 */
    int nmoved;                 /* FAPs a frame may move */
    uint8_t moved[EMOLIP_NFAPS]; /* their indices (FAP - 1), ascending */
    /* the distinct mapping terms: coef x lip[lip] x unit, in that order */
    int nterms;
    uint8_t term_lip[EMO_MAX_FAPMAP];
    double term_coef[EMO_MAX_FAPMAP], term_unit[EMO_MAX_FAPMAP];
    /* the classes, in the order of their roles: the classes of role r are
     * role_start[r] .. role_start[r + 1] - 1. Class c is 0 plus its first
     * term, first_coef[c] x in[first_lip[c]] x first_unit[c] (for a class
     * without terms 1 x 0 x 1: in[8] is a 0), then adds the further terms
     * of the pairs (class, term), listed class by class in mapping order;
     * moved FAP j takes the value of class class_of[j]. The arrays of the
     * first terms have three lanes after the last class (lanes.h takes
     * them two or four at a time), each a term 1 x 0 x 1. */
    int nclasses;
    uint8_t role_start[EMO_FAP_NROLES + 1];
    uint8_t first_lip[EMO_FAP_CLASS_LANES];
    double first_coef[EMO_FAP_CLASS_LANES], first_unit[EMO_FAP_CLASS_LANES];
    int npairs;
    uint8_t pair_class[EMO_MAX_FAPMAP], pair_term[EMO_MAX_FAPMAP];
    uint8_t class_of[EMOLIP_NFAPS];
    /* The same writes as runs: FAPs pair_at[k] and pair_at[k] + 1 both
     * take class run_class[k] (one store of 8 bytes), FAP single_at[k]
     * class single_class[k]; together they write every moved FAP once. */
    int npair_runs, nsingle_runs;
    uint8_t pair_at[EMOLIP_NFAPS / 2], run_class[EMOLIP_NFAPS / 2];
    uint8_t single_at[EMOLIP_NFAPS], single_class[EMOLIP_NFAPS];
};
void emo_fap_plan_init(emo_fap_plan *plan, const emo_rules *r,
                       const double fapu[3]);
/* emo_fap_compute with a plan made for the same rules: the same values.
 * emo_fap_compute is the reference: it states the model FAP by FAP and
 * test_stages checks that the two agree to the bit. in[] holds the labial
 * parameters in lanes 0 to 6 (as the curves' lanes leave them), a copy of
 * one of them in lane 7 and 0 in lane 8 (EMO_FAP_IN). */
#define EMO_FAP_IN (EMO_LANES + 1)
void emo_fap_compute_planned(const emo_fap_plan *plan, const emo_rules *r,
                             const double in[EMO_FAP_IN], double ratio, double tau,
                             int correlation, int32_t fap[EMOLIP_NFAPS]);
/* The same four classes at a time, where emo_lanes_avx() says the
 * processor runs AVX code (it exists where EMO_LANES_AVX is 1); a session
 * calls the fap_compute of its emo_lane_ops. */
void emo_fap_compute_planned_avx(const emo_fap_plan *plan, const emo_rules *r,
                                 const double in[EMO_FAP_IN], double ratio, double tau,
                                 int correlation, int32_t fap[EMOLIP_NFAPS]);
/* The values of both before they are rounded (for the test). */
void emo_fap_values(const emo_rules *r, const double fapu[3],
                    const double lip[EMO_NL], double ratio, double tau,
                    int correlation, double f[EMOLIP_NFAPS]);
void emo_fap_values_planned(const emo_fap_plan *plan, const emo_rules *r,
                            const double in[EMO_FAP_IN], double ratio, double tau,
                            int correlation, double f[EMOLIP_NFAPS]);

/* ======================================================================== */
/* The writer, the builder and the evaluation (database_write.c,            */
/* recordings.c, database_build.c, evaluation.c) and what they need from    */
/* the stages above. Kept together here, after everything else.             */
/* ======================================================================== */

/* database.c: the plain-number rule keys of the parser's table, in table
 * order, for the writer. optional keys may be left out of a file; the
 * parser then gives their fields dflt[], and the writer leaves a key out
 * when every field equals its default. */
typedef struct emo_rule_info {
    const char *name;
    int nfields;
    size_t offset[4];  /* of each double field in emo_rules */
    int optional;
    double dflt[4];
    int written;       /* 1: a key of the version the writer writes
                          (EMOLIP_DB_FORMAT_VERSION); 0: of older versions only */
} emo_rule_info;
/* Key k (0, 1, ...) into *out: 0, or -1 past the end of the table. */
int emo_rule_key_info(int k, emo_rule_info *out);

/* features.c: the names the parser reads, for the writer. NULL when the
 * value has no name (a height or backness between the named ones). */
const char *emo_place_name(int place);
const char *emo_manner_name(int manner);
const char *emo_height_name(double height);
const char *emo_back_name(double back);

/* database_write.c: x as the shortest decimal that reads back as x, with at
 * least mindec decimals (0..17), in plain notation when 17 decimals suffice,
 * else in exponent form; "." whatever the C locale; never "-0". buf holds
 * EMO_NUMBER_MAX bytes. Returns buf. */
#define EMO_NUMBER_MAX 40
const char *emo_number(char *buf, double x, int mindec);
/* x with exactly decimals decimals (0..9), "." whatever the locale, never
 * "-0.000"; "nan" for a value that is not finite. For reports. */
const char *emo_fixed(char *buf, double x, int decimals);
/* A text is valid UTF-8 (textfile.c's test). */
int emo_utf8_valid(const char *s, size_t n);

/* recordings.c: a growable text for reports and messages; a failed
 * allocation is remembered (failed) and the text left as it was. */
typedef struct emo_strbuf {
    char *s;      /* NUL-terminated once anything was added */
    size_t len, cap;
    int failed;
} emo_strbuf;
void emo_strbuf_printf(emo_strbuf *t, const char *fmt, ...) EMO_PRINTF(2, 3);
void emo_strbuf_puts(emo_strbuf *t, const char *s);
void emo_strbuf_free(emo_strbuf *t);
/* The text, or "" before anything was added. */
const char *emo_strbuf_str(const emo_strbuf *t);

/* recordings.c: measured curves and labels, as the builder and the
 * evaluation receive them. */

/* A curve number: 0..6 the labial parameters, EMOLIP_CURVE_LO the lip
 * opening ULH + LLH. */
typedef struct emo_rec {
    size_t n;
    double *t;                 /* owned copy of the sample times */
    double *v[EMO_NL];         /* owned copies, minus the rest offset; NULL
                                  for a parameter the caller did not give */
} emo_rec;

/* Checks and copies curves (time strictly increasing in [0,
 * EMOLIP_MAX_UTTERANCE_S], n >= 2, values finite, at least one parameter).
 * On failure writes the reason into err and returns a negative status. */
int emo_rec_init(emo_rec *r, const double *time, size_t n,
                 const double *const lip[EMO_NL], char *err, size_t errcap);
void emo_rec_free(emo_rec *r);
int emo_rec_has(const emo_rec *r, int curve);
double emo_rec_value(const emo_rec *r, int curve, size_t i);
/* Index of the first sample at or after t (n if none). */
size_t emo_rec_find(const emo_rec *r, double t);
/* Linear interpolation at t, held beyond the first and last samples. */
double emo_rec_at(const emo_rec *r, int curve, double t);

/* A labelled segment: one viseme of a label (a label of two visemes makes
 * two), or a pause. */
typedef struct emo_lseg {
    double start, end;
    int kind;        /* emolip_kind */
    int viseme;      /* -1 for a pause */
    int stress;      /* the label's or the table's: 1, 0, or -1 (nothing) */
    int source;      /* emolip_source of the lookup */
    size_t label;    /* index of the label */
} emo_lseg;

typedef struct emo_labels {
    emo_lseg *s;
    size_t n;
    double end;      /* the end of the last label */
} emo_labels;

/* Checks labels laid end to end from time 0 (symbol: "" or a silence
 * spelling the table does not list is a pause) and looks them up. */
int emo_labels_init(emo_labels *out, const emolip_lang *lang,
                    const emolip_db *db, const emolip_phoneme *labels,
                    size_t n, char *err, size_t errcap);
void emo_labels_free(emo_labels *l);
/* "" and the usual silence spellings (sil, sp, pau, #, _ ...). */
int emo_is_silence(const char *symbol);
/* The share of the symbols, silences left out, that the table lists as
 * written, by a stress digit or by its marks rule (lang_table.c);
 * *as_written (may be NULL) the share it lists in their own letter case. */
double emo_lang_known_share(const emolip_lang *lang, const char *const *symbols,
                            size_t n, double *as_written);

/* The rest offset of a recording (see EMOLIP_REST_* in the header). */
typedef struct emo_rest {
    int mode;            /* EMOLIP_REST_* asked for */
    int used;            /* EMOLIP_REST_* found */
    double offset[EMO_NL];
    double from, to;     /* NaN when there is none */
    int64_t label;       /* the pause used, or -1 */
} emo_rest;
int emo_rest_find(emo_rest *out, int mode, double start, double end,
                  const emo_rec *r, const emo_labels *l, char *err,
                  size_t errcap);
/* Subtracts the offset from every sample. */
void emo_rec_shift(emo_rec *r, const double offset[EMO_NL]);

#endif /* EMOLIP_INTERNAL_H */
