/* emotion.c: emotions as 7x7 matrices (the model's section 3). Rows are the
 * recorded emotions, columns the labial parameters; the target of a new
 * emotion is, parameter by parameter, the sum of the recorded targets
 * weighted by the parameter's column. This file makes emotions (recorded
 * ones, caller matrices, .emo files of data/FORMAT.md) and computes their
 * targets and durations from a database.
 */
#include "internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* How far a column sum may be from 1. */
#define SUM_TOLERANCE 1e-6

/* The largest weight, in magnitude. A weight outside 0..1 extrapolates;
 * one of 1e15 turned targets of a few mm into 1e15 mm (frames the CSV
 * writer refuses), and one near 1e308 into infinities whose difference,
 * NaN, spread to every later frame of the utterance (found by
 * fuzz_emotion). Within +-10 every stage stays finite and every frame
 * writable. */
#define MAX_WEIGHT 10.0

/* The name of a matrix given without one. */
#define DEFAULT_NAME "custom"

/* Bytes of an emotion's name, with its NUL. */
#define NAME_CAP sizeof(((emolip_emotion *)0)->name)

/* ---- matrices ---- */

int emo_matrix_check(const double m[EMO_NE][EMO_NL], char *err, size_t errcap)
{
    for (int e = 0; e < EMO_NE; e++)
        for (int p = 0; p < EMO_NL; p++)
            if (!isfinite(m[e][p]))
                return emo_err(err, errcap, EMOLIP_ERR_RANGE,
                               "row %s, column %s: %g is not a finite number",
                               emolip_emotion_id_name(e), emolip_lip_name(p),
                               m[e][p]);
            else if (fabs(m[e][p]) > MAX_WEIGHT)
                return emo_err(err, errcap, EMOLIP_ERR_RANGE,
                               "row %s, column %s: weight %g is outside -%g..%g",
                               emolip_emotion_id_name(e), emolip_lip_name(p),
                               m[e][p], MAX_WEIGHT, MAX_WEIGHT);
    for (int p = 0; p < EMO_NL; p++) {
        double sum = 0.0;
        for (int e = 0; e < EMO_NE; e++)
            sum += m[e][p];
        /* %.10g: enough digits that a sum just outside the tolerance does not
         * print as "1", few enough that 0.2 + 0.7 prints as 0.9 */
        if (!(fabs(sum - 1.0) <= SUM_TOLERANCE))
            return emo_err(err, errcap, EMOLIP_ERR_RANGE,
                           "column %s sums to %.10g, not 1", emolip_lip_name(p), sum);
    }
    return EMOLIP_OK;
}

/* A new emotion named name (which must fit) holding matrix m. */
static emolip_emotion *emotion_new(const char *name, const double m[EMO_NE][EMO_NL])
{
    emolip_emotion *emo = malloc(sizeof *emo);
    if (!emo)
        return NULL;
    emo_strlcpy(emo->name, name, sizeof emo->name);
    memcpy(emo->m, m, sizeof emo->m);
    return emo;
}

int emolip_emotion_recorded(emolip_emotion **out, int emotion)
{
    if (!out)
        return EMOLIP_ERR_ARG;
    *out = NULL;
    if (emotion < 0 || emotion >= EMO_NE)
        return EMOLIP_ERR_RANGE;
    double m[EMO_NE][EMO_NL] = {{0.0}};
    for (int p = 0; p < EMO_NL; p++)
        m[emotion][p] = 1.0;
    *out = emotion_new(emolip_emotion_id_name(emotion), m);
    return *out ? EMOLIP_OK : EMOLIP_ERR_NOMEM;
}

int emolip_emotion_from_name(emolip_emotion **out, const char *name)
{
    if (!out)
        return EMOLIP_ERR_ARG;
    *out = NULL;
    if (!name)
        return EMOLIP_ERR_ARG;
    int e = emolip_emotion_id_find(name);
    return e < 0 ? EMOLIP_ERR_NOT_FOUND : emolip_emotion_recorded(out, e);
}

