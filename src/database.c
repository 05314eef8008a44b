/* database.c: the viseme database (the model's section 2) and every constant
 * of the model's rules: the parser of the .emodb text format of
 * data/FORMAT.md, and the read-only accessors of the public header.
 *
 * The parser makes one pass over the lines. A file has its parts in a fixed
 * order: the format line, a header (name, provenance), the visemes and their
 * vowel contexts, the rules, the emotions. Each keyword belongs to one part.
 * What a part must hold before the next may begin (a name, the contexts,
 * every rule, complete emotions) is checked when the first keyword of a
 * later part arrives or at the end of the file, so that every error carries
 * the line where it was found: "file:line: message".
 *
 * A loaded database is never written again; the parser is the only code
 * that writes into struct emolip_db.
 */
#include "internal.h"

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BIT(k) (1u << (k))
#define PLURAL(n) ((n) == 1 ? "" : "s")

/* Parameter lines of every vowel or consonant block: one per parameter. */
#define BLOCK_LINES EMO_NL

/* The parts of a file, in the order they must come. */
enum part {
    PART_HEADER,   /* name, provenance */
    PART_VISEMES,  /* viseme lines, then the contexts line */
    PART_RULES,    /* every rule key, group, rate and fap lines */
    PART_EMOTIONS, /* emotion lines and their blocks */
    PART_END       /* the end of the file */
};

static const char *const part_names[] = {"header", "visemes", "rules",
                                         "emotions", "end of the file"};

/* ---- value ranges ---- */

/* An interval of accepted values; an open end excludes its bound. */
typedef struct range {
    double lo, hi;
    int lo_open, hi_open;
} range;

static const range R_MM = {-50.0, 50.0, 0, 0};      /* target values */
static const range R_APEX = {0.0, 1.0, 1, 1};       /* vowel apex time t1 */
static const range R_UNIT = {0.0, 1.0, 0, 0};       /* times, weights */
static const range R_DURATION = {0.0, 5.0, 1, 0};   /* seconds */
static const range R_RATE_X = {0.0, 100.0, 1, 0};   /* duration ratio */
static const range R_RATE_Y = {0.0, 1.0, 1, 0};     /* rate factor */
static const range R_FAP_COEF = {-100.0, 100.0, 0, 0};

static int in_range(double v, const range *rg)
{
    if (rg->lo_open ? v <= rg->lo : v < rg->lo)
        return 0;
    if (rg->hi_open ? v >= rg->hi : v > rg->hi)
        return 0;
    return 1;
}

/* ---- the rules that are plain numbers ---- */

/* One number of a rule line: where it goes in emo_rules, what it accepts. */
typedef struct rule_field {
    size_t offset;
    range rg;
} rule_field;

/* A rule line: its keyword, its numbers, and the format versions that have
 * it (since .. until, 0 for "still"). Every key of a file's version is
 * required; a key of another version is an error. */
typedef struct rule_key {
    const char *name;
    int nfields;
    rule_field field[4];
    int since, until;
    int flag; /* 1: the number is 0 (off) or 1 (on) */
} rule_key;

/* Element k of the double (or double array) member m of emo_rules. */
#define FIELD(m, k, lo, hi, lo_open) \
    { offsetof(emo_rules, m) + (k) * sizeof(double), { lo, hi, lo_open, 0 } }
#define GAIN(m) FIELD(m, 0, 0.0, 10.0, 0)     /* a gain, mm per mm */
#define FRACTION(m) FIELD(m, 0, 0.0, 1.0, 0)  /* a weight or a fraction */

/* The ranges here are documented in data/FORMAT.md; keep them in step. */
static const rule_key rule_keys[] = {
    {"steepness", 4, {FIELD(steepness, 0, 0.0, 100.0, 1),
                      FIELD(steepness, 1, 0.0, 100.0, 1),
                      FIELD(steepness, 2, 0.0, 100.0, 1),
                      FIELD(steepness, 3, 0.0, 100.0, 1)}, 1, 0, 0},
    {"rate-floor", 1, {FIELD(rate_floor, 0, 0.0, 1.0, 1)}, 1, 0, 0},
    {"pause-hold", 1, {FIELD(pause_release, 0, 0.0, 5.0, 0)}, 1, 1, 0},
    {"pause-release", 1, {FIELD(pause_release, 0, 0.0, 5.0, 0)}, 2, 0, 0},
    {"pause-prepare", 1, {FIELD(pause_prepare, 0, 0.0, 5.0, 0)}, 2, 0, 0},
    {"lead", 1, {FIELD(lead, 0, 0.0, EMOLIP_MAX_LEAD_S, 0)}, 2, 0, 0},
    {"vowel-single", 1, {FIELD(vowel_single, 0, 0.0, 5.0, 0)}, 2, 0, 0},
    {"inertia", 1, {FIELD(inertia, 0, 0.0, 1.0, 0)}, 2, 0, 0},
    {"diphthong-glide", 1, {FRACTION(diphthong_glide)}, 2, 0, 1},
    {"compress-outer", 1, {GAIN(compress_outer)}, 1, 0, 0},
    {"compress-inner", 1, {GAIN(compress_inner)}, 1, 0, 0},
    {"compress-slow", 1, {GAIN(compress_slow)}, 1, 0, 0},
    {"stretch-thin", 1, {GAIN(stretch_thin)}, 1, 0, 0},
    {"bilabial-protrusion", 2, {FRACTION(bilabial_protrusion),
                                FIELD(closure_ref, 0, 0.0, 50.0, 1)}, 1, 0, 0},
    {"nose-lower", 1, {GAIN(nose_lower)}, 1, 0, 0},
    {"nostril-spread", 1, {GAIN(nostril_spread)}, 1, 0, 0},
    {"tension-thin", 1, {GAIN(tension_thin)}, 1, 0, 0},
    {"tension-smooth", 1, {FRACTION(tension_smooth)}, 1, 0, 0},
    {"tension-light", 1, {FRACTION(tension_light)}, 1, 0, 0},
    {"articulation-hypo", 1, {FRACTION(artic_hypo)}, 1, 0, 0},
    {"articulation-hyper", 1, {GAIN(artic_hyper)}, 1, 0, 0},
    {"articulation-hyper-open", 1, {GAIN(artic_hyper_open)}, 1, 0, 0},
    {"fapu", 3, {FIELD(fapu, 0, 1.0, 1000.0, 0), FIELD(fapu, 1, 1.0, 1000.0, 0),
                 FIELD(fapu, 2, 1.0, 1000.0, 0)}, 1, 0, 0},
};

#define NRULE_KEYS ((int)(sizeof rule_keys / sizeof rule_keys[0]))

/* The table, for the writer (database_write.c), which writes every key in
 * this order. Every key of format 1 is required: none is optional. */
static int key_in_version(const rule_key *k, int version);

int emo_rule_key_info(int k, emo_rule_info *out)
{
    if (k < 0 || k >= NRULE_KEYS)
        return -1;
    const rule_key *key = &rule_keys[k];
    memset(out, 0, sizeof *out);
    out->name = key->name;
    out->nfields = key->nfields;
    for (int i = 0; i < key->nfields; i++)
        out->offset[i] = key->field[i].offset;
    out->optional = 0;
    out->written = key_in_version(key, EMOLIP_DB_FORMAT_VERSION);
    return 0;
}

/* ---- viseme features ---- */

