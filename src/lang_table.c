/* lang_table.c: phoneme-to-viseme conversion tables (the model's section 4).
 *
 * A table maps each symbol of a phone set to a pause, to one database viseme
 * or to two (a diphthong or an affricate, split in time), and gives every
 * part articulatory features. A lookup resolves the viseme names against a
 * database; a name the database lacks, or the placeholder '?', falls back to
 * the database viseme of the same kind at the smallest feature distance
 * (emo_feature_distance, features.c). The text format is specified in
 * lang_tables/FORMAT.md; this file follows it section by section.
 *
 * Loading reads the file once, line by line, and keeps a sorted index of the
 * symbols as it goes, so that a duplicate is reported at its own line and the
 * first error of a file is always the one reported. The loaded table is
 * immutable: entries sorted by symbol for binary search, plus the file order
 * for enumeration. */
#include "internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>

/* Documented in lang_tables/FORMAT.md. */
#define LANG_MAX_ENTRIES 1024
#define LANG_FORMAT_MIN 1
#define LANG_FORMAT_MAX EMOLIP_LANG_FORMAT_VERSION

/* ------------------------------------------------------------------------ */
/* Symbols                                                                  */
/* ------------------------------------------------------------------------ */

static unsigned ascii_lower(unsigned c)
{
    return c >= 'A' && c <= 'Z' ? c + ('a' - 'A') : c;
}

/* Byte order of two symbols, ASCII letters folded to lower case if fold. */
static int symbol_cmp(const char *a, const char *b, int fold)
{
    for (;; a++, b++) {
        unsigned ca = (unsigned char)*a, cb = (unsigned char)*b;
        if (fold) {
            ca = ascii_lower(ca);
            cb = ascii_lower(cb);
        }
        if (ca != cb)
            return ca < cb ? -1 : 1;
        if (ca == 0)
            return 0;
    }
}

static int hex_digit(int c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

/* Finds a symbol in the table: its index in lang->entries, or -1. */
static int table_find(const emolip_lang *lang, const char *symbol)
{
    int lo = 0, hi = lang->nentries - 1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;
        int c = symbol_cmp(symbol, lang->entries[mid].symbol, lang->fold_case);
        if (c == 0)
            return mid;
        if (c < 0)
            hi = mid - 1;
        else
            lo = mid + 1;
    }
    return -1;
}

/* ------------------------------------------------------------------------ */
/* The parser                                                               */
/* ------------------------------------------------------------------------ */

typedef struct parser {
    emo_lines r;
    char *err;
    size_t errcap;
    /* header */
    char name[EMO_MAX_NAME];
    char phoneset[sizeof(((emolip_lang *)0)->phoneset)];
    int version;
    int name_line, phoneset_line, fold_line, strip_line, default_line;
    int marks_line, alias_line;
    int fold_case, strip_stress, marks;
    char default_symbol[EMOLIP_MAX_SYMBOL];
    /* entries in file order, the line of each, and their file indexes in
     * symbol order */
    emo_entry *ent;
    int *line;
    int *sorted;
    int n, cap;
} parser;

/* "source:line: message" for the current line (emo_fail). */
#define fail(p, status, ...) emo_fail(&(p)->r, (p)->err, (p)->errcap, status, __VA_ARGS__)

/* Decodes a symbol token: "\xHH" (HH two hex digits, 21 to 7e) stands for
 * that byte, everything else for itself. */
static int decode_symbol(parser *p, const char *tok, char out[EMOLIP_MAX_SYMBOL])
{
    size_t n = 0;
    for (const char *s = tok; *s;) {
        int c = (unsigned char)*s;
        int h1, h2;
        if (c == '\\' && s[1] == 'x' && (h1 = hex_digit(s[2])) >= 0 &&
            (h2 = hex_digit(s[3])) >= 0) {
            c = h1 * 16 + h2;
            if (c < 0x21 || c > 0x7e)
                return fail(p, EMOLIP_ERR_PARSE,
                            "symbol '%s': escape '\\x%c%c' is not a printable "
                            "ASCII character (\\x21 to \\x7e)",
                            tok, s[2], s[3]);
            s += 4;
        } else {
            s++;
        }
        if (n + 1 >= EMOLIP_MAX_SYMBOL)
            return fail(p, EMOLIP_ERR_LIMIT, "symbol '%.40s%s' is longer than %d bytes",
                        tok, strlen(tok) > 40 ? "..." : "", EMOLIP_MAX_SYMBOL - 1);
        out[n++] = (char)c;
    }
    out[n] = '\0';
    return EMOLIP_OK;
}

/* Parses "yes" or "no" into *out. */
static int parse_yes_no(parser *p, int *out)
{
    if (p->r.ntok != 2)
        return fail(p, EMOLIP_ERR_PARSE, "expected '%s yes' or '%s no'",
                    p->r.tok[0], p->r.tok[0]);
    if (strcmp(p->r.tok[1], "yes") == 0)
        *out = 1;
    else if (strcmp(p->r.tok[1], "no") == 0)
        *out = 0;
    else
        return fail(p, EMOLIP_ERR_PARSE, "%s: expected yes or no, not '%s'",
                    p->r.tok[0], p->r.tok[1]);
    return EMOLIP_OK;
}

/* The first line: "emolip-lang VERSION". */
static int parse_version(parser *p)
{
    long v;
    if (strcmp(p->r.tok[0], "emolip-lang") != 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "not a language table: expected 'emolip-lang %d' first, "
                    "found '%s'",
                    LANG_FORMAT_MAX, p->r.tok[0]);
    if (p->r.ntok != 2 || emo_parse_int(p->r.tok[1], &v) != 0)
        return fail(p, EMOLIP_ERR_PARSE, "expected 'emolip-lang %d'",
                    LANG_FORMAT_MAX);
    if (v < LANG_FORMAT_MIN || v > LANG_FORMAT_MAX)
        return fail(p, EMOLIP_ERR_VERSION,
                    "unsupported language table format version %ld (this "
                    "library reads %d to %d)",
                    v, LANG_FORMAT_MIN, LANG_FORMAT_MAX);
    p->version = (int)v;
    return EMOLIP_OK;
}

static int once(parser *p, int *seen_line)
{
    if (*seen_line)
        return fail(p, EMOLIP_ERR_PARSE, "'%s' given twice (first at line %d)",
                    p->r.tok[0], *seen_line);
    *seen_line = p->r.line;
    return EMOLIP_OK;
}

/* Whether the first word of a line is a directive's (asked of every line:
 * a word whose first byte is no directive's is passed without a call). */