int emolip_emotion_from_matrix(emolip_emotion **out, const char *name,
                               const double matrix[49], char *err, size_t errcap)
{
    if (err && errcap > 0)
        err[0] = '\0';
    if (!out)
        return emo_err(err, errcap, EMOLIP_ERR_ARG, "no output pointer given");
    *out = NULL;
    if (!matrix)
        return emo_err(err, errcap, EMOLIP_ERR_ARG, "no matrix given");
    if (!name)
        name = DEFAULT_NAME;
    if (strlen(name) >= NAME_CAP)
        return emo_err(err, errcap, EMOLIP_ERR_LIMIT,
                       "emotion name longer than %d bytes", (int)NAME_CAP - 1);
    double m[EMO_NE][EMO_NL];
    for (int e = 0; e < EMO_NE; e++)
        for (int p = 0; p < EMO_NL; p++)
            m[e][p] = matrix[e * EMO_NL + p];
    int rc = emo_matrix_check((const double(*)[EMO_NL])m, err, errcap);
    if (rc)
        return rc;
    *out = emotion_new(name, (const double(*)[EMO_NL])m);
    return *out ? EMOLIP_OK : emo_err(err, errcap, EMOLIP_ERR_NOMEM, "out of memory");
}

void emolip_emotion_free(emolip_emotion *emotion)
{
    free(emotion);
}

const char *emolip_emotion_name(const emolip_emotion *emotion)
{
    return emotion ? emotion->name : NULL;
}

int emolip_emotion_matrix(const emolip_emotion *emotion, double out[49])
{
    if (!emotion || !out)
        return EMOLIP_ERR_ARG;
    for (int e = 0; e < EMO_NE; e++)
        for (int p = 0; p < EMO_NL; p++)
            out[e * EMO_NL + p] = emotion->m[e][p];
    return EMOLIP_OK;
}

/* ---- .emo files ---- */

typedef struct emo_parser {
    emo_lines r;
    char *err;
    size_t errcap;
    char name[EMO_MAX_NAME * 2];
    int name_line;
    int row_line[EMO_NE]; /* line of each row, 0 if left out */
    double m[EMO_NE][EMO_NL];
} emo_parser;

/* "source:line: message" for the current line (emo_fail). */
#define fail(p, status, ...) emo_fail(&(p)->r, (p)->err, (p)->errcap, status, __VA_ARGS__)

static int parse_format_line(emo_parser *p)
{
    emo_lines *r = &p->r;
    int rc = emo_lines_next(r, p->err, p->errcap);
    if (rc < 0)
        return rc;
    if (rc == 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "%s: expected the format line 'emolip-emotion %d'",
                    r->line == 0 ? "empty file" : "no content",
                    EMOLIP_EMOTION_FORMAT_VERSION);
    if (strcmp(r->tok[0], "emolip-emotion") != 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "expected the format line 'emolip-emotion %d', found '%s' (not "
                    "an emotion matrix?)", EMOLIP_EMOTION_FORMAT_VERSION, r->tok[0]);
    long version;
    if (r->ntok != 2)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'emolip-emotion': expected one version number, found %d tokens",
                    r->ntok - 1);
    if (emo_parse_int(r->tok[1], &version) != 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'emolip-emotion': expected a version number, found '%s'", r->tok[1]);
    /* one version so far: the oldest readable is the newest */
    if (version != EMOLIP_EMOTION_FORMAT_VERSION)
        return fail(p, EMOLIP_ERR_VERSION,
                    "unsupported emotion format version %ld (this library reads %d "
                    "to %d)", version, EMOLIP_EMOTION_FORMAT_VERSION,
                    EMOLIP_EMOTION_FORMAT_VERSION);
    return 0;
}