enum feature {
    FEAT_HEIGHT, FEAT_BACK, FEAT_ROUND, FEAT_NASAL, FEAT_RANK, FEAT_CHARACTERISTIC,
    FEAT_PLACE, FEAT_MANNER, FEAT_VOICE, NFEATURES
};

static const char *const feature_names[NFEATURES] = {
    "height", "back", "round", "nasal", "rank", "characteristic",
    "place", "manner", "voice"};

#define VOWEL_REQUIRED (BIT(FEAT_HEIGHT) | BIT(FEAT_BACK) | BIT(FEAT_ROUND) | \
                        BIT(FEAT_RANK) | BIT(FEAT_CHARACTERISTIC))
#define VOWEL_ALLOWED (VOWEL_REQUIRED | BIT(FEAT_NASAL))
#define CONSONANT_REQUIRED (BIT(FEAT_PLACE) | BIT(FEAT_MANNER) | BIT(FEAT_VOICE))
#define CONSONANT_ALLOWED (CONSONANT_REQUIRED | BIT(FEAT_ROUND))

#define MAX_RANK 99

/* ---- the parser ---- */

typedef struct db_parser {
    emo_lines r;
    emolip_db *db;
    char *err;
    size_t errcap;
    int part;
    /* the line where each thing was first given, 0 if not yet */
    int name_line;
    int contexts_line;
    int viseme_line[EMO_MAX_VISEMES];
    int rule_line[NRULE_KEYS];
    int rate_line;
    int group_line[EMO_MAX_GROUPS];
    char group_name[EMO_MAX_GROUPS][EMO_MAX_NAME];
    int fap_line[EMO_MAX_FAPMAP];
    int emotion_line[EMO_NE];
    /* the emotion being read (-1 before the first) and the line of each of
     * its blocks, by viseme and slot (vowels: stress; consonants: 0) */
    int emotion;
    int block_line[EMO_MAX_VISEMES][2];
    /* the last block opened: -1 for none; open while nlines < BLOCK_LINES */
    int block_viseme;
    int block_slot;
    int block_nlines;
    unsigned block_lips; /* bit p: parameter line p seen */
} db_parser;

static int number(db_parser *p, int i, const range *rg, double *out,
                  const char *what, ...) EMO_PRINTF(5, 6);

/* "source:line: message" for the current line (emo_fail). */
#define fail(p, status, ...) emo_fail(&(p)->r, (p)->err, (p)->errcap, status, __VA_ARGS__)

/* Token i of the current line as a number in rg: 1 with *out set, or 0
 * (number says why). */
static int number_in(const db_parser *p, int i, const range *rg, double *out)
{
    double v;
    if (emo_lines_number(&p->r, i, &v) != 0 || !in_range(v, rg))
        return 0;
    *out = v;
    return 1;
}

/* Parses token i of the current line as a number in rg. what describes the
 * number for the error message, as a printf format and its arguments; it is
 * formatted only when there is an error. Where an argument of what costs
 * something to make (the name of a block), the caller asks number_in first
 * and number only for the message. */
static int number(db_parser *p, int i, const range *rg, double *out,
                  const char *what, ...)
{
    if (number_in(p, i, rg, out))
        return 0;
    const char *tok = p->r.tok[i];
    double v;
    int bad = emo_parse_double(tok, &v) != 0;
    char desc[256];
    va_list ap;
    va_start(ap, what);
    vsnprintf(desc, sizeof desc, what, ap);
    va_end(ap);
    if (bad)
        return fail(p, EMOLIP_ERR_PARSE, "%s: expected a number, found '%s'", desc,
                    tok);
    return fail(p, EMOLIP_ERR_RANGE, "%s: %s is out of range %c%g, %g%c", desc, tok,
                rg->lo_open ? '(' : '[', rg->lo, rg->hi, rg->hi_open ? ')' : ']');
}

/* A name of a viseme or group: one token of at most EMO_MAX_NAME - 1 bytes,
 * without commas (lists of names are comma-separated). */
static int check_name(const db_parser *p, const char *name, const char *what)
{
    if (strlen(name) >= EMO_MAX_NAME)
        return fail(p, EMOLIP_ERR_LIMIT, "%s name '%.40s%s' is longer than %d bytes",
                    what, name, strlen(name) > 40 ? "..." : "", EMO_MAX_NAME - 1);
    if (strchr(name, ','))
        return fail(p, EMOLIP_ERR_PARSE, "%s name '%s' contains a comma", what,
                    name);
    return 0;
}

/* Copies the next item of the comma-separated list at *s into item (cap
 * bytes) and moves *s past it. Returns 1 for an item, 0 at the end of the
 * list, -1 for an empty or over-long item. */
static int list_next(const char **s, char *item, size_t cap)
{
    if (**s == '\0')
        return 0;
    const char *comma = strchr(*s, ',');
    size_t n = comma ? (size_t)(comma - *s) : strlen(*s);
    if (n == 0 || n >= cap)
        return -1;
    memcpy(item, *s, n);
    item[n] = '\0';
    *s += n;
    if (**s == ',' && *++*s == '\0')
        return -1; /* a trailing comma */
    return 1;
}

/* Parses a comma-separated list of parameter names into a bit mask. */
static int lip_list(db_parser *p, const char *list, unsigned *mask,
                    const char *what)
{
    char item[EMO_MAX_NAME];
    const char *s = list;
    int rc;
    *mask = 0;
    while ((rc = list_next(&s, item, sizeof item)) > 0) {
        int lip = emo_lip_parse(item);
        if (lip < 0)
            return fail(p, EMOLIP_ERR_NOT_FOUND,
                        "%s: unknown parameter '%s' (expected ULH, LLH, JAW, LW, "
                        "UP, LP or LC)", what, item);
        if (*mask & BIT(lip))
            return fail(p, EMOLIP_ERR_PARSE, "%s: parameter %s listed twice", what,
                        item);
        *mask |= BIT(lip);
    }
    if (rc < 0 || *mask == 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "%s: expected comma-separated parameters, found '%s'", what,
                    list);
    return 0;
}

/* "'x'" for a keyword, or "the end of the file" when next is NULL. */
static const char *found_text(const char *next, char *buf, size_t cap)
{
    if (!next)
        return "the end of the file";
    snprintf(buf, cap, "'%s'", next);
    return buf;
}

/* Names the open (or last) block in messages: "joy, vowel 'a' stressed";
 * made only for a message (a snprintf for every parameter line cost more
 * than the rest of reading it), into BLOCK_NAME_MAX bytes. */
#define BLOCK_NAME_MAX 128
static const char *block_name(const db_parser *p, char *buf, size_t cap)
{
    const emo_viseme *vis = &p->db->vis[p->block_viseme];
    const char *emotion = emolip_emotion_id_name(p->emotion);
    if (vis->kind == EMOLIP_KIND_VOWEL)
        snprintf(buf, cap, "%s, vowel '%s' %s", emotion, vis->name,
                 p->block_slot ? "stressed" : "unstressed");
    else
        snprintf(buf, cap, "%s, consonant '%s'", emotion, vis->name);
    return buf;
}

static int block_open(const db_parser *p)
{
    return p->block_viseme >= 0 && p->block_nlines < BLOCK_LINES;
}

