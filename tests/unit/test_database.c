/* test_database.c: the .emodb parser and the database accessors.
 *
 * A small but complete database is written by the test itself (vowels a i u,
 * which are also the contexts, consonants b s; every rule; neutral and joy),
 * with target values computed from their indices so that every value read
 * back can be checked exactly. Each malformed input is that text with one
 * mutation; each check names the status, the line and a key phrase. */
#include "check.h"
#include "internal.h"

#include <stdarg.h>

/* ---- a growable string ---- */

typedef struct text {
    char *s;
    size_t len, cap;
} text;

static void text_addf(text *t, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(t->s ? t->s + t->len : NULL, t->s ? t->cap - t->len : 0,
                          fmt, ap);
        va_end(ap);
        if (t->s && (size_t)n < t->cap - t->len) {
            t->len += (size_t)n;
            return;
        }
        t->cap = (t->cap + (size_t)n + 1) * 2;
        t->s = realloc(t->s, t->cap);
        if (!t->s)
            abort();
    }
}

/* ---- the test database ---- */

enum { V_A, V_I, V_U, V_B, V_S, NVIS };
static const char *const vis_names[NVIS] = {"a", "i", "u", "b", "s"};
#define NCTX 3 /* contexts a i u, the visemes 0 1 2 */

/* Target values and times, exact in binary so that text and double agree. */
static double vowel_value(int e, int v, int stress, int lip, int k)
{
    return ((e * 3 + v * 5 + stress * 7 + lip * 11 + k * 13) % 41 - 20) / 4.0;
}

static double vowel_t1(int e, int v, int stress, int lip)
{
    return 0.25 + 0.125 * ((e + v + stress + lip) % 3);
}

static double cons_time(int e, int v, int c, int lip)
{
    return 0.25 * (1 + (e + v + c + lip) % 3);
}

static double cons_value(int e, int v, int c, int lip)
{
    return ((e * 7 + v * 3 + c * 5 + lip * 2) % 33 - 16) / 4.0;
}

static double duration(int e, int v, int slot)
{
    return (8 + v + 2 * slot + e) / 64.0;
}

/* The rules, one line each, in the order written. */
static const char *const rule_lines[] = {
    "steepness 2.5 3.5 4.5 4.5",
    "group bilabial b ULH,LLH 0.35 0.5",
    "group fricative s LW,UP,LP 0.25 0.75",
    "rate 0.3 0.55 0.5 0.7 0.75 0.88 1.0 1.0",
    "rate-floor 0.5",
    "pause-hold 0.06",
    "compress-outer 0.6",
    "compress-inner 0.25",
    "compress-slow 0.5",
    "stretch-thin 0.08",
    "bilabial-protrusion 0.5 1.0",
    "nose-lower 0.15",
    "nostril-spread 0.1",
    "tension-thin 0.12",
    "tension-smooth 0.3",
    "tension-light 0.5",
    "articulation-hypo 0.35",
    "articulation-hyper 0.2",
    "articulation-hyper-open 0.15",
    "fap 4 ULH -1 MNS",
    "fap 5 LLH -1 MNS",
    "fap 6 LW 0.5 MW",
    "fap 63 UP 0.15 ENS",
    "fapu 30 50 51",
};

/* Writes the database with emotions neutral .. nemotions - 1, leaving out
 * the block of viseme skip_v, slot skip_slot of emotion skip_e (-1: none). */