static int is_directive(const char *kw)
{
    static const char *const words[] = {"emolip-lang", "name",    "phoneset", "fold-case",
                                        "strip-stress", "default", "marks",    "alias"};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        if (kw[0] == words[i][0] && strcmp(kw, words[i]) == 0)
            return 1;
    return 0;
}

/* A header line. Returns 1 if the line is not a directive (an entry). */
static int parse_directive(parser *p)
{
    const char *kw = p->r.tok[0];
    int rc;
    if (!is_directive(kw))
        return 1;
    if (p->version < 2 && (strcmp(kw, "marks") == 0 || strcmp(kw, "alias") == 0))
        return fail(p, EMOLIP_ERR_PARSE,
                    "'%s' is a line of format version 2: the table starts with "
                    "'emolip-lang 1' (write 'emolip-lang 2')",
                    kw);
    if (p->n > 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "'%s' must come before the first entry (line %d)", kw,
                    p->line[0]);
    if (strcmp(kw, "emolip-lang") == 0)
        return fail(p, EMOLIP_ERR_PARSE, "'emolip-lang' may only be the first line");

    if (strcmp(kw, "name") == 0) {
        if ((rc = once(p, &p->name_line)) != 0)
            return rc;
        if (p->r.ntok != 2)
            return fail(p, EMOLIP_ERR_PARSE, "expected 'name NAME' (one word)");
        if (strlen(p->r.tok[1]) >= sizeof p->name)
            return fail(p, EMOLIP_ERR_LIMIT, "name '%.40s%s' is longer than %d bytes",
                        p->r.tok[1], strlen(p->r.tok[1]) > 40 ? "..." : "",
                        (int)sizeof p->name - 1);
        emo_strlcpy(p->name, p->r.tok[1], sizeof p->name);
        return EMOLIP_OK;
    }
    if (strcmp(kw, "phoneset") == 0) {
        if ((rc = once(p, &p->phoneset_line)) != 0)
            return rc;
        if (p->r.ntok < 2)
            return fail(p, EMOLIP_ERR_PARSE, "expected 'phoneset DESCRIPTION'");
        size_t len = 0;
        for (int i = 1; i < p->r.ntok; i++) {
            size_t k = strlen(p->r.tok[i]);
            if (len + (i > 1) + k >= sizeof p->phoneset)
                return fail(p, EMOLIP_ERR_LIMIT,
                            "phoneset description longer than %d bytes",
                            (int)sizeof p->phoneset - 1);
            if (i > 1)
                p->phoneset[len++] = ' ';
            memcpy(p->phoneset + len, p->r.tok[i], k);
            len += k;
        }
        p->phoneset[len] = '\0';
        return EMOLIP_OK;
    }
    if (strcmp(kw, "fold-case") == 0) {
        if ((rc = once(p, &p->fold_line)) != 0)
            return rc;
        return parse_yes_no(p, &p->fold_case);
    }
    if (strcmp(kw, "strip-stress") == 0) {
        if ((rc = once(p, &p->strip_line)) != 0)
            return rc;
        return parse_yes_no(p, &p->strip_stress);
    }
    if (strcmp(kw, "marks") == 0) {
        static const char *const rules[] = {"none", "ipa", "xsampa"};
        if ((rc = once(p, &p->marks_line)) != 0)
            return rc;
        if (p->r.ntok != 2)
            return fail(p, EMOLIP_ERR_PARSE, "expected 'marks none', 'marks ipa' or "
                        "'marks xsampa'");
        for (int i = 0; i < 3; i++)
            if (strcmp(p->r.tok[1], rules[i]) == 0) {
                p->marks = i;
                return EMOLIP_OK;
            }
        return fail(p, EMOLIP_ERR_PARSE, "marks: expected none, ipa or xsampa, not '%s'",
                    p->r.tok[1]);
    }
    if (strcmp(kw, "alias") == 0) {
        if ((rc = once(p, &p->alias_line)) != 0)
            return rc;
        if (p->r.ntok < 2)
            return fail(p, EMOLIP_ERR_PARSE, "expected 'alias NAME [NAME ...]'");
        for (int i = 1; i < p->r.ntok; i++)
            if (strlen(p->r.tok[i]) >= EMO_MAX_NAME)
                return fail(p, EMOLIP_ERR_LIMIT, "alias '%.40s%s' is longer than %d bytes",
                            p->r.tok[i], strlen(p->r.tok[i]) > 40 ? "..." : "",
                            EMO_MAX_NAME - 1);
        return EMOLIP_OK; /* only the data search reads aliases (data_files.c) */
    }
    /* default */
    if ((rc = once(p, &p->default_line)) != 0)
        return rc;
    if (p->r.ntok != 2)
        return fail(p, EMOLIP_ERR_PARSE, "expected 'default SYMBOL'");
    return decode_symbol(p, p->r.tok[1], p->default_symbol);
}

/* ---- entries ---- */

enum feature_key {
    KEY_HEIGHT,
    KEY_BACK,
    KEY_ROUND,
    KEY_NASAL,
    KEY_PLACE,
    KEY_MANNER,
    KEY_VOICE,
    KEY_STRESS,
    KEY_SPLIT,
    KEY_COUNT_
};

static const struct {
    const char *name;
    unsigned kinds;   /* bit (1 << emolip_kind) for each kind that takes it */
    int per_part;     /* a value for each viseme part, comma-separated */
} feature_keys[KEY_COUNT_] = {
    {"height", 1u << EMOLIP_KIND_VOWEL, 1},
    {"back", 1u << EMOLIP_KIND_VOWEL, 1},
    {"round", 1u << EMOLIP_KIND_VOWEL | 1u << EMOLIP_KIND_CONSONANT, 1},
    {"nasal", 1u << EMOLIP_KIND_VOWEL, 1},
    {"place", 1u << EMOLIP_KIND_CONSONANT, 1},
    {"manner", 1u << EMOLIP_KIND_CONSONANT, 1},
    {"voice", 1u << EMOLIP_KIND_CONSONANT, 1},
    {"stress", 1u << EMOLIP_KIND_VOWEL, 0},
    {"split", 1u << EMOLIP_KIND_VOWEL | 1u << EMOLIP_KIND_CONSONANT, 0},
};

static const char *const kind_names[] = {"pause", "vowel", "consonant"};

static int parse_bit(parser *p, const char *sym, const char *key, const char *v,
                     int *out)
{
    if (strcmp(v, "0") == 0)
        *out = 0;
    else if (strcmp(v, "1") == 0)
        *out = 1;
    else
        return fail(p, EMOLIP_ERR_PARSE, "entry '%s': %s must be 0 or 1, not '%s'",
                    sym, key, v);
    return EMOLIP_OK;
}