/* The error for a block that ends before its seventh parameter line. */
static int fail_short_block(const db_parser *p, const char *next)
{
    char name[96], found[64], missing[64] = "";
    for (int lip = 0; lip < EMO_NL; lip++)
        if (!(p->block_lips & BIT(lip))) {
            if (missing[0])
                strcat(missing, ", ");
            strcat(missing, emolip_lip_name(lip));
        }
    return fail(p, EMOLIP_ERR_PARSE,
                "%s: expected %d parameter lines, found %s after %d (missing %s)",
                block_name(p, name, sizeof name), BLOCK_LINES,
                found_text(next, found, sizeof found), p->block_nlines, missing);
}

/* ---- header ---- */

static int parse_format_line(db_parser *p)
{
    emo_lines *r = &p->r;
    int rc = emo_lines_next(r, p->err, p->errcap);
    if (rc < 0)
        return rc;
    if (rc == 0)
        return fail(p, EMOLIP_ERR_PARSE, "%s: expected the format line 'emolip-db %d'",
                    r->line == 0 ? "empty file" : "no content",
                    EMOLIP_DB_FORMAT_VERSION);
    if (strcmp(r->tok[0], "emolip-db") != 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "expected the format line 'emolip-db %d', found '%s' (not a "
                    "viseme database?)", EMOLIP_DB_FORMAT_VERSION, r->tok[0]);
    long version;
    if (r->ntok != 2)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'emolip-db': expected one version number, found %d tokens",
                    r->ntok - 1);
    if (emo_parse_int(r->tok[1], &version) != 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'emolip-db': expected a version number, found '%s'", r->tok[1]);
    if (version < EMOLIP_DB_FORMAT_MIN_COMPATIBLE || version > EMOLIP_DB_FORMAT_VERSION)
        return fail(p, EMOLIP_ERR_VERSION,
                    "unsupported database format version %ld (this library reads "
                    "%d to %d)", version, EMOLIP_DB_FORMAT_MIN_COMPATIBLE,
                    EMOLIP_DB_FORMAT_VERSION);
    p->db->format_version = (int)version;
    return 0;
}

static int parse_name(db_parser *p)
{
    emo_lines *r = &p->r;
    if (p->name_line)
        return fail(p, EMOLIP_ERR_PARSE, "'name' given twice (first at line %d)",
                    p->name_line);
    if (r->ntok != 2)
        return fail(p, EMOLIP_ERR_PARSE, "'name': expected one token, found %d",
                    r->ntok - 1);
    if (strlen(r->tok[1]) >= sizeof p->db->name)
        return fail(p, EMOLIP_ERR_LIMIT, "'name': '%.40s...' is longer than %d bytes",
                    r->tok[1], (int)sizeof p->db->name - 1);
    emo_strlcpy(p->db->name, r->tok[1], sizeof p->db->name);
    p->name_line = r->line;
    return 0;
}

/* Appends the text of a provenance line: everything after the keyword up to
 * a comment. The line reader has cut the line into tokens; the text between
 * the first and the last token is rebuilt from the reader's buffer, where
 * each cut is a NUL; cuts and tabs become spaces. */
static int parse_provenance(db_parser *p)
{
    emo_lines *r = &p->r;
    emolip_db *db = p->db;
    const char *start = r->ntok > 1 ? r->tok[1] : "";
    const char *last = r->tok[r->ntok - 1];
    size_t n = r->ntok > 1 ? (size_t)(last - start) + strlen(last) : 0;
    size_t old = db->provenance ? strlen(db->provenance) : 0;
    size_t sep = db->provenance ? 1 : 0;
    char *text = realloc(db->provenance, old + sep + n + 1);
    if (!text)
        return fail(p, EMOLIP_ERR_NOMEM, "out of memory");
    db->provenance = text;
    if (sep)
        text[old] = '\n';
    for (size_t i = 0; i < n; i++)
        text[old + sep + i] = start[i] == '\0' || start[i] == '\t' ? ' ' : start[i];
    text[old + sep + n] = '\0';
    return 0;
}

/* ---- visemes ---- */

static int feature_find(const char *key)
{
    for (int k = 0; k < NFEATURES; k++)
        if (strcmp(key, feature_names[k]) == 0)
            return k;
    return -1;
}

/* 0 or 1, as written. */
static int flag_parse(const char *s, int *out)
{
    if ((s[0] != '0' && s[0] != '1') || s[1] != '\0')
        return -1;
    *out = s[0] - '0';
    return 0;
}

/* Reads the value of one KEY=VALUE feature of viseme vis. */
static int feature_value(db_parser *p, emo_viseme *vis, int k, const char *val)
{
    const char *key = feature_names[k];
    emo_features *f = &vis->feat;
    long rank;
    switch (k) {
    case FEAT_HEIGHT:
        if (emo_height_parse(val, &f->height) == 0)
            return 0;
        return fail(p, EMOLIP_ERR_PARSE,
                    "viseme '%s': height: expected close, near-close, close-mid, "
                    "mid, open-mid, near-open, open or a number from 0 to 1, found "
                    "'%s'", vis->name, val);
    case FEAT_BACK:
        if (emo_back_parse(val, &f->back) == 0)
            return 0;
        return fail(p, EMOLIP_ERR_PARSE,
                    "viseme '%s': back: expected front, near-front, central, "
                    "near-back, back or a number from 0 to 1, found '%s'",
                    vis->name, val);
    case FEAT_ROUND:
    case FEAT_NASAL:
    case FEAT_VOICE: {
        int *flag = k == FEAT_ROUND ? &f->round : k == FEAT_NASAL ? &f->nasal : &f->voice;
        if (flag_parse(val, flag) == 0)
            return 0;
        return fail(p, EMOLIP_ERR_PARSE, "viseme '%s': %s: expected 0 or 1, found '%s'",
                    vis->name, key, val);
    }
    case FEAT_RANK:
        if (emo_parse_int(val, &rank) != 0)
            return fail(p, EMOLIP_ERR_PARSE,
                        "viseme '%s': rank: expected a whole number, found '%s'",
                        vis->name, val);
        if (rank < 1 || rank > MAX_RANK)
            return fail(p, EMOLIP_ERR_RANGE,
                        "viseme '%s': rank %ld is out of range [1, %d]", vis->name,
                        rank, MAX_RANK);
        vis->rank = (int)rank;
        return 0;
    case FEAT_CHARACTERISTIC: {
        char what[64];
        snprintf(what, sizeof what, "viseme '%s': characteristic", vis->name);
        return lip_list(p, val, &vis->charmask, what);
    }
    case FEAT_PLACE:
        f->place = emo_place_parse(val);
        if (f->place > 0)
            return 0;
        return fail(p, EMOLIP_ERR_PARSE,
                    "viseme '%s': unknown place '%s' (expected bilabial, "
                    "labiodental, dental, alveolar, postalveolar, retroflex, "
                    "palatal, velar, uvular, glottal or labiovelar)", vis->name, val);
    case FEAT_MANNER:
        f->manner = emo_manner_parse(val);
        if (f->manner > 0)
            return 0;
        return fail(p, EMOLIP_ERR_PARSE,
                    "viseme '%s': unknown manner '%s' (expected stop, nasal, "
                    "fricative, affricate, approximant, lateral, trill or tap)",
                    vis->name, val);
    }
    return 0;
}