static char *make_db(int nemotions, int skip_e, int skip_v, int skip_slot)
{
    text t = {NULL, 0, 0};
    text_addf(&t, "# a small database for the unit tests\n"
                  "emolip-db 1\n"
                  "name test\n"
                  "provenance Made by test_database.c   # a comment\n"
                  "provenance for the\tunit  tests.\n"
                  "\n"
                  "viseme a vowel height=open back=central round=0 rank=1 "
                  "characteristic=ULH,LLH,JAW\n"
                  "viseme i vowel height=close back=front round=0 nasal=1 rank=3 "
                  "characteristic=LW,LC\n"
                  "viseme u vowel height=0.1 back=back round=1 rank=5 "
                  "characteristic=UP,LP,LW\n"
                  "viseme b consonant place=bilabial manner=stop voice=1\n"
                  "viseme s consonant place=alveolar manner=fricative voice=0 "
                  "round=1\n"
                  "contexts a i u\n");
    for (size_t i = 0; i < sizeof rule_lines / sizeof rule_lines[0]; i++)
        text_addf(&t, "%s\n", rule_lines[i]);
    for (int e = 0; e < nemotions; e++) {
        text_addf(&t, "emotion %s\n", emolip_emotion_id_name(e));
        for (int v = 0; v < NVIS; v++) {
            int vowel = v < NCTX;
            for (int slot = vowel ? 1 : 0; slot >= 0; slot--) {
                if (e == skip_e && v == skip_v && slot == skip_slot)
                    continue;
                if (vowel)
                    text_addf(&t, "vowel %s %s %.17g\n", vis_names[v],
                              slot ? "stressed" : "unstressed", duration(e, v, slot));
                else
                    text_addf(&t, "consonant %s %.17g\n", vis_names[v],
                              duration(e, v, 0));
                for (int lip = 0; lip < EMO_NL; lip++) {
                    text_addf(&t, "%s", emolip_lip_name(lip));
                    if (vowel) {
                        text_addf(&t, " %.17g", vowel_t1(e, v, slot, lip));
                        for (int k = 0; k < 3; k++)
                            text_addf(&t, " %.17g", vowel_value(e, v, slot, lip, k));
                    } else {
                        for (int c = 0; c < NCTX; c++)
                            text_addf(&t, "  %.17g %.17g", cons_time(e, v, c, lip),
                                      cons_value(e, v, c, lip));
                    }
                    text_addf(&t, "\n");
                }
                if (!vowel)
                    break;
            }
        }
    }
    return t.s;
}

static char *good_db(void)
{
    return make_db(2, -1, -1, -1);
}

/* ---- editing the text ---- */

/* The 1-based line of the first occurrence of needle at or after the first
 * occurrence of anchor (NULL: the start). Exits if there is none: a bug in
 * the test itself. */
static const char *find(const char *s, const char *anchor, const char *needle)
{
    const char *from = anchor ? strstr(s, anchor) : s;
    const char *at = from ? strstr(from, needle) : NULL;
    if (!at) {
        fprintf(stderr, "test bug: '%s' not found after '%s'\n", needle,
                anchor ? anchor : "(start)");
        exit(2);
    }
    return at;
}

static int line_at(const char *s, const char *at)
{
    int line = 1;
    for (const char *c = s; c < at; c++)
        line += *c == '\n';
    return line;
}

static int line_of(const char *s, const char *anchor, const char *needle)
{
    return line_at(s, find(s, anchor, needle));
}

/* Number of lines of a text ending in a newline. */
static int line_count(const char *s)
{
    return line_at(s, s + strlen(s)) - 1;
}

/* A new text: s with the first needle after anchor replaced by with. */
static char *replace(const char *s, const char *anchor, const char *needle,
                     const char *with)
{
    const char *at = find(s, anchor, needle);
    text t = {NULL, 0, 0};
    text_addf(&t, "%.*s%s%s", (int)(at - s), s, with, at + strlen(needle));
    return t.s;
}

/* A new text: s without the whole line holding the first needle after
 * anchor. */
static char *drop_line(const char *s, const char *anchor, const char *needle)
{
    const char *at = find(s, anchor, needle);
    const char *start = at, *end = strchr(at, '\n');
    while (start > s && start[-1] != '\n')
        start--;
    text t = {NULL, 0, 0};
    text_addf(&t, "%.*s%s", (int)(start - s), s, end ? end + 1 : "");
    return t.s;
}

/* ---- loading ---- */

static emolip_db *load_ok(const char *s, size_t len, int at)
{
    char err[512] = "x";
    emolip_db *db = NULL;
    int rc = emolip_db_load_mem(&db, s, len, NULL, err, sizeof err);
    CHECK_MSG(rc == EMOLIP_OK && db, "line %d: status %d: %s", at, rc, err);
    CHECK_MSG(err[0] == '\0', "line %d: err not cleared: %s", at, err);
    return db;
}