/* Vowel height or backness: a name, or a number in [0, 1]. */
static int parse_scale(parser *p, const char *sym, int key, const char *v,
                       double *out)
{
    int bad = key == KEY_HEIGHT ? emo_height_parse(v, out) : emo_back_parse(v, out);
    if (bad == 0)
        return EMOLIP_OK;
    double x;
    if (emo_parse_double(v, &x) == 0)
        return fail(p, EMOLIP_ERR_RANGE, "entry '%s': %s %s is outside [0, 1]", sym,
                    feature_keys[key].name, v);
    return fail(p, EMOLIP_ERR_PARSE,
                key == KEY_HEIGHT
                    ? "entry '%s': unknown height '%s' (expected close, near-close, "
                      "close-mid, mid, open-mid, near-open, open or a number from "
                      "0 to 1)"
                    : "entry '%s': unknown back '%s' (expected front, near-front, "
                      "central, near-back, back or a number from 0 to 1)",
                sym, v);
}

/* One value of a per-part feature into f. */
static int parse_part_value(parser *p, const char *sym, int key, const char *v,
                            emo_features *f)
{
    switch (key) {
    case KEY_HEIGHT:
        return parse_scale(p, sym, key, v, &f->height);
    case KEY_BACK:
        return parse_scale(p, sym, key, v, &f->back);
    case KEY_ROUND:
        return parse_bit(p, sym, "round", v, &f->round);
    case KEY_NASAL:
        return parse_bit(p, sym, "nasal", v, &f->nasal);
    case KEY_VOICE:
        return parse_bit(p, sym, "voice", v, &f->voice);
    case KEY_PLACE:
        if ((f->place = emo_place_parse(v)) < 0)
            return fail(p, EMOLIP_ERR_PARSE,
                        "entry '%s': unknown place '%s' (expected bilabial, "
                        "labiodental, dental, alveolar, postalveolar, retroflex, "
                        "palatal, velar, uvular, glottal or labiovelar)",
                        sym, v);
        return EMOLIP_OK;
    default: /* KEY_MANNER */
        if ((f->manner = emo_manner_parse(v)) < 0)
            return fail(p, EMOLIP_ERR_PARSE,
                        "entry '%s': unknown manner '%s' (expected stop, nasal, "
                        "fricative, affricate, approximant, lateral, trill or tap)",
                        sym, v);
        return EMOLIP_OK;
    }
}

/* A "key=value" field of entry e (its kind and visemes already known). */
static int parse_field(parser *p, emo_entry *e, const char *sym, const char *tok,
                       unsigned *given)
{
    const char *eq = strchr(tok, '=');
    if (!eq || eq == tok)
        return fail(p, EMOLIP_ERR_PARSE, "entry '%s': expected key=value, found '%s'",
                    sym, tok);
    size_t klen = (size_t)(eq - tok);
    const char *val = eq + 1;
    int key = -1;
    for (int k = 0; k < KEY_COUNT_ && key < 0; k++) {
        const char *name = feature_keys[k].name;
        if (name[0] == tok[0] && strncmp(name, tok, klen) == 0 && name[klen] == '\0')
            key = k;
    }
    if (key < 0 || !(feature_keys[key].kinds & (1u << e->kind))) {
        static const char *const expected[] = {
            "a pause takes none",
            "a vowel takes height, back, round, nasal, stress and split",
            "a consonant takes place, manner, voice, round and split"};
        return fail(p, EMOLIP_ERR_PARSE,
                    "entry '%s': unknown feature key '%.*s' for a %s (%s)", sym,
                    (int)klen, tok, kind_names[e->kind], expected[e->kind]);
    }
    if (*given & (1u << key))
        return fail(p, EMOLIP_ERR_PARSE, "entry '%s': %s given twice", sym,
                    feature_keys[key].name);
    *given |= 1u << key;
    if (!*val)
        return fail(p, EMOLIP_ERR_PARSE, "entry '%s': %s= has no value", sym,
                    feature_keys[key].name);

    if (key == KEY_STRESS)
        return parse_bit(p, sym, "stress", val, &e->stress);
    if (key == KEY_SPLIT) {
        double s;
        if (e->nvisemes != 2)
            return fail(p, EMOLIP_ERR_PARSE,
                        "entry '%s': split= needs two visemes joined with '+'", sym);
        if (emo_parse_double(val, &s) != 0)
            return fail(p, EMOLIP_ERR_PARSE, "entry '%s': split '%s' is not a number",
                        sym, val);
        if (!(s > 0.0 && s < 1.0))
            return fail(p, EMOLIP_ERR_RANGE,
                        "entry '%s': split %s is outside (0, 1)", sym, val);
        e->split = s;
        return EMOLIP_OK;
    }

    /* per-part: one value for every part, or one value per part */
    int nparts = e->nvisemes;
    char part[2][64];
    int nval = 0;
    for (const char *s = val;;) {
        const char *comma = strchr(s, ',');
        size_t len = comma ? (size_t)(comma - s) : strlen(s);
        if (nval == 2 || len == 0)
            return fail(p, EMOLIP_ERR_PARSE,
                        "entry '%s': %s=%s: give one value, or one per viseme "
                        "separated by a comma",
                        sym, feature_keys[key].name, val);
        if (len >= sizeof part[0])
            return fail(p, EMOLIP_ERR_PARSE, "entry '%s': %s value '%.*s' is too long",
                        sym, feature_keys[key].name, (int)len, s);
        memcpy(part[nval], s, len);
        part[nval][len] = '\0';
        nval++;
        if (!comma)
            break;
        s = comma + 1;
    }
    if (nval != 1 && nval != nparts)
        return fail(p, EMOLIP_ERR_PARSE,
                    "entry '%s': %s=%s gives %d values for %d viseme%s", sym,
                    feature_keys[key].name, val, nval, nparts, nparts == 1 ? "" : "s");
    for (int i = 0; i < nparts; i++) {
        int rc = parse_part_value(p, sym, key, part[nval == 1 ? 0 : i], &e->feat[i]);
        if (rc != 0)
            return rc;
    }
    return EMOLIP_OK;
}