/* Reads one KEY=VALUE token of a viseme line; given collects the keys seen. */
static int feature(db_parser *p, emo_viseme *vis, char *tok, unsigned *given)
{
    int vowel = vis->kind == EMOLIP_KIND_VOWEL;
    char *eq = strchr(tok, '=');
    if (!eq)
        return fail(p, EMOLIP_ERR_PARSE, "viseme '%s': expected KEY=VALUE, found '%s'",
                    vis->name, tok);
    *eq = '\0'; /* the token is ours to cut: it lives in the reader's buffer */
    int k = feature_find(tok);
    if (k < 0)
        return fail(p, EMOLIP_ERR_PARSE, "viseme '%s': unknown feature '%s'",
                    vis->name, tok);
    if (!((vowel ? VOWEL_ALLOWED : CONSONANT_ALLOWED) & BIT(k)))
        return fail(p, EMOLIP_ERR_PARSE, "viseme '%s': '%s' is not a %s feature",
                    vis->name, tok, vowel ? "vowel" : "consonant");
    if (*given & BIT(k))
        return fail(p, EMOLIP_ERR_PARSE, "viseme '%s': feature '%s' given twice",
                    vis->name, tok);
    *given |= BIT(k);
    return feature_value(p, vis, k, eq + 1);
}

/* Starts a viseme: the features a kind does not use are -1 ("not given");
 * the optional ones take their documented default, 0. */
static void viseme_init(emo_viseme *vis, const char *name, int kind)
{
    memset(vis, 0, sizeof *vis);
    emo_strlcpy(vis->name, name, sizeof vis->name);
    vis->kind = kind;
    vis->context = -1;
    emo_features *f = &vis->feat;
    f->kind = kind;
    f->height = -1.0;
    f->back = -1.0;
    f->round = 0;
    f->nasal = -1;
    f->place = -1;
    f->manner = -1;
    f->voice = -1;
    if (kind == EMOLIP_KIND_VOWEL) {
        f->nasal = 0;
        vis->npoints = 3;
        vis->nslots = 2;
    } else {
        vis->npoints = 1; /* nslots is set by the contexts line */
    }
}

static int parse_viseme(db_parser *p)
{
    emo_lines *r = &p->r;
    emolip_db *db = p->db;
    if (p->contexts_line)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'viseme' after the 'contexts' line (line %d): list every "
                    "viseme first", p->contexts_line);
    if (r->ntok < 3)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'viseme': expected NAME vowel|consonant FEATURES, found %d "
                    "token%s", r->ntok - 1, PLURAL(r->ntok - 1));
    const char *name = r->tok[1];
    int rc = check_name(p, name, "viseme");
    if (rc)
        return rc;
    int dup = emolip_db_viseme_find(db, name);
    if (dup >= 0)
        return fail(p, EMOLIP_ERR_PARSE, "viseme '%s' given twice (first at line %d)",
                    name, p->viseme_line[dup]);
    if (db->nvisemes == EMO_MAX_VISEMES)
        return fail(p, EMOLIP_ERR_LIMIT, "viseme '%s': more than %d visemes", name,
                    EMO_MAX_VISEMES);
    int kind;
    if (strcmp(r->tok[2], "vowel") == 0)
        kind = EMOLIP_KIND_VOWEL;
    else if (strcmp(r->tok[2], "consonant") == 0)
        kind = EMOLIP_KIND_CONSONANT;
    else
        return fail(p, EMOLIP_ERR_PARSE,
                    "viseme '%s': expected 'vowel' or 'consonant', found '%s'", name,
                    r->tok[2]);
    emo_viseme *vis = &db->vis[db->nvisemes];
    viseme_init(vis, name, kind);
    unsigned given = 0;
    for (int i = 3; i < r->ntok; i++)
        if ((rc = feature(p, vis, r->tok[i], &given)) != 0)
            return rc;
    unsigned missing = (kind == EMOLIP_KIND_VOWEL ? VOWEL_REQUIRED : CONSONANT_REQUIRED)
                       & ~given;
    for (int k = 0; k < NFEATURES; k++)
        if (missing & BIT(k))
            return fail(p, EMOLIP_ERR_PARSE,
                        "viseme '%s': missing '%s=' (a %s needs %s)", name,
                        feature_names[k], r->tok[2],
                        kind == EMOLIP_KIND_VOWEL
                            ? "height, back, round, rank and characteristic"
                            : "place, manner and voice");
    p->viseme_line[db->nvisemes++] = r->line;
    return 0;
}

static int parse_contexts(db_parser *p)
{
    emo_lines *r = &p->r;
    emolip_db *db = p->db;
    if (p->contexts_line)
        return fail(p, EMOLIP_ERR_PARSE, "'contexts' given twice (first at line %d)",
                    p->contexts_line);
    if (r->ntok < 2)
        return fail(p, EMOLIP_ERR_PARSE, "'contexts': expected at least one vowel");
    if (r->ntok - 1 > EMO_MAX_CONTEXTS)
        return fail(p, EMOLIP_ERR_LIMIT, "'contexts': %d vowels, at most %d",
                    r->ntok - 1, EMO_MAX_CONTEXTS);
    for (int c = 0; c + 1 < r->ntok; c++) {
        const char *name = r->tok[c + 1];
        int v = emolip_db_viseme_find(db, name);
        if (v < 0)
            return fail(p, EMOLIP_ERR_NOT_FOUND, "'contexts': unknown viseme '%s'",
                        name);
        if (db->vis[v].kind != EMOLIP_KIND_VOWEL)
            return fail(p, EMOLIP_ERR_PARSE,
                        "'contexts': '%s' is a consonant; contexts are vowels", name);
        if (db->vis[v].context >= 0)
            return fail(p, EMOLIP_ERR_PARSE, "'contexts': '%s' listed twice", name);
        db->vis[v].context = c;
        db->context_viseme[c] = v;
    }
    db->ncontexts = r->ntok - 1;
    for (int v = 0; v < db->nvisemes; v++)
        if (db->vis[v].kind == EMOLIP_KIND_CONSONANT)
            db->vis[v].nslots = db->ncontexts;
    p->contexts_line = r->line;
    return 0;
}

/* ---- rules ---- */

static int key_in_version(const rule_key *k, int version)
{
    return version >= k->since && (k->until == 0 || version <= k->until);
}

static int parse_rule(db_parser *p, int key)
{
    emo_lines *r = &p->r;
    const rule_key *k = &rule_keys[key];
    int version = p->db->format_version;
    if (!key_in_version(k, version)) {
        if (k->until && version > k->until)
            return fail(p, EMOLIP_ERR_PARSE,
                        "'%s' is a rule of format version %d only; version %d "
                        "files use the rules of data/FORMAT.md for that version",
                        k->name, k->until, version);
        return fail(p, EMOLIP_ERR_PARSE,
                    "'%s' is a rule of format version %d and later; this file "
                    "says 'emolip-db %d'", k->name, k->since, version);
    }
    if (p->rule_line[key])
        return fail(p, EMOLIP_ERR_PARSE, "'%s' given twice (first at line %d)",
                    k->name, p->rule_line[key]);
    if (r->ntok != k->nfields + 1)
        return fail(p, EMOLIP_ERR_PARSE, "'%s': expected %d number%s, found %d",
                    k->name, k->nfields, k->nfields == 1 ? "" : "s", r->ntok - 1);
    for (int i = 0; i < k->nfields; i++) {
        double v;
        int rc = k->nfields == 1
                     ? number(p, 1, &k->field[0].rg, &v, "'%s'", k->name)
                     : number(p, i + 1, &k->field[i].rg, &v, "'%s' value %d",
                              k->name, i + 1);
        if (rc)
            return rc;
        if (k->flag && v != 0.0 && v != 1.0)
            return fail(p, EMOLIP_ERR_RANGE, "'%s': %g is neither 0 (off) nor 1 (on)",
                        k->name, v);
        *(double *)((char *)&p->db->rules + k->field[i].offset) = v;
    }
    p->rule_line[key] = r->line;
    return 0;
}