/* Loads s (which it frees) under source (NULL: "<memory>"), expecting status
 * and "source:line: ...phrase...". at is the caller's line, for messages. */
static void expect_error(char *s, size_t len, const char *source, int status,
                         int line, const char *phrase, int at)
{
    char err[1024] = "";
    char prefix[300];
    int failed = check_failed_;
    emolip_db *db = (emolip_db *)1;
    int rc = emolip_db_load_mem(&db, s, len, source, err, sizeof err);
    snprintf(prefix, sizeof prefix, "%s:%d: ", source ? source : "<memory>", line);
    CHECK_STATUS(rc, status);
    CHECK(db == NULL);
    CHECK_MSG(strncmp(err, prefix, strlen(prefix)) == 0, "\"%s\" does not start with \"%s\"",
              err, prefix);
    CHECK_CONTAINS(err, phrase);
    if (check_failed_ != failed)
        fprintf(stderr, "  (expect_error called at line %d)\n", at);
    free(s);
}

#define EXPECT(s, status, line, phrase) \
    expect_error((s), strlen(s), NULL, (status), (line), (phrase), __LINE__)

/* ---- tests ---- */

static void test_good(void)
{
    char *s = good_db();
    emolip_db *db = load_ok(s, strlen(s), __LINE__);
    free(s);
    if (!db)
        return;
    CHECK(emolip_db_format_version(db) == 1);
    CHECK(strcmp(emolip_db_name(db), "test") == 0);
    CHECK_MSG(strcmp(emolip_db_provenance(db),
                     "Made by test_database.c\nfor the unit  tests.") == 0,
              "[%s]", emolip_db_provenance(db));
    CHECK(emolip_db_has_emotion(db, EMOLIP_EMOTION_NEUTRAL) == 1);
    CHECK(emolip_db_has_emotion(db, EMOLIP_EMOTION_JOY) == 1);
    for (int e = EMOLIP_EMOTION_SURPRISE; e < EMO_NE; e++)
        CHECK(emolip_db_has_emotion(db, e) == 0);
    CHECK(emolip_db_has_emotion(db, -1) == 0);
    CHECK(emolip_db_has_emotion(db, EMO_NE) == 0);

    CHECK(emolip_db_viseme_count(db) == NVIS);
    for (int v = 0; v < NVIS; v++) {
        CHECK(strcmp(emolip_db_viseme_name(db, v), vis_names[v]) == 0);
        CHECK(emolip_db_viseme_find(db, vis_names[v]) == v);
        CHECK(emolip_db_viseme_kind(db, v) ==
              (v < NCTX ? EMOLIP_KIND_VOWEL : EMOLIP_KIND_CONSONANT));
        CHECK(emolip_db_viseme_points(db, v) == (v < NCTX ? 3 : 1));
        CHECK(db->vis[v].nslots == (v < NCTX ? 2 : NCTX));
        CHECK(db->vis[v].context == (v < NCTX ? v : -1));
    }
    CHECK(emolip_db_viseme_find(db, "S") == EMOLIP_ERR_NOT_FOUND); /* case matters */
    CHECK(emolip_db_viseme_find(db, "x") == EMOLIP_ERR_NOT_FOUND);
    CHECK(emolip_db_context_count(db) == NCTX);
    for (int c = 0; c < NCTX; c++)
        CHECK(emolip_db_context_viseme(db, c) == c);

    /* features */
    const emo_viseme *a = &db->vis[V_A], *i = &db->vis[V_I], *u = &db->vis[V_U];
    CHECK(a->rank == 1 && i->rank == 3 && u->rank == 5);
    CHECK(a->charmask == 0x7);                     /* ULH LLH JAW */
    CHECK(i->charmask == ((1u << 3) | (1u << 6))); /* LW LC */
    CHECK(u->charmask == ((1u << 4) | (1u << 5) | (1u << 3)));
    CHECK(a->feat.kind == EMOLIP_KIND_VOWEL && a->feat.height == 1.0 &&
          a->feat.back == 0.5 && a->feat.round == 0 && a->feat.nasal == 0);
    CHECK(i->feat.height == 0.0 && i->feat.back == 0.0 && i->feat.nasal == 1);
    CHECK(u->feat.height == 0.1 && u->feat.back == 1.0 && u->feat.round == 1);
    const emo_viseme *b = &db->vis[V_B], *sv = &db->vis[V_S];
    CHECK(b->feat.kind == EMOLIP_KIND_CONSONANT && b->feat.place == EMO_PLACE_BILABIAL &&
          b->feat.manner == EMO_MANNER_STOP && b->feat.voice == 1 && b->feat.round == 0);
    CHECK(sv->feat.place == EMO_PLACE_ALVEOLAR &&
          sv->feat.manner == EMO_MANNER_FRICATIVE && sv->feat.voice == 0 &&
          sv->feat.round == 1);
    CHECK(b->rank == 0 && b->charmask == 0);

    /* rules */
    const emo_rules *r = &db->rules;
    CHECK(r->steepness[0] == 2.5 && r->steepness[1] == 3.5 && r->steepness[2] == 4.5 &&
          r->steepness[3] == 4.5);
    CHECK(r->ngroups == 2);
    CHECK(r->group[0].members == (uint64_t)1 << V_B && r->group[0].params == 0x3 &&
          r->group[0].w_vowel == 0.35 && r->group[0].w_cons == 0.5);
    CHECK(r->group[1].members == (uint64_t)1 << V_S && r->group[1].params == 0x38 &&
          r->group[1].w_vowel == 0.25 && r->group[1].w_cons == 0.75);
    CHECK(r->nrate == 4);
    CHECK(r->rate_x[0] == 0.3 && r->rate_y[0] == 0.55 && r->rate_x[3] == 1.0 &&
          r->rate_y[3] == 1.0);
    CHECK(r->rate_floor == 0.5 && r->pause_hold == 0.06);
    CHECK(r->compress_outer == 0.6 && r->compress_inner == 0.25 &&
          r->compress_slow == 0.5);
    CHECK(r->stretch_thin == 0.08 && r->bilabial_protrusion == 0.5 &&
          r->closure_ref == 1.0);
    CHECK(r->nose_lower == 0.15 && r->nostril_spread == 0.1);
    CHECK(r->tension_thin == 0.12 && r->tension_smooth == 0.3 && r->tension_light == 0.5);
    CHECK(r->artic_hypo == 0.35 && r->artic_hyper == 0.2 && r->artic_hyper_open == 0.15);
    CHECK(r->nfapmap == 4);
    CHECK(r->fapmap[0].fap == 4 && r->fapmap[0].lip == EMOLIP_LIP_ULH &&
          r->fapmap[0].coef == -1.0 && r->fapmap[0].unit == 0);
    CHECK(r->fapmap[2].fap == 6 && r->fapmap[2].lip == EMOLIP_LIP_LW &&
          r->fapmap[2].coef == 0.5 && r->fapmap[2].unit == 1);
    CHECK(r->fapmap[3].fap == 63 && r->fapmap[3].unit == 2);
    double mns, mw, ens;
    CHECK_STATUS(emolip_db_default_fapu(db, &mns, &mw, &ens), EMOLIP_OK);
    CHECK(mns == 30.0 && mw == 50.0 && ens == 51.0);

    /* every target and duration, exactly */
    int bad = 0;
    for (int e = 0; e < 2; e++)
        for (int v = 0; v < NVIS; v++)
            for (int slot = 0; slot < (v < NCTX ? 2 : NCTX); slot++) {
                double d;
                CHECK_STATUS(emolip_db_duration(db, e, v, slot, &d), EMOLIP_OK);
                bad += d != duration(e, v, v < NCTX ? slot : 0);
                for (int lip = 0; lip < EMO_NL; lip++)
                    for (int k = 0; k < (v < NCTX ? 3 : 1); k++) {
                        double t, val, want_t, want_v;
                        if (v < NCTX) {
                            double t1 = vowel_t1(e, v, slot, lip);
                            want_t = k == 0 ? t1 : k == 1 ? t1 / 2 : (1 + t1) / 2;
                            want_v = vowel_value(e, v, slot, lip, k);
                        } else {
                            want_t = cons_time(e, v, slot, lip);
                            want_v = cons_value(e, v, slot, lip);
                        }
                        int rc = emolip_db_target(db, e, v, slot, lip, k, &t, &val);
                        bad += rc != EMOLIP_OK || t != want_t || val != want_v;
                    }
            }
    CHECK_MSG(bad == 0, "%d targets or durations differ", bad);

    /* arguments out of range */
    double t, val;
    CHECK_STATUS(emolip_db_target(db, EMOLIP_EMOTION_SURPRISE, 0, 0, 0, 0, &t, &val),
                 EMOLIP_ERR_NOT_FOUND);
    CHECK_STATUS(emolip_db_target(db, 7, 0, 0, 0, 0, &t, &val), EMOLIP_ERR_RANGE);
    CHECK_STATUS(emolip_db_target(db, 0, NVIS, 0, 0, 0, &t, &val), EMOLIP_ERR_RANGE);
    CHECK_STATUS(emolip_db_target(db, 0, -1, 0, 0, 0, &t, &val), EMOLIP_ERR_RANGE);
    CHECK_STATUS(emolip_db_target(db, 0, V_A, 2, 0, 0, &t, &val), EMOLIP_ERR_RANGE);
    CHECK_STATUS(emolip_db_target(db, 0, V_B, NCTX, 0, 0, &t, &val), EMOLIP_ERR_RANGE);
    CHECK_STATUS(emolip_db_target(db, 0, V_B, 0, 0, 1, &t, &val), EMOLIP_ERR_RANGE);
    CHECK_STATUS(emolip_db_target(db, 0, V_A, 0, 0, 3, &t, &val), EMOLIP_ERR_RANGE);
    CHECK_STATUS(emolip_db_target(db, 0, V_A, 0, 7, 0, &t, &val), EMOLIP_ERR_RANGE);
    CHECK_STATUS(emolip_db_target(db, 0, V_A, 0, 0, 0, NULL, &val), EMOLIP_ERR_ARG);
    CHECK_STATUS(emolip_db_target(NULL, 0, 0, 0, 0, 0, &t, &val), EMOLIP_ERR_ARG);
    CHECK_STATUS(emolip_db_duration(db, 0, V_A, 2, &t), EMOLIP_ERR_RANGE);
    CHECK_STATUS(emolip_db_duration(db, 3, V_A, 0, &t), EMOLIP_ERR_NOT_FOUND);
    CHECK_STATUS(emolip_db_duration(db, 0, V_A, 0, NULL), EMOLIP_ERR_ARG);
    CHECK(emolip_db_viseme_kind(db, NVIS) == EMOLIP_ERR_RANGE);
    CHECK(emolip_db_viseme_points(db, -1) == EMOLIP_ERR_RANGE);
    CHECK(emolip_db_viseme_name(db, NVIS) == NULL);
    CHECK(emolip_db_context_viseme(db, NCTX) == EMOLIP_ERR_RANGE);
    CHECK(emolip_db_viseme_find(db, NULL) == EMOLIP_ERR_ARG);
    CHECK_STATUS(emolip_db_default_fapu(db, &mns, NULL, &ens), EMOLIP_ERR_ARG);
    emolip_db_free(db);

    /* NULL handles */
    CHECK(emolip_db_format_version(NULL) == EMOLIP_ERR_ARG);
    CHECK(emolip_db_name(NULL) == NULL && emolip_db_provenance(NULL) == NULL);
    CHECK(emolip_db_viseme_count(NULL) == EMOLIP_ERR_ARG);
    CHECK(emolip_db_context_count(NULL) == EMOLIP_ERR_ARG);
    CHECK(emolip_db_has_emotion(NULL, 0) == 0);
    emolip_db_free(NULL);
}