static int parse_name(emo_parser *p)
{
    emo_lines *r = &p->r;
    if (p->name_line)
        return fail(p, EMOLIP_ERR_PARSE, "'name' given twice (first at line %d)",
                    p->name_line);
    if (r->ntok != 2)
        return fail(p, EMOLIP_ERR_PARSE, "'name': expected one token, found %d",
                    r->ntok - 1);
    if (strlen(r->tok[1]) >= sizeof p->name)
        return fail(p, EMOLIP_ERR_LIMIT, "'name': '%.40s...' is longer than %d bytes",
                    r->tok[1], (int)sizeof p->name - 1);
    emo_strlcpy(p->name, r->tok[1], sizeof p->name);
    p->name_line = r->line;
    return 0;
}

/* "EMOTION w_ULH w_LLH w_JAW w_LW w_UP w_LP w_LC" */
static int parse_row(emo_parser *p, int e)
{
    emo_lines *r = &p->r;
    const char *row = r->tok[0];
    if (p->row_line[e])
        return fail(p, EMOLIP_ERR_PARSE, "row %s given twice (first at line %d)", row,
                    p->row_line[e]);
    if (r->ntok != 1 + EMO_NL)
        return fail(p, EMOLIP_ERR_PARSE,
                    "row %s: expected %d weights (ULH LLH JAW LW UP LP LC), found %d",
                    row, EMO_NL, r->ntok - 1);
    for (int lip = 0; lip < EMO_NL; lip++)
        if (emo_lines_number(r, 1 + lip, &p->m[e][lip]) != 0)
            return fail(p, EMOLIP_ERR_PARSE,
                        "row %s, column %s: expected a number, found '%s'", row,
                        emolip_lip_name(lip), r->tok[1 + lip]);
    p->row_line[e] = r->line;
    return 0;
}

static int parse_line(emo_parser *p)
{
    emo_lines *r = &p->r;
    const char *word = r->tok[0];
    if (strcmp(word, "name") == 0)
        return parse_name(p);
    int e = emolip_emotion_id_find(word);
    if (e >= 0)
        return parse_row(p, e);
    /* a line shaped like a row is a misspelt emotion; anything else is not */
    if (r->ntok == 1 + EMO_NL)
        return fail(p, EMOLIP_ERR_NOT_FOUND,
                    "unknown emotion '%s' (rows are neutral, joy, surprise, fear, "
                    "anger, disgust and sadness)", word);
    return fail(p, EMOLIP_ERR_PARSE, "unknown keyword '%s'", word);
}

/* The name of a matrix file without its own name line: the file's name
 * without directories and extension ("data/emotions/light-joy.emo" gives
 * "light-joy"), cut to fit. */
static void name_from_source(const char *source, char *name, size_t cap)
{
    const char *base = source;
    for (const char *s = source; *s; s++)
        if (*s == '/' || *s == '\\')
            base = s + 1;
    size_t n = strlen(base);
    const char *dot = strrchr(base, '.');
    if (dot && dot != base)
        n = (size_t)(dot - base);
    if (n == 0) {
        emo_strlcpy(name, DEFAULT_NAME, cap);
        return;
    }
    if (n >= cap)
        n = cap - 1;
    memcpy(name, base, n);
    name[n] = '\0';
}

static int parse(emo_parser *p)
{
    int rc = parse_format_line(p);
    if (rc)
        return rc;
    while ((rc = emo_lines_next(&p->r, p->err, p->errcap)) > 0)
        if ((rc = parse_line(p)) != 0)
            return rc;
    if (rc < 0)
        return rc;
    /* the sums are a property of the whole file: report them at its end */
    char msg[256];
    rc = emo_matrix_check((const double(*)[EMO_NL])p->m, msg, sizeof msg);
    return rc ? fail(p, rc, "%s", msg) : 0;
}