static int parse_group(db_parser *p)
{
    emo_lines *r = &p->r;
    emolip_db *db = p->db;
    emo_rules *rules = &db->rules;
    if (r->ntok != 6)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'group': expected NAME MEMBERS PARAMS W_VOWEL W_CONS, found %d "
                    "token%s", r->ntok - 1, PLURAL(r->ntok - 1));
    const char *name = r->tok[1];
    int rc = check_name(p, name, "group");
    if (rc)
        return rc;
    for (int g = 0; g < rules->ngroups; g++)
        if (strcmp(p->group_name[g], name) == 0)
            return fail(p, EMOLIP_ERR_PARSE, "group '%s' given twice (first at line %d)",
                        name, p->group_line[g]);
    if (rules->ngroups == EMO_MAX_GROUPS)
        return fail(p, EMOLIP_ERR_LIMIT, "group '%s': more than %d groups", name,
                    EMO_MAX_GROUPS);
    emo_group group;
    /* its padding too: the bytes of a loaded database come from its text
     * alone, never from the stack (a test compares databases whole) */
    memset(&group, 0, sizeof group);
    char item[EMO_MAX_NAME], what[64];
    const char *s = r->tok[2];
    while ((rc = list_next(&s, item, sizeof item)) > 0) {
        int v = emolip_db_viseme_find(db, item);
        if (v < 0)
            return fail(p, EMOLIP_ERR_NOT_FOUND, "group '%s': unknown viseme '%s'",
                        name, item);
        if (db->vis[v].kind != EMOLIP_KIND_CONSONANT)
            return fail(p, EMOLIP_ERR_PARSE,
                        "group '%s': '%s' is a vowel; groups hold consonants", name,
                        item);
        if (group.members & ((uint64_t)1 << v))
            return fail(p, EMOLIP_ERR_PARSE, "group '%s': '%s' listed twice", name,
                        item);
        group.members |= (uint64_t)1 << v;
    }
    if (rc < 0 || group.members == 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "group '%s': expected comma-separated consonants, found '%s'",
                    name, r->tok[2]);
    snprintf(what, sizeof what, "group '%s'", name);
    if ((rc = lip_list(p, r->tok[3], &group.params, what)) != 0 ||
        (rc = number(p, 4, &R_UNIT, &group.w_vowel, "group '%s' W_VOWEL", name)) != 0 ||
        (rc = number(p, 5, &R_UNIT, &group.w_cons, "group '%s' W_CONS", name)) != 0)
        return rc;
    emo_strlcpy(group.name, name, sizeof group.name);
    emo_strlcpy(p->group_name[rules->ngroups], name, EMO_MAX_NAME);
    p->group_line[rules->ngroups] = r->line;
    rules->group[rules->ngroups++] = group;
    return 0;
}

static int parse_rate(db_parser *p)
{
    emo_lines *r = &p->r;
    emo_rules *rules = &p->db->rules;
    int nvalues = r->ntok - 1;
    if (p->rate_line)
        return fail(p, EMOLIP_ERR_PARSE, "'rate' given twice (first at line %d)",
                    p->rate_line);
    if (nvalues < 2 || nvalues % 2 != 0)
        return fail(p, EMOLIP_ERR_PARSE, "'rate': expected pairs X Y, found %d number%s",
                    nvalues, PLURAL(nvalues));
    if (nvalues / 2 > EMO_MAX_RATE_POINTS)
        return fail(p, EMOLIP_ERR_LIMIT, "'rate': %d points, at most %d", nvalues / 2,
                    EMO_MAX_RATE_POINTS);
    for (int i = 0; i < nvalues / 2; i++) {
        double x, y;
        int rc;
        if ((rc = number(p, 1 + 2 * i, &R_RATE_X, &x, "'rate' X%d", i + 1)) != 0 ||
            (rc = number(p, 2 + 2 * i, &R_RATE_Y, &y, "'rate' Y%d", i + 1)) != 0)
            return rc;
        if (i > 0 && x <= rules->rate_x[i - 1])
            return fail(p, EMOLIP_ERR_RANGE,
                        "'rate': X%d = %g does not increase (X%d = %g)", i + 1, x, i,
                        rules->rate_x[i - 1]);
        rules->rate_x[i] = x;
        rules->rate_y[i] = y;
    }
    rules->nrate = nvalues / 2;
    p->rate_line = r->line;
    return 0;
}

static int parse_fap(db_parser *p)
{
    static const char *const units[3] = {"MNS", "MW", "ENS"};
    emo_lines *r = &p->r;
    emo_rules *rules = &p->db->rules;
    if (r->ntok != 5)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'fap': expected N PARAM COEF UNIT, found %d token%s", r->ntok - 1,
                    PLURAL(r->ntok - 1));
    long n;
    if (emo_parse_int(r->tok[1], &n) != 0)
        return fail(p, EMOLIP_ERR_PARSE, "'fap': expected a FAP number, found '%s'",
                    r->tok[1]);
    if (n < 1 || n > EMOLIP_NFAPS)
        return fail(p, EMOLIP_ERR_RANGE, "'fap': FAP %ld is out of range [1, %d]", n,
                    EMOLIP_NFAPS);
    /* a frame masking them could not be written (see writers.c; found by
     * fuzz_db) */
    if (n <= 2)
        return fail(p, EMOLIP_ERR_RANGE,
                    "'fap': FAP %ld (%s) is not a single value: the engine drives "
                    "FAPs 3 to %d", n, n == 1 ? "viseme" : "expression", EMOLIP_NFAPS);
    const char *param = r->tok[2];
    int lip = emo_lip_parse(param);
    if (lip < 0)
        return fail(p, EMOLIP_ERR_NOT_FOUND,
                    "fap %ld: unknown parameter '%s' (expected ULH, LLH, JAW, LW, UP, "
                    "LP or LC)", n, param);
    for (int i = 0; i < rules->nfapmap; i++)
        if (rules->fapmap[i].fap == n && rules->fapmap[i].lip == lip)
            return fail(p, EMOLIP_ERR_PARSE, "fap %ld %s given twice (first at line %d)",
                        n, param, p->fap_line[i]);
    if (rules->nfapmap == EMO_MAX_FAPMAP)
        return fail(p, EMOLIP_ERR_LIMIT, "fap %ld %s: more than %d 'fap' lines", n,
                    param, EMO_MAX_FAPMAP);
    emo_fapmap map;
    memset(&map, 0, sizeof map); /* its padding too, as a group's */
    map.fap = (int)n;
    map.lip = lip;
    map.unit = -1;
    int rc = number(p, 3, &R_FAP_COEF, &map.coef, "fap %ld %s COEF", n, param);
    if (rc)
        return rc;
    for (int u = 0; u < 3; u++)
        if (strcmp(r->tok[4], units[u]) == 0)
            map.unit = u;
    if (map.unit < 0)
        return fail(p, EMOLIP_ERR_NOT_FOUND,
                    "fap %ld %s: unknown unit '%s' (expected MNS, MW or ENS)", n, param,
                    r->tok[4]);
    p->fap_line[rules->nfapmap] = r->line;
    rules->fapmap[rules->nfapmap++] = map;
    return 0;
}