static void test_encodings(void)
{
    char *s = good_db();
    /* CRLF line endings, a byte-order mark, and both */
    text crlf = {NULL, 0, 0};
    text_addf(&crlf, "%s", "");
    for (const char *c = s; *c; c++)
        text_addf(&crlf, *c == '\n' ? "\r\n" : "%c", *c);
    emolip_db_free(load_ok(crlf.s, crlf.len, __LINE__));
    text bom = {NULL, 0, 0};
    text_addf(&bom, "\xEF\xBB\xBF%s", s);
    emolip_db_free(load_ok(bom.s, bom.len, __LINE__));
    text both = {NULL, 0, 0};
    text_addf(&both, "\xEF\xBB\xBF%s", crlf.s);
    emolip_db *db = load_ok(both.s, both.len, __LINE__);
    if (db)
        CHECK(strcmp(emolip_db_provenance(db),
                     "Made by test_database.c\nfor the unit  tests.") == 0);
    emolip_db_free(db);
    /* a text that is not NUL-terminated: only len bytes are read */
    size_t len = strlen(s);
    char *copy = malloc(len + 5);
    memcpy(copy, s, len);
    memcpy(copy + len, "junk", 5);
    emolip_db_free(load_ok(copy, len, __LINE__));
    free(copy);
    free(crlf.s);
    free(bom.s);
    free(both.s);
    free(s);
}