/* The VISEMES field: '-', or one or two names (or '?') joined with '+'. */
static int parse_visemes(parser *p, emo_entry *e, const char *sym, const char *v)
{
    if (e->kind == EMOLIP_KIND_PAUSE) {
        if (strcmp(v, "-") != 0)
            return fail(p, EMOLIP_ERR_PARSE,
                        "entry '%s': a pause takes '-' for its visemes, not '%s'",
                        sym, v);
        e->nvisemes = 0;
        return EMOLIP_OK;
    }
    if (strcmp(v, "-") == 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "entry '%s': '-' is for pauses; a %s needs a viseme name or '?'",
                    sym, kind_names[e->kind]);
    const char *plus = strchr(v, '+');
    if (plus && strchr(plus + 1, '+'))
        return fail(p, EMOLIP_ERR_PARSE, "entry '%s': '%s': at most two visemes",
                    sym, v);
    size_t len[2];
    const char *start[2] = {v, plus ? plus + 1 : NULL};
    len[0] = plus ? (size_t)(plus - v) : strlen(v);
    len[1] = plus ? strlen(plus + 1) : 0;
    e->nvisemes = plus ? 2 : 1;
    for (int i = 0; i < e->nvisemes; i++) {
        if (len[i] == 0)
            return fail(p, EMOLIP_ERR_PARSE, "entry '%s': empty viseme name in '%s'",
                        sym, v);
        if (len[i] >= EMO_MAX_NAME)
            return fail(p, EMOLIP_ERR_LIMIT,
                        "entry '%s': viseme name '%.*s' is longer than %d bytes", sym,
                        (int)len[i], start[i], EMO_MAX_NAME - 1);
        memcpy(e->viseme[i], start[i], len[i]);
        e->viseme[i][len[i]] = '\0';
    }
    return EMOLIP_OK;
}

/* Checks that every part has the features its kind needs, and fills the
 * optional ones with their defaults. */
static int check_features(parser *p, emo_entry *e, const char *sym)
{
    for (int i = 0; i < e->nvisemes; i++) {
        emo_features *f = &e->feat[i];
        const char *missing = NULL;
        if (e->kind == EMOLIP_KIND_VOWEL) {
            if (f->height < 0)
                missing = "height";
            else if (f->back < 0)
                missing = "back";
            else if (f->round < 0)
                missing = "round";
            if (f->nasal < 0)
                f->nasal = 0;
        } else {
            if (f->place < 0)
                missing = "place";
            else if (f->manner < 0)
                missing = "manner";
            else if (f->voice < 0)
                missing = "voice";
            if (f->round < 0)
                f->round = 0;
        }
        if (missing)
            return fail(p, EMOLIP_ERR_PARSE,
                        e->kind == EMOLIP_KIND_VOWEL
                            ? "entry '%s': vowel without %s= (a vowel needs height, "
                              "back and round)"
                            : "entry '%s': consonant without %s= (a consonant needs "
                              "place, manner and voice)",
                        sym, missing);
    }
    return EMOLIP_OK;
}

static void features_unset(emo_features *f, int kind)
{
    f->kind = kind;
    f->height = -1.0;
    f->back = -1.0;
    f->round = -1;
    f->nasal = -1;
    f->place = -1;
    f->manner = -1;
    f->voice = -1;
}

/* Makes room for one more entry. */
static int grow(parser *p)
{
    if (p->n < p->cap)
        return EMOLIP_OK;
    if (p->n >= LANG_MAX_ENTRIES)
        return fail(p, EMOLIP_ERR_LIMIT, "more than %d entries", LANG_MAX_ENTRIES);
    int ncap = p->cap ? p->cap * 2 : 64;
    if (ncap > LANG_MAX_ENTRIES)
        ncap = LANG_MAX_ENTRIES;
    emo_entry *ent = realloc(p->ent, (size_t)ncap * sizeof *ent);
    if (ent)
        p->ent = ent;
    int *line = realloc(p->line, (size_t)ncap * sizeof *line);
    if (line)
        p->line = line;
    int *sorted = realloc(p->sorted, (size_t)ncap * sizeof *sorted);
    if (sorted)
        p->sorted = sorted;
    if (!ent || !line || !sorted)
        return fail(p, EMOLIP_ERR_NOMEM, "out of memory");
    p->cap = ncap;
    return EMOLIP_OK;
}

/* An entry line: SYMBOL KIND VISEMES [key=value ...]. */
static int parse_entry(parser *p)
{
    int rc;
    const char *sym = p->r.tok[0];
    if (p->n == 0) {
        if (!p->name_line)
            return fail(p, EMOLIP_ERR_PARSE,
                        "missing 'name' line (it comes before the first entry)");
        if (!p->default_line)
            return fail(p, EMOLIP_ERR_PARSE,
                        "missing 'default' line (it comes before the first entry)");
    }
    if (p->r.ntok < 2)
        return fail(p, EMOLIP_ERR_PARSE,
                    "entry '%s': expected 'SYMBOL KIND VISEMES [key=value ...]'", sym);
    if ((rc = grow(p)) != 0)
        return rc;

    emo_entry *e = &p->ent[p->n];
    memset(e, 0, sizeof *e);
    if ((rc = decode_symbol(p, sym, e->symbol)) != 0)
        return rc;

    e->kind = -1;
    for (int k = 0; k < 3; k++)
        if (strcmp(p->r.tok[1], kind_names[k]) == 0)
            e->kind = k;
    if (e->kind < 0)
        return fail(p, EMOLIP_ERR_PARSE,
                    "entry '%s': unknown kind '%s' (expected vowel, consonant or "
                    "pause)",
                    sym, p->r.tok[1]);
    if (p->r.ntok < 3)
        return fail(p, EMOLIP_ERR_PARSE,
                    "entry '%s': expected 'SYMBOL KIND VISEMES [key=value ...]'", sym);
    if ((rc = parse_visemes(p, e, sym, p->r.tok[2])) != 0)
        return rc;

    features_unset(&e->feat[0], e->kind);
    features_unset(&e->feat[1], e->kind);
    e->stress = -1;
    e->split = e->nvisemes == 2 ? 0.5 : 1.0;
    unsigned given = 0;
    for (int i = 3; i < p->r.ntok; i++)
        if ((rc = parse_field(p, e, sym, p->r.tok[i], &given)) != 0)
            return rc;
    if (e->kind != EMOLIP_KIND_PAUSE && (rc = check_features(p, e, sym)) != 0)
        return rc;

    /* insert into the symbol order, rejecting a duplicate */
    int lo = 0, hi = p->n - 1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;
        int j = p->sorted[mid];
        int c = symbol_cmp(e->symbol, p->ent[j].symbol, p->fold_case);
        if (c == 0) {
            if (strcmp(e->symbol, p->ent[j].symbol) != 0)
                return fail(p, EMOLIP_ERR_PARSE,
                            "duplicate symbol '%s': line %d has '%s' and the table "
                            "folds case",
                            sym, p->line[j], p->ent[j].symbol);
            return fail(p, EMOLIP_ERR_PARSE, "duplicate symbol '%s' (first at line %d)",
                        sym, p->line[j]);
        }
        if (c < 0)
            hi = mid - 1;
        else
            lo = mid + 1;
    }
    memmove(p->sorted + lo + 1, p->sorted + lo, (size_t)(p->n - lo) * sizeof(int));
    p->sorted[lo] = p->n;
    p->line[p->n] = p->r.line;
    p->n++;
    return EMOLIP_OK;
}