/* Every rule is required: the first one missing is the error. */
static int check_rules(const db_parser *p, const char *found)
{
    int version = p->db->format_version;
    for (int k = 0; k < NRULE_KEYS; k++)
        if (!p->rule_line[k] && key_in_version(&rule_keys[k], version))
            return fail(p, EMOLIP_ERR_PARSE,
                        "missing rule '%s' (found %s; every rule of format version "
                        "%d is required)", rule_keys[k].name, found, version);
    if (!p->rate_line)
        return fail(p, EMOLIP_ERR_PARSE,
                    "missing rule 'rate' (found %s; every rule is required)", found);
    if (p->db->rules.nfapmap == 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "missing 'fap' lines (found %s; at least one is required)", found);
    if (version == 1) {
        /* what version 1 meant: one hold for both sides of a pause, no
         * lead, three targets for every vowel */
        emo_rules *rules = &p->db->rules;
        rules->pause_prepare = rules->pause_release;
        rules->lead = 0.0;
        rules->vowel_single = 0.0;
        rules->inertia = 0.0;
        rules->diphthong_glide = 0.0;
    }
    return 0;
}

/* ---- emotions ---- */

/* Allocates the targets and durations once the visemes are known. */
static int alloc_targets(db_parser *p)
{
    emolip_db *db = p->db;
    size_t nslots = (size_t)EMO_NE * (size_t)db->nvisemes * EMO_MAX_SLOTS;
    db->pts = calloc(nslots * EMO_NL * EMO_MAX_POINTS, sizeof *db->pts);
    db->dur = calloc(nslots, sizeof *db->dur);
    if (!db->pts || !db->dur)
        return fail(p, EMOLIP_ERR_NOMEM, "out of memory");
    return 0;
}

/* A present emotion must have every vowel in both stresses and every
 * consonant; the error names the first block missing. */
static int finish_emotion(db_parser *p)
{
    emolip_db *db = p->db;
    int e = p->emotion;
    if (e < 0)
        return 0;
    const char *ename = emolip_emotion_id_name(e);
    for (int v = 0; v < db->nvisemes; v++) {
        const emo_viseme *vis = &db->vis[v];
        if (vis->kind == EMOLIP_KIND_VOWEL) {
            for (int stress = 1; stress >= 0; stress--)
                if (!p->block_line[v][stress])
                    return fail(p, EMOLIP_ERR_PARSE,
                                "emotion '%s' (line %d) is incomplete: no vowel '%s' %s",
                                ename, p->emotion_line[e], vis->name,
                                stress ? "stressed" : "unstressed");
        } else if (!p->block_line[v][0]) {
            return fail(p, EMOLIP_ERR_PARSE,
                        "emotion '%s' (line %d) is incomplete: no consonant '%s'",
                        ename, p->emotion_line[e], vis->name);
        }
    }
    db->has_emotion[e] = 1;
    return 0;
}

static int parse_emotion(db_parser *p)
{
    emo_lines *r = &p->r;
    if (r->ntok != 2)
        return fail(p, EMOLIP_ERR_PARSE, "'emotion': expected one NAME, found %d token%s",
                    r->ntok - 1, PLURAL(r->ntok - 1));
    int rc = finish_emotion(p);
    if (rc)
        return rc;
    int e = emolip_emotion_id_find(r->tok[1]);
    if (e < 0)
        return fail(p, EMOLIP_ERR_NOT_FOUND,
                    "unknown emotion '%s' (expected neutral, joy, surprise, fear, "
                    "anger, disgust or sadness)", r->tok[1]);
    if (p->emotion_line[e])
        return fail(p, EMOLIP_ERR_PARSE, "emotion '%s' given twice (first at line %d)",
                    r->tok[1], p->emotion_line[e]);
    p->emotion = e;
    p->emotion_line[e] = r->line;
    memset(p->block_line, 0, sizeof p->block_line);
    p->block_viseme = -1;
    return 0;
}

/* Looks up the viseme of a block line and checks its kind. */
static int block_viseme(db_parser *p, int kind, int *out)
{
    const char *keyword = p->r.tok[0], *name = p->r.tok[1];
    if (p->emotion < 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'%s' block before any 'emotion' line", keyword);
    int v = emolip_db_viseme_find(p->db, name);
    if (v < 0)
        return fail(p, EMOLIP_ERR_NOT_FOUND,
                    "%s: unknown viseme '%s' (not on a 'viseme' line)", keyword, name);
    if (p->db->vis[v].kind != kind)
        return fail(p, EMOLIP_ERR_PARSE, "'%s' is a %s, not a %s", name,
                    kind == EMOLIP_KIND_VOWEL ? "consonant" : "vowel", keyword);
    *out = v;
    return 0;
}

/* Opens the block of viseme v in slot (the stress of a vowel; 0 for a
 * consonant, whose one block covers every context), on the line that
 * begins it. */
static int open_block(db_parser *p, int v, int slot)
{
    if (p->block_line[v][slot]) {
        const emo_lines *r = &p->r;
        char what[96];
        if (p->db->vis[v].kind == EMOLIP_KIND_VOWEL)
            snprintf(what, sizeof what, "vowel '%s' %s", r->tok[1], r->tok[2]);
        else
            snprintf(what, sizeof what, "consonant '%s'", r->tok[1]);
        return fail(p, EMOLIP_ERR_PARSE, "%s, %s given twice (first at line %d)",
                    emolip_emotion_id_name(p->emotion), what, p->block_line[v][slot]);
    }
    p->block_line[v][slot] = p->r.line;
    p->block_viseme = v;
    p->block_slot = slot;
    p->block_nlines = 0;
    p->block_lips = 0;
    return 0;
}

static int parse_vowel_block(db_parser *p)
{
    emo_lines *r = &p->r;
    if (r->ntok != 4)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'vowel': expected NAME stressed|unstressed DURATION, found %d "
                    "token%s", r->ntok - 1, PLURAL(r->ntok - 1));
    int v, rc = block_viseme(p, EMOLIP_KIND_VOWEL, &v);
    if (rc)
        return rc;
    int stress;
    if (strcmp(r->tok[2], "stressed") == 0)
        stress = 1;
    else if (strcmp(r->tok[2], "unstressed") == 0)
        stress = 0;
    else
        return fail(p, EMOLIP_ERR_PARSE,
                    "vowel '%s': expected 'stressed' or 'unstressed', found '%s'",
                    r->tok[1], r->tok[2]);
    double duration;
    if (!number_in(p, 3, &R_DURATION, &duration))
        return number(p, 3, &R_DURATION, &duration, "vowel '%s' %s duration", r->tok[1],
                      r->tok[2]);
    if ((rc = open_block(p, v, stress)) != 0)
        return rc;
    *emo_db_dur(p->db, p->emotion, v, stress) = duration;
    return 0;
}

static int parse_consonant_block(db_parser *p)
{
    emo_lines *r = &p->r;
    if (r->ntok != 3)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'consonant': expected NAME DURATION, found %d token%s",
                    r->ntok - 1, PLURAL(r->ntok - 1));
    int v, rc = block_viseme(p, EMOLIP_KIND_CONSONANT, &v);
    if (rc)
        return rc;
    double duration;
    if (!number_in(p, 2, &R_DURATION, &duration))
        return number(p, 2, &R_DURATION, &duration, "consonant '%s' duration", r->tok[1]);
    if ((rc = open_block(p, v, 0)) != 0)
        return rc;
    /* one recording per consonant: its duration serves every context */
    for (int c = 0; c < p->db->ncontexts; c++)
        *emo_db_dur(p->db, p->emotion, v, c) = duration;
    return 0;
}