static void test_arguments(void)
{
    char *s = good_db();
    char err[256];
    emolip_db *db = (emolip_db *)1;
    CHECK_STATUS(emolip_db_load_mem(NULL, s, strlen(s), NULL, err, sizeof err),
                 EMOLIP_ERR_ARG);
    CHECK_STATUS(emolip_db_load_mem(&db, NULL, 10, NULL, err, sizeof err),
                 EMOLIP_ERR_ARG);
    CHECK(db == NULL);
    /* no error buffer at all */
    CHECK_STATUS(emolip_db_load_mem(&db, s, strlen(s), NULL, NULL, 0), EMOLIP_OK);
    emolip_db_free(db);
    CHECK_STATUS(emolip_db_load_mem(&db, "emolip-db 99\n", 13, NULL, NULL, 0),
                 EMOLIP_ERR_VERSION);
    CHECK(db == NULL);
    /* a small buffer holds a truncated, terminated message */
    char small[8];
    memset(small, 'x', sizeof small);
    CHECK_STATUS(emolip_db_load_mem(&db, "emolip-db 99\n", 13, NULL, small, sizeof small),
                 EMOLIP_ERR_VERSION);
    CHECK(memchr(small, '\0', sizeof small) != NULL);
    CHECK(strncmp(small, "<memory", 7) == 0);
    free(s);
}