static int parse(parser *p)
{
    int rc = emo_lines_next(&p->r, p->err, p->errcap);
    if (rc < 0)
        return rc;
    if (rc == 0) /* nothing but blanks and comments: point at the start */
        return emo_err(p->err, p->errcap, EMOLIP_ERR_PARSE,
                       "%s:1: empty file: expected 'emolip-lang %d'", p->r.source,
                       LANG_FORMAT_MAX);
    if ((rc = parse_version(p)) != 0)
        return rc;
    while ((rc = emo_lines_next(&p->r, p->err, p->errcap)) > 0) {
        rc = parse_directive(p);
        if (rc == 1)
            rc = parse_entry(p);
        if (rc != 0)
            return rc;
    }
    if (rc < 0)
        return rc;
    if (p->n == 0) {
        if (!p->name_line)
            return fail(p, EMOLIP_ERR_PARSE, "missing 'name' line");
        if (!p->default_line)
            return fail(p, EMOLIP_ERR_PARSE, "missing 'default' line");
        return fail(p, EMOLIP_ERR_PARSE, "the table has no entries");
    }
    return EMOLIP_OK;
}

/* Moves the parsed entries into a new table. */
static int build(parser *p, emolip_lang **out)
{
    emolip_lang *lang = calloc(1, sizeof *lang);
    if (!lang)
        return fail(p, EMOLIP_ERR_NOMEM, "out of memory");
    lang->entries = malloc((size_t)p->n * sizeof *lang->entries);
    lang->file_order = malloc((size_t)p->n * sizeof *lang->file_order);
    if (!lang->entries || !lang->file_order) {
        emolip_lang_free(lang);
        return fail(p, EMOLIP_ERR_NOMEM, "out of memory");
    }
    for (int k = 0; k < p->n; k++) {
        lang->entries[k] = p->ent[p->sorted[k]];
        lang->file_order[p->sorted[k]] = k;
    }
    lang->nentries = p->n;
    lang->pause_entry = -1;
    for (int i = 0; i < p->n && lang->pause_entry < 0; i++)
        if (lang->entries[lang->file_order[i]].kind == EMOLIP_KIND_PAUSE)
            lang->pause_entry = lang->file_order[i];
    lang->fold_case = p->fold_case;
    lang->strip_stress = p->strip_stress;
    lang->marks = p->marks;
    emo_strlcpy(lang->name, p->name, sizeof lang->name);
    emo_strlcpy(lang->phoneset, p->phoneset, sizeof lang->phoneset);
    lang->default_entry = table_find(lang, p->default_symbol);
    if (lang->default_entry < 0) {
        emolip_lang_free(lang);
        return emo_err(p->err, p->errcap, EMOLIP_ERR_PARSE,
                       "%s:%d: default '%s' is not an entry of the table",
                       p->r.source, p->default_line, p->default_symbol);
    }
    *out = lang;
    return EMOLIP_OK;
}

/* ------------------------------------------------------------------------ */
/* Public: loading                                                          */
/* ------------------------------------------------------------------------ */

int emolip_lang_load_mem(emolip_lang **out, const char *data, size_t len,
                         const char *source_name, char *err, size_t errcap)
{
    if (out)
        *out = NULL;
    int rc0 = emo_load_check(out != NULL, data, len,
                             source_name ? source_name : "<memory>", err, errcap);
    if (rc0 != EMOLIP_OK)
        return rc0;

    parser *p = calloc(1, sizeof *p);
    if (!p)
        return emo_err(err, errcap, EMOLIP_ERR_NOMEM, "out of memory");
    emo_lines_init(&p->r, data, len, source_name);
    p->err = err;
    p->errcap = errcap;
    int rc = parse(p);
    if (rc == EMOLIP_OK)
        rc = build(p, out);
    free(p->ent);
    free(p->line);
    free(p->sorted);
    free(p);
    return rc;
}

static int load_mem(void *out, const char *data, size_t len, const char *source,
                    char *err, size_t errcap)
{
    return emolip_lang_load_mem(out, data, len, source, err, errcap);
}

int emolip_lang_load(emolip_lang **out, const char *path, char *err,
                     size_t errcap)
{
    if (out)
        *out = NULL;
    return emo_load_file(out, out != NULL, path, load_mem, err, errcap);
}

void emolip_lang_free(emolip_lang *lang)
{
    if (!lang)
        return;
    free(lang->entries);
    free(lang->file_order);
    free(lang);
}

/* ------------------------------------------------------------------------ */
/* Public: introspection                                                    */
/* ------------------------------------------------------------------------ */

const char *emolip_lang_name(const emolip_lang *lang)
{
    return lang ? lang->name : NULL;
}

const char *emolip_lang_phoneset(const emolip_lang *lang)
{
    return lang ? lang->phoneset : NULL;
}

int emolip_lang_symbol_count(const emolip_lang *lang)
{
    return lang ? lang->nentries : EMOLIP_ERR_ARG;
}

const char *emolip_lang_symbol(const emolip_lang *lang, int index)
{
    if (!lang || index < 0 || index >= lang->nentries)
        return NULL;
    return lang->entries[lang->file_order[index]].symbol;
}

const char *emolip_lang_pause_symbol(const emolip_lang *lang)
{
    if (!lang)
        return NULL;
    /* found once, when the table was loaded: asked for every phoneme */
    return lang->pause_entry >= 0 ? lang->entries[lang->pause_entry].symbol : NULL;
}

const char *emolip_lang_symbol_for(const emolip_lang *lang, const char *symbol)
{
    if (!lang || !symbol)
        return NULL;
    const char *pause = emolip_lang_pause_symbol(lang);
    if (!pause) /* "" still needs a symbol: "#", which the table then looks up */
        return *symbol ? symbol : "#";
    if (!*symbol)
        return pause;
    if (emo_is_silence(symbol) && table_find(lang, symbol) < 0) {
        /* a silence spelled as another phone set does: "sil" for a table
         * whose pause is "#", unless the table lists the spelling itself
         * (perhaps with a stress digit stripped: never for these) */
        return pause;
    }
    return symbol;
}