/* "PARAM t1 P1 P2 P3": P1 at t1, P2 halfway from the start to t1, P3
 * halfway from t1 to the end (the model's section 2). */
static int vowel_targets(db_parser *p, int lip)
{
    emo_lines *r = &p->r;
    const char *param = r->tok[0];
    char block[BLOCK_NAME_MAX];
    if (r->ntok != 5)
        return fail(p, EMOLIP_ERR_PARSE, "%s: %s: expected t1 P1 P2 P3, found %d number%s",
                    block_name(p, block, sizeof block), param, r->ntok - 1,
                    PLURAL(r->ntok - 1));
    double t1, value[3];
    if (!number_in(p, 1, &R_APEX, &t1))
        return number(p, 1, &R_APEX, &t1, "%s: %s t1", block_name(p, block, sizeof block),
                      param);
    for (int k = 0; k < 3; k++)
        if (!number_in(p, 2 + k, &R_MM, &value[k]))
            return number(p, 2 + k, &R_MM, &value[k], "%s: %s P%d",
                          block_name(p, block, sizeof block), param, k + 1);
    const double time[3] = {t1, t1 / 2.0, (1.0 + t1) / 2.0};
    for (int k = 0; k < 3; k++) {
        emo_point *pt = emo_db_point(p->db, p->emotion, p->block_viseme,
                                     p->block_slot, lip, k);
        pt->time = time[k];
        pt->value = value[k];
    }
    return 0;
}

/* "PARAM" and a "time value" pair per context, in the order of contexts. */
static int consonant_targets(db_parser *p, int lip)
{
    emo_lines *r = &p->r;
    const emolip_db *db = p->db;
    const char *param = r->tok[0];
    char block[BLOCK_NAME_MAX];
    if (r->ntok != 1 + 2 * db->ncontexts)
        return fail(p, EMOLIP_ERR_PARSE,
                    "%s: %s: expected a time and a value for each of the %d "
                    "contexts (%d numbers), found %d", block_name(p, block, sizeof block),
                    param, db->ncontexts, 2 * db->ncontexts, r->ntok - 1);
    for (int c = 0; c < db->ncontexts; c++) {
        const char *ctx = db->vis[db->context_viseme[c]].name;
        double time, value;
        if (!number_in(p, 1 + 2 * c, &R_UNIT, &time))
            return number(p, 1 + 2 * c, &R_UNIT, &time, "%s: %s time in context '%s'",
                          block_name(p, block, sizeof block), param, ctx);
        if (!number_in(p, 2 + 2 * c, &R_MM, &value))
            return number(p, 2 + 2 * c, &R_MM, &value, "%s: %s value in context '%s'",
                          block_name(p, block, sizeof block), param, ctx);
        emo_point *pt = emo_db_point(db, p->emotion, p->block_viseme, c, lip, 0);
        pt->time = time;
        pt->value = value;
    }
    return 0;
}

static int parse_lip_line(db_parser *p, int lip)
{
    const char *param = p->r.tok[0];
    char block[BLOCK_NAME_MAX];
    if (!block_open(p)) {
        if (p->block_viseme >= 0)
            return fail(p, EMOLIP_ERR_PARSE,
                        "%s: an eighth parameter line: %s already has its %d", param,
                        block_name(p, block, sizeof block), BLOCK_LINES);
        return fail(p, EMOLIP_ERR_PARSE,
                    "parameter line '%s' outside a vowel or consonant block", param);
    }
    if (p->block_lips & BIT(lip))
        return fail(p, EMOLIP_ERR_PARSE, "%s: parameter line %s given twice",
                    block_name(p, block, sizeof block), param);
    int rc = p->db->vis[p->block_viseme].kind == EMOLIP_KIND_VOWEL
                 ? vowel_targets(p, lip)
                 : consonant_targets(p, lip);
    if (rc)
        return rc;
    p->block_lips |= BIT(lip);
    p->block_nlines++;
    return 0;
}

/* ---- the order of the parts ---- */

/* Checks what the current part must hold before the next one may begin;
 * next is the keyword that begins it, or NULL at the end of the file. */
static int finish_part(db_parser *p, const char *next)
{
    char buf[64];
    const char *found = found_text(next, buf, sizeof buf);
    switch (p->part) {
    case PART_HEADER:
        if (!p->name_line)
            return fail(p, EMOLIP_ERR_PARSE,
                        "missing the 'name' line (found %s; the header needs 'name "
                        "NAME')", found);
        return 0;
    case PART_VISEMES:
        if (!p->contexts_line)
            return fail(p, EMOLIP_ERR_PARSE,
                        "missing the 'contexts' line (found %s; it follows the "
                        "visemes)", found);
        return 0;
    case PART_RULES: {
        int rc = check_rules(p, found);
        return rc ? rc : alloc_targets(p);
    }
    case PART_EMOTIONS: {
        if (block_open(p))
            return fail_short_block(p, next);
        int rc = finish_emotion(p);
        if (rc)
            return rc;
        if (!p->db->has_emotion[EMOLIP_EMOTION_NEUTRAL])
            return fail(p, EMOLIP_ERR_PARSE,
                        "missing 'emotion neutral' (found %s; the neutral targets "
                        "are required)", found);
        return 0;
    }
    }
    return 0;
}

/* Moves on to part (the part of keyword next, or PART_END), finishing every
 * part passed on the way. A keyword of an earlier part is an error. */
static int enter_part(db_parser *p, int part, const char *next)
{
    if (part < p->part)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'%s' after the %s began: a database holds a header, visemes, "
                    "rules and emotions, in this order", next, part_names[p->part]);
    while (p->part < part) {
        int rc = finish_part(p, next);
        if (rc)
            return rc;
        p->part++;
    }
    return 0;
}

typedef struct keyword {
    const char *name;
    int part;
    int (*parse)(db_parser *p);
} keyword;

static const keyword keywords[] = {
    {"name", PART_HEADER, parse_name},
    {"provenance", PART_HEADER, parse_provenance},
    {"viseme", PART_VISEMES, parse_viseme},
    {"contexts", PART_VISEMES, parse_contexts},
    {"group", PART_RULES, parse_group},
    {"rate", PART_RULES, parse_rate},
    {"fap", PART_RULES, parse_fap},
    {"emotion", PART_EMOTIONS, parse_emotion},
    {"vowel", PART_EMOTIONS, parse_vowel_block},
    {"consonant", PART_EMOTIONS, parse_consonant_block},
};

static const keyword *keyword_find(const char *word)
{
    for (size_t i = 0; i < sizeof keywords / sizeof keywords[0]; i++)
        if (strcmp(word, keywords[i].name) == 0)
            return &keywords[i];
    return NULL;
}

static int rule_find(const char *word)
{
    for (int k = 0; k < NRULE_KEYS; k++)
        if (strcmp(word, rule_keys[k].name) == 0)
            return k;
    return -1;
}

/* One line: the first token says what it is (a parameter name starts a
 * parameter line of a block) and so which part of the file it belongs to. */