static void test_format_line(void)
{
    char *g = good_db();
    int first = line_of(g, NULL, "emolip-db 1");
    expect_error(strdup(""), 0, NULL, EMOLIP_ERR_PARSE, 1, "empty file", __LINE__);
    expect_error(NULL, 0, "none.emodb", EMOLIP_ERR_PARSE, 1, "empty file", __LINE__);
    EXPECT(strdup("# only a comment\n\n"), EMOLIP_ERR_PARSE, 2,
           "expected the format line 'emolip-db 1'");
    EXPECT(replace(g, NULL, "emolip-db 1", "emolip-lang 1"), EMOLIP_ERR_PARSE, first,
           "expected the format line 'emolip-db 1', found 'emolip-lang'");
    EXPECT(replace(g, NULL, "emolip-db 1", "emolip-db 99"), EMOLIP_ERR_VERSION, first,
           "unsupported database format version 99 (this library reads 1 to 1)");
    EXPECT(replace(g, NULL, "emolip-db 1", "emolip-db 0"), EMOLIP_ERR_VERSION, first,
           "version 0 (this library reads 1 to 1)");
    EXPECT(replace(g, NULL, "emolip-db 1", "emolip-db one"), EMOLIP_ERR_PARSE, first,
           "'emolip-db': expected one version number, found 'one'");
    EXPECT(replace(g, NULL, "emolip-db 1", "emolip-db"), EMOLIP_ERR_PARSE, first,
           "found 'nothing'");
    /* the format line must come first */
    EXPECT(replace(g, NULL, "emolip-db 1\nname test", "name test\nemolip-db 1"),
           EMOLIP_ERR_PARSE, first, "found 'name'");
    free(g);
}