/* ------------------------------------------------------------------------ */
/* Public: lookup                                                           */
/* ------------------------------------------------------------------------ */

/* The database viseme for part i of entry e: the viseme the table names, if
 * db has one of that name and of the entry's kind; otherwise the viseme of
 * that kind nearest by features (the first in database order on a tie).
 * Sets *nearest when it falls back; returns -1 if db has no viseme of the
 * kind at all. */
static int resolve_part(const emolip_db *db, const emo_entry *e, int i,
                        int *nearest)
{
    const char *name = e->viseme[i];
    if (strcmp(name, "?") != 0)
        for (int v = 0; v < db->nvisemes; v++)
            if (db->vis[v].kind == e->kind && strcmp(db->vis[v].name, name) == 0)
                return v;
    *nearest = 1;
    int best = -1;
    double best_d = 0.0;
    for (int v = 0; v < db->nvisemes; v++) {
        if (db->vis[v].kind != e->kind)
            continue;
        emo_features f = db->vis[v].feat;
        f.kind = db->vis[v].kind;
        double d = emo_feature_distance(&e->feat[i], &f);
        if (best < 0 || d < best_d) {
            best = v;
            best_d = d;
        }
    }
    return best;
}

/* ---- marks (lang_tables/FORMAT.md, "Marks") ---- */

static size_t utf8_len(unsigned char c)
{
    return c < 0x80 ? 1 : c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
}

static unsigned long utf8_code(const unsigned char *s, size_t n)
{
    unsigned long v = n == 1 ? s[0] : s[0] & (0x7Fu >> n);
    for (size_t i = 1; i < n; i++)
        v = v << 6 | (s[i] & 0x3Fu);
    return v;
}

/* IPA marks that change a sound without moving it to another viseme:
 * length and stress (U+02D0, U+02C8 ...), the other modifier letters
 * (aspiration, palatalisation, labialisation, tone letters), combining
 * diacritics and tie bars, superscripts, and the ASCII stand-ins for
 * them that transcriptions use (digits for tones, ':' for length, "'" and
 * '"' for stress, eSpeak NG's '-', '#', '`', '^', '=', '~', '!'). */
static int ipa_mark(unsigned long c)
{
    return (c >= 0x0300 && c <= 0x036F) || (c >= 0x02B0 && c <= 0x02FF) ||
           (c >= 0x1AB0 && c <= 0x1AFF) || (c >= 0x1DC0 && c <= 0x1DFF) ||
           (c >= 0x1D2C && c <= 0x1D6A) || (c >= 0x2070 && c <= 0x209F) ||
           (c >= '0' && c <= '9') || (c < 0x80 && c && strchr("-#.`^\":',!=~", (int)c));
}

/* One unit of a symbol: a character and the marks after it. */
typedef struct unit {
    size_t start, len;
} unit;

#define MAX_UNITS 16

/* Splits symbol into its units without marks, by rule: under ipa, every
 * character that is not a mark; under xsampa, a character with the '\'
 * or '`' that ends it (r\, 3`), dropping '_' and the character after it
 * (diacritics: t_h, n_0), the length, stress and syllable marks (: " % '
 * . = ~ -) and the tie ')'. A letter doubled (a geminate) counts once.
 * Sets *stressed when a stress mark was dropped. Returns the count. */
static size_t split_units(int rule, const char *symbol, unit *u, int *stressed)
{
    const unsigned char *s = (const unsigned char *)symbol;
    size_t n = 0, total = strlen(symbol);
    *stressed = 0;
    for (size_t i = 0; i < total && n < MAX_UNITS;) {
        size_t k = utf8_len(s[i]);
        if (i + k > total)
            break;
        unsigned long c = utf8_code(s + i, k);
        size_t len = k;
        int mark;
        if (rule == EMO_MARKS_IPA) {
            mark = ipa_mark(c);
            if (c == 0x02C8 || c == 0x02CC || c == '\'' || c == '"')
                *stressed |= mark;
        } else {
            if (c == '_') { /* a diacritic: '_' and its character */
                i++;
                if (i < total) {
                    size_t d = utf8_len(s[i]);
                    i += i + d <= total ? d : total - i;
                }
                if (i < total && s[i] == '\\')
                    i++;
                continue;
            }
            mark = c < 0x80 && strchr(":\"%'.=~-)", (int)c) != NULL;
            if (c == '"' || c == '%')
                *stressed = 1;
            while (!mark && i + len < total && (s[i + len] == '\\' || s[i + len] == '`'))
                len++;
        }
        if (!mark) {
            int doubled = n > 0 && u[n - 1].len == len &&
                          memcmp(s + u[n - 1].start, s + i, len) == 0;
            if (!doubled) {
                u[n].start = i;
                u[n].len = len;
                n++;
            }
        }
        i += len;
    }
    return n;
}

/* How a symbol was found (the choice of a table counts only the first
 * three as known). */
enum { FOUND_AS_WRITTEN, FOUND_DIGIT, FOUND_MARKS, FOUND_PREFIX, FOUND_NOT };

/* Finds symbol as written (folding case as the table says), then without
 * a stress digit (strip-stress), then under the table's marks rule:
 * without its marks, then as its first two units, then its first. Returns
 * the entry and how; *digit_stress is the stress a digit or a mark gave
 * (-1 for none). */