int emolip_emotion_load_mem(emolip_emotion **out, const char *data, size_t len,
                            const char *source_name, char *err, size_t errcap)
{
    const char *source = source_name ? source_name : "<memory>";
    if (out)
        *out = NULL;
    int rc0 = emo_load_check(out != NULL, data, len, source, err, errcap);
    if (rc0 != EMOLIP_OK)
        return rc0;
    emo_parser *p = calloc(1, sizeof *p);
    if (!p)
        return emo_err(err, errcap, EMOLIP_ERR_NOMEM, "%s: out of memory", source);
    emo_lines_init(&p->r, data, len, source);
    p->err = err;
    p->errcap = errcap;
    int rc = parse(p);
    if (rc == 0) {
        if (!p->name_line) {
            if (source_name)
                name_from_source(source_name, p->name, sizeof p->name);
            else
                emo_strlcpy(p->name, DEFAULT_NAME, sizeof p->name);
        }
        *out = emotion_new(p->name, (const double(*)[EMO_NL])p->m);
        if (!*out)
            rc = emo_err(err, errcap, EMOLIP_ERR_NOMEM, "%s: out of memory", source);
    }
    free(p);
    return rc;
}

static int load_mem(void *out, const char *data, size_t len, const char *source,
                    char *err, size_t errcap)
{
    return emolip_emotion_load_mem(out, data, len, source, err, errcap);
}

int emolip_emotion_load(emolip_emotion **out, const char *path, char *err,
                        size_t errcap)
{
    if (out)
        *out = NULL;
    return emo_load_file(out, out != NULL, path, load_mem, err, errcap);
}

/* ---- targets of an emotion ---- */

/* Both functions skip the rows of weight 0, so that an emotion the database
 * lacks is never read when the matrix does not use it. They assume that the
 * caller has checked the rest: indices in range, and every row the matrix
 * uses (any non-zero weight) held by the database (emolip_db_has_emotion);
 * the rows of an absent emotion read as zeros. */

/* The point for the weights w[e * stride], e = 0 .. 6: one column of a
 * matrix (stride 7) or a column of its own (stride 1). */
static emo_point weighted_point(const emolip_db *db, const double *w, size_t stride,
                                int v, int slot, int p, int i)
{
    emo_point out = {0.0, 0.0};
    for (int e = 0; e < EMO_NE; e++) {
        double we = w[(size_t)e * stride];
        if (we == 0.0)
            continue;
        const emo_point *pt = emo_db_point(db, e, v, slot, p, i);
        out.time += we * pt->time;
        out.value += we * pt->value;
    }
    /* Weights outside [0, 1] extrapolate and may carry a time out of the
     * phoneme; clamping keeps it inside and, being monotone, keeps the order
     * P2 <= P1 <= P3 of a vowel's points. */
    if (out.time < 0.0)
        out.time = 0.0;
    if (out.time > 1.0)
        out.time = 1.0;
    return out;
}

emo_point emo_emotion_point(const emolip_db *db, const double m[EMO_NE][EMO_NL],
                            int v, int slot, int p, int i)
{
    return weighted_point(db, &m[0][p], EMO_NL, v, slot, p, i);
}

emo_point emo_column_point(const emolip_db *db, const double w[EMO_NE], int v,
                           int slot, int p, int i)
{
    return weighted_point(db, w, 1, v, slot, p, i);
}

/* A duration belongs to no one parameter: each row weighs by the mean of its
 * seven weights (these means also sum to 1). The result stays within the
 * durations of the rows used, which only matters when weights extrapolate. */
double emo_emotion_duration(const emolip_db *db, const double m[EMO_NE][EMO_NL],
                            int v, int slot)
{
    double sum = 0.0, lo = 0.0, hi = 0.0;
    int used = 0;
    for (int e = 0; e < EMO_NE; e++) {
        double w = 0.0;
        for (int p = 0; p < EMO_NL; p++)
            w += m[e][p];
        w /= EMO_NL;
        if (w == 0.0)
            continue;
        double d = *emo_db_dur(db, e, v, slot);
        sum += w * d;
        if (!used || d < lo)
            lo = d;
        if (!used || d > hi)
            hi = d;
        used = 1;
    }
    if (sum < lo)
        sum = lo;
    if (sum > hi)
        sum = hi;
    return sum;
}