static int parse_line(db_parser *p)
{
    const char *word = p->r.tok[0];
    int lip = emo_lip_parse(word);
    if (block_open(p) && lip < 0)
        return fail_short_block(p, word);
    const keyword *kw = NULL;
    int rule = -1, part;
    if (lip >= 0)
        part = PART_EMOTIONS;
    else if ((kw = keyword_find(word)) != NULL)
        part = kw->part;
    else if ((rule = rule_find(word)) >= 0)
        part = PART_RULES;
    else
        return fail(p, EMOLIP_ERR_PARSE, "unknown keyword '%s'", word);
    int rc = enter_part(p, part, word);
    if (rc)
        return rc;
    if (lip >= 0)
        return parse_lip_line(p, lip);
    return kw ? kw->parse(p) : parse_rule(p, rule);
}

static int parse(db_parser *p)
{
    int rc = parse_format_line(p);
    if (rc)
        return rc;
    while ((rc = emo_lines_next(&p->r, p->err, p->errcap)) > 0)
        if ((rc = parse_line(p)) != 0)
            return rc;
    if (rc < 0)
        return rc;
    return enter_part(p, PART_END, NULL);
}

/* ---- loading ---- */

int emolip_db_load_mem(emolip_db **out, const char *data, size_t len,
                       const char *source_name, char *err, size_t errcap)
{
    const char *source = source_name ? source_name : "<memory>";
    if (out)
        *out = NULL;
    int rc0 = emo_load_check(out != NULL, data, len, source, err, errcap);
    if (rc0 != EMOLIP_OK)
        return rc0;
    emolip_db *db = calloc(1, sizeof *db);
    db_parser *p = calloc(1, sizeof *p);
    if (!db || !p) {
        free(db);
        free(p);
        return emo_err(err, errcap, EMOLIP_ERR_NOMEM, "%s: out of memory", source);
    }
    emo_lines_init(&p->r, data, len, source);
    p->db = db;
    p->err = err;
    p->errcap = errcap;
    p->part = PART_HEADER;
    p->emotion = -1;
    p->block_viseme = -1;
    int rc = parse(p);
    free(p);
    if (rc == 0 && !db->provenance && !(db->provenance = calloc(1, 1)))
        rc = emo_err(err, errcap, EMOLIP_ERR_NOMEM, "%s: out of memory", source);
    if (rc != 0) {
        emolip_db_free(db);
        return rc;
    }
    *out = db;
    return EMOLIP_OK;
}

static int load_mem(void *out, const char *data, size_t len, const char *source,
                    char *err, size_t errcap)
{
    return emolip_db_load_mem(out, data, len, source, err, errcap);
}

int emolip_db_load(emolip_db **out, const char *path, char *err, size_t errcap)
{
    if (out)
        *out = NULL;
    return emo_load_file(out, out != NULL, path, load_mem, err, errcap);
}

void emolip_db_free(emolip_db *db)
{
    if (!db)
        return;
    free(db->pts);
    free(db->dur);
    free(db->provenance);
    free(db);
}

/* ---- introspection ---- */

/* Bad handles and missing outputs are ERR_ARG; numbers outside their range
 * (emotion, viseme, slot, parameter, point) are ERR_RANGE; an emotion the
 * database does not hold is ERR_NOT_FOUND. */

static int viseme_ok(const emolip_db *db, int v)
{
    return v >= 0 && v < db->nvisemes;
}

/* Checks the arguments that name one recorded slot of viseme v. */
static int slot_check(const emolip_db *db, int emotion, int v, int slot)
{
    if (!db)
        return EMOLIP_ERR_ARG;
    if (emotion < 0 || emotion >= EMO_NE || !viseme_ok(db, v) || slot < 0 ||
        slot >= db->vis[v].nslots)
        return EMOLIP_ERR_RANGE;
    if (!db->has_emotion[emotion])
        return EMOLIP_ERR_NOT_FOUND;
    return EMOLIP_OK;
}

int emolip_db_format_version(const emolip_db *db)
{
    return db ? db->format_version : EMOLIP_ERR_ARG;
}

const char *emolip_db_name(const emolip_db *db)
{
    return db ? db->name : NULL;
}

const char *emolip_db_provenance(const emolip_db *db)
{
    return db ? db->provenance : NULL;
}

int emolip_db_has_emotion(const emolip_db *db, int emotion)
{
    return db && emotion >= 0 && emotion < EMO_NE && db->has_emotion[emotion];
}

int emolip_db_viseme_count(const emolip_db *db)
{
    return db ? db->nvisemes : EMOLIP_ERR_ARG;
}

const char *emolip_db_viseme_name(const emolip_db *db, int viseme)
{
    return db && viseme_ok(db, viseme) ? db->vis[viseme].name : NULL;
}

int emolip_db_viseme_kind(const emolip_db *db, int viseme)
{
    if (!db)
        return EMOLIP_ERR_ARG;
    return viseme_ok(db, viseme) ? db->vis[viseme].kind : EMOLIP_ERR_RANGE;
}

int emolip_db_viseme_find(const emolip_db *db, const char *name)
{
    if (!db || !name)
        return EMOLIP_ERR_ARG;
    for (int v = 0; v < db->nvisemes; v++)
        if (strcmp(db->vis[v].name, name) == 0)
            return v;
    return EMOLIP_ERR_NOT_FOUND;
}

int emolip_db_context_count(const emolip_db *db)
{
    return db ? db->ncontexts : EMOLIP_ERR_ARG;
}

int emolip_db_context_viseme(const emolip_db *db, int context)
{
    if (!db)
        return EMOLIP_ERR_ARG;
    if (context < 0 || context >= db->ncontexts)
        return EMOLIP_ERR_RANGE;
    return db->context_viseme[context];
}

int emolip_db_viseme_points(const emolip_db *db, int viseme)
{
    if (!db)
        return EMOLIP_ERR_ARG;
    return viseme_ok(db, viseme) ? db->vis[viseme].npoints : EMOLIP_ERR_RANGE;
}

int emolip_db_target(const emolip_db *db, int emotion, int viseme, int slot,
                     int lip, int point, double *time, double *value)
{
    if (!time || !value)
        return EMOLIP_ERR_ARG;
    int rc = slot_check(db, emotion, viseme, slot);
    if (rc)
        return rc;
    if (lip < 0 || lip >= EMO_NL || point < 0 || point >= db->vis[viseme].npoints)
        return EMOLIP_ERR_RANGE;
    const emo_point *pt = emo_db_point(db, emotion, viseme, slot, lip, point);
    *time = pt->time;
    *value = pt->value;
    return EMOLIP_OK;
}

int emolip_db_duration(const emolip_db *db, int emotion, int viseme, int slot,
                       double *seconds)
{
    if (!seconds)
        return EMOLIP_ERR_ARG;
    int rc = slot_check(db, emotion, viseme, slot);
    if (rc)
        return rc;
    *seconds = *emo_db_dur(db, emotion, viseme, slot);
    return EMOLIP_OK;
}

int emolip_db_default_fapu(const emolip_db *db, double *mns0, double *mw0,
                           double *ens0)
{
    if (!db || !mns0 || !mw0 || !ens0)
        return EMOLIP_ERR_ARG;
    *mns0 = db->rules.fapu[0];
    *mw0 = db->rules.fapu[1];
    *ens0 = db->rules.fapu[2];
    return EMOLIP_OK;
}