static int find_entry(const emolip_lang *lang, const char *symbol, int *how,
                      int *digit_stress)
{
    *digit_stress = -1;
    *how = FOUND_AS_WRITTEN;
    int idx = table_find(lang, symbol);
    if (idx >= 0)
        return idx;
    size_t n = strlen(symbol);
    if (lang->strip_stress && n >= 2 && n <= EMOLIP_MAX_SYMBOL &&
        symbol[n - 1] >= '0' && symbol[n - 1] <= '2') {
        char base[EMOLIP_MAX_SYMBOL];
        memcpy(base, symbol, n - 1);
        base[n - 1] = '\0';
        idx = table_find(lang, base);
        if (idx >= 0) {
            *how = FOUND_DIGIT;
            *digit_stress = symbol[n - 1] != '0';
            return idx;
        }
    }
    if (lang->marks == EMO_MARKS_NONE || n >= 4 * EMOLIP_MAX_SYMBOL) {
        *how = FOUND_NOT;
        return -1;
    }
    /* without its stress marks only, so that a listed long vowel is
     * found as itself (ˈaː as aː) */
    char bare[4 * EMOLIP_MAX_SYMBOL];
    size_t nb = 0;
    int had_stress = 0;
    for (size_t i = 0; i < n;) {
        const unsigned char *c = (const unsigned char *)symbol + i;
        size_t k = utf8_len(*c);
        int mark = lang->marks == EMO_MARKS_IPA
                       ? (k == 2 && c[0] == 0xCB && (c[1] == 0x88 || c[1] == 0x8C))
                       : (*c == '"' || *c == '%');
        if (mark)
            had_stress = 1;
        else
            for (size_t j = 0; j < k && i + j < n; j++)
                bare[nb++] = (char)c[j];
        i += k;
    }
    bare[nb] = '\0';
    if (had_stress && nb > 0 && (idx = table_find(lang, bare)) >= 0) {
        *how = FOUND_MARKS;
        *digit_stress = 1;
        return idx;
    }
    unit u[MAX_UNITS];
    int stressed = 0;
    size_t nu = split_units(lang->marks, symbol, u, &stressed);
    size_t first = 0;
    if (nu > 1 && lang->marks == EMO_MARKS_IPA &&
        ((u[0].len == 1 && symbol[u[0].start] == '?') ||
         (u[0].len == 2 && memcmp(symbol + u[0].start, "\xCA\x94", 2) == 0)))
        first = 1; /* a glottal onset before a vowel: ʔa */
    size_t tries[3] = {nu - first, 2, 1};
    for (int t = 0; t < 3 && nu > first; t++) {
        size_t m = tries[t];
        if (m > nu - first || (t > 0 && m >= tries[t - 1]))
            continue;
        char cand[EMOLIP_MAX_SYMBOL];
        size_t pos = 0;
        int fits = 1;
        for (size_t j = first; j < first + m; j++) {
            if (pos + u[j].len >= sizeof cand) {
                fits = 0;
                break;
            }
            memcpy(cand + pos, symbol + u[j].start, u[j].len);
            pos += u[j].len;
        }
        cand[pos] = '\0';
        if (!fits || pos == 0)
            continue;
        idx = table_find(lang, cand);
        if (idx < 0 && lang->strip_stress && pos >= 2 && cand[pos - 1] >= '0' &&
            cand[pos - 1] <= '2') {
            cand[pos - 1] = '\0';
            idx = table_find(lang, cand);
        }
        if (idx >= 0) {
            *how = t == 0 ? FOUND_MARKS : FOUND_PREFIX;
            if (stressed)
                *digit_stress = 1;
            return idx;
        }
    }
    *how = FOUND_NOT;
    return -1;
}

int emolip_lang_match(const emolip_lang *lang, const char *symbol, char *buf,
                      size_t cap, size_t *len)
{
    if (len)
        *len = 0;
    if (cap > 0 && buf)
        buf[0] = '\0';
    if (!lang || !symbol || (cap > 0 && !buf))
        return EMOLIP_ERR_ARG;
    int how, stress;
    int idx = find_entry(lang, symbol, &how, &stress);
    if (idx < 0)
        return EMOLIP_ERR_NOT_FOUND;
    const char *found = lang->entries[idx].symbol;
    size_t n = strlen(found);
    if (len)
        *len = n;
    if (cap > 0) {
        emo_strlcpy(buf, found, cap);
        if (cap <= n)
            return EMOLIP_ERR_BUFFER;
    }
    return EMOLIP_OK;
}

/* Whether symbol carries marks of the table's rule, not only letters: a
 * character outside ASCII under ipa (an ASCII symbol that an IPA table
 * reads only by dropping a digit or a doubled letter, such as Festival's
 * a1 or a made-up zz, is not IPA), one of the marks under xsampa. The
 * choice of a table counts a symbol read by the marks rule as known only
 * then. */
static int marks_evident(int rule, const char *symbol)
{
    for (const unsigned char *c = (const unsigned char *)symbol; *c; c++)
        if (rule == EMO_MARKS_IPA ? *c >= 0x80 : strchr("_:\"%'.=~-)", *c) != NULL)
            return 1;
    return 0;
}

/* What a table makes of one symbol, for the shares below. */
typedef struct share_count {
    size_t sounds, known, exact, silences;
} share_count;

static void share_add(const emolip_lang *lang, const char *sym, size_t times, share_count *c)
{
    int how, stress;
    int idx = find_entry(lang, sym, &how, &stress);
    int is_known = idx >= 0 && (how < FOUND_MARKS ||
                                (how == FOUND_MARKS && marks_evident(lang->marks, sym)));
    if (emo_is_silence(sym)) {
        c->silences += times;
        return;
    }
    c->sounds += times;
    c->known += is_known ? times : 0;
    /* as written: in the table's own letter case */
    c->exact += is_known && strcmp(lang->entries[idx].symbol, sym) == 0 ? times : 0;
}

/* The share of symbols a table knows: for the choice of a table. An
 * utterance repeats a few dozen symbols: each distinct one is looked up
 * once, with its count (a small table of them, made once for all the tables
 * a choice compares; past its room, every symbol one by one). The counts,
 * and so the shares, are the same either way. */
#define SHARE_SLOTS 512

typedef struct share_syms {
    const char *sym[SHARE_SLOTS]; /* NULL: a free slot */
    size_t count[SHARE_SLOTS];
    const char *const *all; /* the symbols as given, when they did not fit */
    size_t n;
    int full;
} share_syms;

static void share_collect(share_syms *s, const char *const *symbols, size_t n)
{
    int used = 0;
    memset(s->sym, 0, sizeof s->sym);
    s->all = symbols;
    s->n = n;
    s->full = 0;
    for (size_t i = 0; i < n; i++) {
        const char *sym = symbols[i];
        if (!sym || !*sym)
            continue;
        uint32_t h = 2166136261u; /* FNV-1a */
        for (const unsigned char *q = (const unsigned char *)sym; *q; q++)
            h = (h ^ *q) * 16777619u;
        size_t k = h & (SHARE_SLOTS - 1);
        while (s->sym[k] && strcmp(s->sym[k], sym) != 0)
            k = (k + 1) & (SHARE_SLOTS - 1);
        if (s->sym[k]) {
            s->count[k]++;
        } else if (used < SHARE_SLOTS / 2) {
            s->sym[k] = sym;
            s->count[k] = 1;
            used++;
        } else {
            s->full = 1; /* too many distinct symbols: one by one */
            return;
        }
    }
}