static void test_text_errors(void)
{
    char *g = good_db();
    int steep = line_of(g, NULL, "steepness");
    /* binary bytes */
    EXPECT(replace(g, NULL, "steepness", "\x01\xff\xfe\nsteepness"), EMOLIP_ERR_PARSE,
           steep, "invalid UTF-8");
    char *nul = replace(g, NULL, "steepness", "X\nsteepness");
    *strchr(nul, 'X') = '\0';
    expect_error(nul, strlen(g) + 2, NULL, EMOLIP_ERR_PARSE, steep, "NUL byte",
                 __LINE__);
    /* an over-long line, even a comment */
    text t = {NULL, 0, 0};
    text_addf(&t, "#");
    for (int i = 0; i < 5000; i++)
        text_addf(&t, "x");
    text_addf(&t, "\nsteepness");
    EXPECT(replace(g, NULL, "steepness", t.s), EMOLIP_ERR_LIMIT, steep,
           "line longer than 4096 bytes");
    free(t.s);
    /* truncated: at a line boundary inside a block, and inside a line */
    const char *cut = find(g, "emotion joy", "vowel u stressed");
    cut = strchr(cut, '\n') + 1;
    char *head = strndup(g, (size_t)(cut - g));
    EXPECT(head, EMOLIP_ERR_PARSE, line_at(g, cut) - 1,
           "joy, vowel 'u' stressed: expected 7 parameter lines, found the end of "
           "the file after 0 (missing ULH, LLH, JAW, LW, UP, LP, LC)");
    cut = find(g, "emotion joy", "\nJAW ") + 8;
    head = strndup(g, (size_t)(cut - g));
    EXPECT(head, EMOLIP_ERR_PARSE, line_at(g, cut), "JAW: expected t1 P1 P2 P3, found 1");
    /* cut in the rules */
    cut = find(g, NULL, "compress-slow");
    head = strndup(g, (size_t)(cut - g));
    EXPECT(head, EMOLIP_ERR_PARSE, line_at(g, cut) - 1,
           "missing rule 'compress-slow' (found the end of the file");
    free(g);
}

static void test_structure_errors(void)
{
    char *g = good_db();
    int steep = line_of(g, NULL, "steepness");
    int neutral = line_of(g, NULL, "emotion neutral");
    int joy = line_of(g, NULL, "emotion joy");
    int eof = line_count(g);

    EXPECT(replace(g, NULL, "steepness", "frobnicate 1\nsteepness"), EMOLIP_ERR_PARSE,
           steep, "unknown keyword 'frobnicate'");
    EXPECT(drop_line(g, NULL, "name test"), EMOLIP_ERR_PARSE,
           line_of(g, NULL, "viseme a"), "missing the 'name' line (found 'viseme'");
    EXPECT(replace(g, NULL, "name test", "name test\nname again"), EMOLIP_ERR_PARSE,
           line_of(g, NULL, "name test") + 1, "'name' given twice (first at line 3)");
    EXPECT(replace(g, NULL, "name test", "name two words"), EMOLIP_ERR_PARSE,
           line_of(g, NULL, "name test"), "'name': expected one token, found 2");
    EXPECT(drop_line(g, NULL, "contexts"), EMOLIP_ERR_PARSE, steep - 1,
           "missing the 'contexts' line (found 'steepness'");
    EXPECT(replace(g, NULL, "contexts a i u", "contexts a i u\ncontexts a"),
           EMOLIP_ERR_PARSE, steep, "'contexts' given twice");
    EXPECT(replace(g, NULL, "contexts a i u", "contexts a i u\nviseme o vowel"),
           EMOLIP_ERR_PARSE, steep, "'viseme' after the 'contexts' line");
    EXPECT(replace(g, NULL, "emotion neutral", "viseme o vowel\nemotion neutral"),
           EMOLIP_ERR_PARSE, neutral, "'viseme' after the rules began");
    EXPECT(replace(g, NULL, "emotion joy", "fapu 1 2 3\nemotion joy"), EMOLIP_ERR_PARSE,
           joy, "'fapu' after the emotions began");
    EXPECT(replace(g, NULL, "viseme a", "provenance late\nviseme a"), EMOLIP_OK == 0
               ? EMOLIP_ERR_PARSE : 0, 0, "") ; /* placeholder, replaced below */
    free(g);
}

int main(void)
{
    test_good();
    test_encodings();
    test_arguments();
    test_format_line();
    test_text_errors();
    test_structure_errors();
    return check_report("test_database");
}