static double share_of(const emolip_lang *lang, const share_syms *s, double *as_written)
{
    share_count c = {0, 0, 0, 0};
    if (s->full) {
        for (size_t i = 0; i < s->n; i++)
            if (s->all[i] && *s->all[i])
                share_add(lang, s->all[i], 1, &c);
    } else {
        for (size_t k = 0; k < SHARE_SLOTS; k++)
            if (s->sym[k])
                share_add(lang, s->sym[k], s->count[k], &c);
    }
    if (as_written)
        *as_written = c.sounds ? (double)c.exact / (double)c.sounds : 0.0;
    if (c.sounds == 0)
        return c.silences > 0 ? 1.0 : 0.0;
    return (double)c.known / (double)c.sounds;
}

double emo_lang_known_share(const emolip_lang *lang, const char *const *symbols,
                            size_t n, double *as_written)
{
    share_syms s;
    share_collect(&s, symbols, n);
    return share_of(lang, &s, as_written);
}

int emolip_lang_coverage(const emolip_lang *lang, const char *const *symbols, size_t n,
                         double *known_fraction, double *as_written_fraction)
{
    if (known_fraction)
        *known_fraction = 0.0;
    if (as_written_fraction)
        *as_written_fraction = 0.0;
    if (!lang || (n > 0 && !symbols))
        return EMOLIP_ERR_ARG;
    double exact = 0.0, share = emo_lang_known_share(lang, symbols, n, &exact);
    if (known_fraction)
        *known_fraction = share;
    if (as_written_fraction)
        *as_written_fraction = exact;
    return EMOLIP_OK;
}

int emolip_lang_lookup(const emolip_lang *lang, const emolip_db *db,
                       const char *symbol, emolip_lookup *out)
{
    if (!out)
        return EMOLIP_ERR_ARG;
    memset(out, 0, sizeof *out);
    out->viseme[0] = out->viseme[1] = -1;
    out->stress = -1;
    out->split = 1.0;
    if (!lang || !db || !symbol)
        return EMOLIP_ERR_ARG;

    int source = EMOLIP_SOURCE_TABLE;
    int digit_stress = -1, how;
    int idx = find_entry(lang, symbol, &how, &digit_stress);
    if (idx < 0) {
        idx = lang->default_entry;
        source = EMOLIP_SOURCE_UNKNOWN;
        digit_stress = -1;
    } else if (how == FOUND_PREFIX) {
        /* its first two or first unit is a guess: that entry's visemes, but
         * reported as not listed, so that programs warn */
        source = EMOLIP_SOURCE_UNKNOWN;
    }

    const emo_entry *e = &lang->entries[idx];
    out->kind = e->kind;
    out->nvisemes = e->nvisemes;
    out->stress = e->stress;
    if (e->kind == EMOLIP_KIND_VOWEL && digit_stress >= 0)
        out->stress = digit_stress;
    out->split = e->split;
    int nearest = 0;
    for (int i = 0; i < e->nvisemes; i++) {
        out->viseme[i] = resolve_part(db, e, i, &nearest);
        if (out->viseme[i] < 0) {
            out->viseme[0] = out->viseme[1] = -1;
            return EMOLIP_ERR_NOT_FOUND;
        }
    }
    out->source = nearest && source == EMOLIP_SOURCE_TABLE ? EMOLIP_SOURCE_NEAREST
                                                           : source;
    return EMOLIP_OK;
}

/* ------------------------------------------------------------------------ */
/* Public: choosing a table for a language                                  */
/* ------------------------------------------------------------------------ */

/* lang_name itself (rank 0), lang_name-SOMETHING (rank 1), else -1; ASCII
 * case is ignored, as the data search ignores it. */
static int family_rank(const char *table, const char *lang_name)
{
    size_t n = strlen(lang_name);
    for (size_t i = 0; i < n; i++)
        if (!table[i] || ascii_lower((unsigned char)table[i]) !=
                             ascii_lower((unsigned char)lang_name[i]))
            return -1;
    if (table[n] == '\0')
        return 0;
    return table[n] == '-' && table[n + 1] ? 1 : -1;
}

int emolip_lang_choose(const char *lang_name, const char *const *symbols, size_t n,
                       char *buf, size_t cap, double *known_fraction)
{
    if (known_fraction)
        *known_fraction = 0.0;
    if (cap > 0 && buf)
        buf[0] = '\0';
    if (!lang_name || !*lang_name || (n > 0 && !symbols) || (cap > 0 && !buf))
        return EMOLIP_ERR_ARG;
    for (const char *c = lang_name; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') ||
              (*c >= '0' && *c <= '9') || *c == '_' || *c == '-' || *c == '.'))
            return EMOLIP_ERR_ARG;
    size_t len = 0;
    emolip_data_list(EMOLIP_DATA_LANG, NULL, 0, &len);
    char *names = malloc(len + 1);
    if (!names)
        return EMOLIP_ERR_NOMEM;
    if (emolip_data_list(EMOLIP_DATA_LANG, names, len + 1, NULL) != EMOLIP_OK) {
        free(names);
        return EMOLIP_ERR_NOMEM;
    }
    char best[EMO_MAX_NAME * 2] = "";
    double best_share = -1.0, best_exact = -1.0;
    share_syms *syms = malloc(sizeof *syms);
    if (!syms) {
        free(names);
        return EMOLIP_ERR_NOMEM;
    }
    share_collect(syms, symbols, n);
    for (int rank = 0; rank < 2; rank++) {
        for (char *name = names; *name;) {
            char *end = strchr(name, '\n');
            if (end)
                *end = '\0';
            if (family_rank(name, lang_name) == rank && strlen(name) < sizeof best) {
                char path[4096], err[256];
                emolip_lang *lang = NULL;
                if (emolip_data_find(EMOLIP_DATA_LANG, name, path, sizeof path, NULL) ==
                        EMOLIP_OK &&
                    emolip_lang_load(&lang, path, err, sizeof err) == EMOLIP_OK) {
                    double exact = 0.0;
                    double share = share_of(lang, syms, &exact);
                    /* more symbols known; as many, but more of them in the
                     * table's own letter case (SAMPA's V is en-sampa's, not
                     * en's v folded) */
                    if (share > best_share || (share == best_share && exact > best_exact)) {
                        best_share = share;
                        best_exact = exact;
                        emo_strlcpy(best, name, sizeof best);
                    }
                    emolip_lang_free(lang);
                }
            }
            if (!end)
                break;
            *end = '\n';
            name = end + 1;
        }
    }
    free(names);
    free(syms);
    if (best_share < 0.0)
        return EMOLIP_ERR_NOT_FOUND;
    if (known_fraction)
        *known_fraction = best_share;
    size_t blen = strlen(best);
    if (cap > 0) {
        emo_strlcpy(buf, best, cap);
        if (cap <= blen)
            return EMOLIP_ERR_BUFFER;
    }
    return EMOLIP_OK;
}
