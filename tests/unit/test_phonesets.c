/* test_phonesets.c: the phone sets (the tables of lang_tables/ beyond the
 * first five, lang_tables/README.md) and what serves them in the library:
 *
 * 1. The 'marks' rule of format version 2 (lang_tables/FORMAT.md,
 *    "Marks"), on tables written here: IPA length, stress, aspiration, tie
 *    bars, diacritics, geminates and a glottal onset; X-SAMPA diacritics,
 *    length and stress; and emolip_lang_match.
 * 2. Every shipped table loads and every entry resolves against the
 *    default database; the characteristic symbols of each phone set give
 *    the visemes their phone set means (SAMPA V is a vowel, not v; TIMIT's
 *    bcl closes the lips; spn is speech, not a pause; the pause and noise
 *    labels of MAUS, Buckeye and TIMIT are pauses).
 * 3. emolip_lang_choose on a symbol list of each family. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SRC EMOLIP_SOURCE_DIR

static emolip_db *db;

/* ---- helpers ---- */

static emolip_lang *load_text(const char *text)
{
    emolip_lang *lang = NULL;
    char err[512] = "";
    int rc = emolip_lang_load_mem(&lang, text, strlen(text), "t.tsv", err, sizeof err);
    CHECK_MSG(rc == EMOLIP_OK, "status %d: %s", rc, err);
    return lang;
}

static emolip_lang *load_table(const char *name)
{
    char path[1024], err[512] = "";
    snprintf(path, sizeof path, "%s/lang_tables/%s.tsv", SRC, name);
    emolip_lang *lang = NULL;
    int rc = emolip_lang_load(&lang, path, err, sizeof err);
    CHECK_MSG(rc == EMOLIP_OK, "%s: status %d: %s", name, rc, err);
    return lang;
}

/* "a", "t+s", "-" for a pause, "?" when the lookup failed; the source
 * (T table, N nearest, U unknown) and the stress after a colon:
 * "a T 1", "b N -1". */
static const char *look(const emolip_lang *lang, const char *symbol)
{
    static char out[128];
    emolip_lookup lk;
    if (emolip_lang_lookup(lang, db, symbol, &lk) != EMOLIP_OK)
        return "?";
    char vis[64];
    if (lk.nvisemes == 0)
        snprintf(vis, sizeof vis, "-");
    else if (lk.nvisemes == 1)
        snprintf(vis, sizeof vis, "%s", emolip_db_viseme_name(db, lk.viseme[0]));
    else
        snprintf(vis, sizeof vis, "%s+%s", emolip_db_viseme_name(db, lk.viseme[0]),
                 emolip_db_viseme_name(db, lk.viseme[1]));
    const char src = lk.source == EMOLIP_SOURCE_TABLE     ? 'T'
                     : lk.source == EMOLIP_SOURCE_NEAREST ? 'N'
                                                          : 'U';
    snprintf(out, sizeof out, "%s %c %d", vis, src, (int)lk.stress);
    return out;
}

#define EXPECT(lang, symbol, want)                                                 \
    do {                                                                           \
        const char *got_ = look((lang), (symbol));                                 \
        CHECK_MSG(strcmp(got_, (want)) == 0, "%s '%s': got '%s', want '%s'",       \
                  emolip_lang_name(lang), (symbol), got_, (want));                  \
    } while (0)

/* The viseme part of look(): "a", "SS", "-". */
static const char *vis(const emolip_lang *lang, const char *symbol)
{
    static char v[64];
    snprintf(v, sizeof v, "%s", look(lang, symbol));
    char *sp = strchr(v, ' ');
    if (sp)
        *sp = '\0';
    return v;
}

#define EXPECT_VIS(lang, symbol, want)                                             \
    do {                                                                           \
        const char *got_ = vis((lang), (symbol));                                  \
        CHECK_MSG(strcmp(got_, (want)) == 0, "%s '%s': viseme '%s', want '%s'",    \
                  emolip_lang_name(lang), (symbol), got_, (want));                  \
    } while (0)

/* The symbol a table reads symbol as, or "(none)". */
static const char *match(const emolip_lang *lang, const char *symbol)
{
    static char buf[64];
    if (emolip_lang_match(lang, symbol, buf, sizeof buf, NULL) != EMOLIP_OK)
        return "(none)";
    return buf;
}

#define EXPECT_MATCH(lang, symbol, want)                                           \
    do {                                                                           \
        const char *got_ = match((lang), (symbol));                                \
        CHECK_MSG(strcmp(got_, (want)) == 0, "%s: '%s' read as '%s', want '%s'",   \
                  emolip_lang_name(lang), (symbol), got_, (want));                  \
    } while (0)

/* ---- 1. the marks rule ---- */

static const char ipa_table[] = "emolip-lang 2\n"
                                "name tipa\n"
                                "marks ipa\n"
                                "default ə\n"
                                "a  vowel  a  height=open back=central round=0\n"
                                "ə  vowel  e  stress=0 height=mid back=central round=0\n"
                                "t  consonant  t  place=alveolar manner=stop voice=0\n"
                                "n  consonant  n  place=alveolar manner=nasal voice=1\n"
                                "tʃ consonant  tS place=postalveolar manner=affricate voice=0\n"
                                "aɪ vowel  a+i  height=open,close back=central,front round=0\n"
                                "_  pause  -\n";

static void test_marks_ipa(void)
{
    emolip_lang *l = load_text(ipa_table);
    if (!l)
        return;
    EXPECT(l, "a", "a T -1");
    EXPECT(l, "tʰ", "t T -1");    /* aspiration */
    EXPECT(l, "aː", "a T -1");    /* length */
    EXPECT(l, "ˈa", "a T 1");     /* primary stress: a stressed vowel */
    EXPECT(l, "ˌaː", "a T 1");    /* secondary stress and length */
    EXPECT(l, "t͡ʃ", "tS T -1");   /* tie bar */
    EXPECT(l, "tʃʰ", "tS T -1");
    EXPECT(l, "n̩", "n T -1");     /* syllabic, a combining mark */
    EXPECT(l, "tː", "t T -1");    /* a geminate written long */
    EXPECT(l, "tt", "t T -1");    /* ... or doubled */
    EXPECT(l, "ʔa", "a T -1");    /* a glottal onset */
    /* a triphthong: its first two, a guess, reported as not listed */
    EXPECT(l, "aɪə", "a+i U -1");
    EXPECT_MATCH(l, "aɪə", "aɪ");
    EXPECT(l, "a5", "a T -1");    /* a tone digit */
    EXPECT(l, "ə", "e T 0");
    EXPECT(l, "x", "e U 0");      /* unknown: the default */
    EXPECT(l, "ˈ", "e U 0");      /* marks only: nothing to read */
    EXPECT_MATCH(l, "tʰ", "t");
    EXPECT_MATCH(l, "t͡ʃ", "tʃ");
    EXPECT_MATCH(l, "ˈaː", "a");
    EXPECT_MATCH(l, "x", "(none)");
    /* the buffer, as emolip_data_find writes it */
    char small[2];
    size_t len = 0;
    CHECK(emolip_lang_match(l, "tʃ", small, sizeof small, &len) == EMOLIP_ERR_BUFFER);
    CHECK(len == strlen("tʃ"));
    CHECK(emolip_lang_match(l, "tʃ", NULL, 0, &len) == EMOLIP_OK && len == strlen("tʃ"));
    CHECK(emolip_lang_match(NULL, "a", small, sizeof small, NULL) == EMOLIP_ERR_ARG);
    CHECK(emolip_lang_match(l, NULL, small, sizeof small, NULL) == EMOLIP_ERR_ARG);
    emolip_lang_free(l);

    /* without a marks line nothing is stripped: old tables keep their meaning */
    static const char plain[] = "emolip-lang 1\nname p\ndefault a\n"
                                "a  vowel  a  height=open back=central round=0\n"
                                "t  consonant  t  place=alveolar manner=stop voice=0\n";
    l = load_text(plain);
    if (l) {
        EXPECT(l, "tʰ", "a U -1");
        EXPECT_MATCH(l, "tʰ", "(none)");
        emolip_lang_free(l);
    }
}

static void test_marks_xsampa(void)
{
    static const char text[] = "emolip-lang 2\n"
                               "name tx\n"
                               "marks xsampa\n"
                               "default @\n"
                               "@  vowel  e  stress=0 height=mid back=central round=0\n"
                               "a  vowel  a  height=open back=central round=0\n"
                               "a: vowel  a  height=open back=central round=0\n"
                               "3` vowel  o  height=mid back=central round=1\n"
                               "t  consonant  t  place=alveolar manner=stop voice=0\n"
                               "r\\ consonant  r  place=alveolar manner=approximant voice=1\n";
    emolip_lang *l = load_text(text);
    if (!l)
        return;
    EXPECT(l, "t_h", "t T -1");  /* a diacritic: '_' and its letter */
    EXPECT(l, "a:", "a T -1");   /* listed as written */
    EXPECT(l, "a::", "a T -1");  /* extra long */
    EXPECT(l, "\"a", "a T 1");   /* primary stress */
    EXPECT(l, "%a", "a T 1");    /* secondary stress */
    EXPECT(l, "r\\", "r T -1");
    EXPECT(l, "r\\_0", "r T -1");
    EXPECT(l, "3`:", "o T -1");  /* the rhotic hook stays with its vowel */
    EXPECT(l, "tt", "t T -1");
    EXPECT(l, "Q", "e U 0");
    EXPECT_MATCH(l, "t_h", "t");
    emolip_lang_free(l);
}

static void test_format_version(void)
{
    char err[512] = "";
    emolip_lang *l = NULL;
    static const char v1[] = "emolip-lang 1\nname x\nmarks ipa\ndefault a\n"
                             "a vowel a height=open back=central round=0\n";
    CHECK(emolip_lang_load_mem(&l, v1, strlen(v1), "t.tsv", err, sizeof err) ==
          EMOLIP_ERR_PARSE);
    CHECK_MSG(strcmp(err, "t.tsv:3: 'marks' is a line of format version 2: the table "
                          "starts with 'emolip-lang 1' (write 'emolip-lang 2')") == 0,
              "%s", err);
    static const char bad[] = "emolip-lang 2\nname x\nmarks klingon\ndefault a\n"
                              "a vowel a height=open back=central round=0\n";
    CHECK(emolip_lang_load_mem(&l, bad, strlen(bad), "t.tsv", err, sizeof err) ==
          EMOLIP_ERR_PARSE);
    CHECK_MSG(strcmp(err, "t.tsv:3: marks: expected none, ipa or xsampa, not 'klingon'") == 0,
              "%s", err);
    static const char twice[] = "emolip-lang 2\nname x\nalias y\nalias z\ndefault a\n"
                                "a vowel a height=open back=central round=0\n";
    CHECK(emolip_lang_load_mem(&l, twice, strlen(twice), "t.tsv", err, sizeof err) ==
          EMOLIP_ERR_PARSE);
    CHECK_MSG(strcmp(err, "t.tsv:4: 'alias' given twice (first at line 3)") == 0, "%s", err);
    CHECK(l == NULL);
}

/* ---- 2. the shipped tables ---- */

static const char *const tables[] = {
    "en", "en-sampa", "en-ipa", "en-timit", "en-buckeye", "it", "it-sampa", "it-mbrola",
    "it-ipa", "fr", "fr-mfa1", "fr-ipa", "de-sampa", "de-ipa", "ipa", "mocha"};

/* Every table loads, and every entry of it resolves to a viseme of its
 * kind (or a pause) in the default database. */
static void test_all_resolve(void)
{
    for (size_t t = 0; t < sizeof tables / sizeof tables[0]; t++) {
        emolip_lang *l = load_table(tables[t]);
        if (!l)
            continue;
        CHECK_MSG(strcmp(emolip_lang_name(l), tables[t]) == 0, "%s names itself %s",
                  tables[t], emolip_lang_name(l));
        for (int i = 0; i < emolip_lang_symbol_count(l); i++) {
            emolip_lookup lk;
            const char *s = emolip_lang_symbol(l, i);
            int rc = emolip_lang_lookup(l, db, s, &lk);
            CHECK_MSG(rc == EMOLIP_OK && lk.source != EMOLIP_SOURCE_UNKNOWN,
                      "%s '%s': status %d source %d", tables[t], s, rc, (int)lk.source);
        }
        emolip_lang_free(l);
    }
}

static void test_english_sets(void)
{
    emolip_lang *l = load_table("en-sampa");
    if (l) {
        /* case matters: V is the vowel of "but", not v */
        EXPECT(l, "V", "e T -1");
        EXPECT_VIS(l, "v", "v");
        EXPECT_VIS(l, "S", "SS"); /* sh, rounded: not s */
        EXPECT_VIS(l, "s", "s");
        EXPECT_VIS(l, "T", "th");
        EXPECT_VIS(l, "D", "th");
        EXPECT_VIS(l, "t", "t");
        EXPECT_VIS(l, "N", "g"); /* the velar nasal, nearest by features */
        EXPECT_VIS(l, "{", "a");
        EXPECT_VIS(l, "Q", "o");
        EXPECT_VIS(l, "@U", "e+u");
        EXPECT_VIS(l, "3`", "o");
        EXPECT_VIS(l, "r\\", "r"); /* X-SAMPA's r */
        EXPECT_VIS(l, "tS", "tS");
        EXPECT_VIS(l, "<p:>", "-"); /* MAUS's pause */
        EXPECT_VIS(l, "_", "-");
        EXPECT_VIS(l, "i:", "i");
        EXPECT_VIS(l, "t_h", "t"); /* by the marks rule */
        CHECK(strcmp(match(l, "\"aI"), "aI") == 0);
        emolip_lang_free(l);
    }
    l = load_table("en-timit");
    if (l) {
        EXPECT_VIS(l, "bcl", "b"); /* a b closure: closed lips */
        EXPECT_VIS(l, "pcl", "p");
        EXPECT_VIS(l, "dcl", "d");
        EXPECT_VIS(l, "tcl", "t");
        EXPECT_VIS(l, "gcl", "g");
        EXPECT_VIS(l, "kcl", "k");
        EXPECT(l, "epi", "- T -1");
        EXPECT(l, "pau", "- T -1");
        EXPECT(l, "h#", "- T -1");
        EXPECT(l, "q", "k N -1"); /* a glottal stop: a consonant, not a vowel */
        EXPECT(l, "ix", "i T 0");
        EXPECT_VIS(l, "ux", "u");
        EXPECT(l, "ax-h", "e T 0");
        EXPECT_VIS(l, "eng", "g");
        EXPECT_VIS(l, "BCL", "b"); /* TIMIT has no case pairs */
        emolip_lang_free(l);
    }
    l = load_table("en-buckeye");
    if (l) {
        EXPECT_VIS(l, "{B_TRANS}", "-");
        EXPECT_VIS(l, "{E_TRANS}", "-");
        EXPECT_VIS(l, "IVER", "-");
        EXPECT_VIS(l, "VOCNOISE", "-");
        EXPECT_VIS(l, "NOISE", "-");
        EXPECT_VIS(l, "LAUGH", "-");
        EXPECT_VIS(l, "SIL", "-");
        EXPECT(l, "UNKNOWN", "e T -1"); /* speech: the lips move */
        EXPECT_VIS(l, "aan", "a");      /* a nasalised vowel */
        EXPECT_VIS(l, "own", "o+u");
        EXPECT_VIS(l, "tq", "k");
        EXPECT_VIS(l, "dh", "th");
        emolip_lang_free(l);
    }
    l = load_table("en-ipa");
    if (l) {
        EXPECT_VIS(l, "tʰ", "t");
        EXPECT_VIS(l, "aː", "a");
        EXPECT(l, "ˈa", "a T 1");
        EXPECT_VIS(l, "t͡ʃ", "tS");
        EXPECT_VIS(l, "dʒ", "tS");
        EXPECT_VIS(l, "ʃ", "SS");
        EXPECT_VIS(l, "θ", "th");
        EXPECT_VIS(l, "ʌ", "e");
        EXPECT_VIS(l, "ɚ", "o");
        EXPECT_VIS(l, "aj", "a+i"); /* MFA's diphthong */
        EXPECT_VIS(l, "aɪ", "a+i"); /* eSpeak NG's */
        EXPECT_VIS(l, "kʷ", "k");
        EXPECT_VIS(l, "ɾ̃", "d");
        EXPECT_VIS(l, "cʰ", "k");
        EXPECT(l, "spn", "e T -1"); /* speech, not a pause */
        emolip_lang_free(l);
    }
    l = load_table("en");
    if (l) {
        EXPECT(l, "spn", "e T 0"); /* was a pause: the mouth stayed shut */
        EXPECT_VIS(l, "AH0", "e");
        EXPECT_VIS(l, "sil", "-");
        /* pause and noise labels of other sets are the table's pause */
        CHECK(strcmp(emolip_lang_symbol_for(l, "<p:>"), "pau") == 0);
        CHECK(strcmp(emolip_lang_symbol_for(l, "{B_TRANS}"), "pau") == 0);
        CHECK(strcmp(emolip_lang_symbol_for(l, "IVER"), "pau") == 0);
        CHECK(strcmp(emolip_lang_symbol_for(l, "VOCNOISE"), "pau") == 0);
        CHECK(strcmp(emolip_lang_symbol_for(l, "epi"), "pau") == 0);
        CHECK(strcmp(emolip_lang_symbol_for(l, "spn"), "spn") == 0);
        emolip_lang_free(l);
    }
}

static void test_other_sets(void)
{
    emolip_lang *l = load_table("it-mbrola");
    if (l) {
        EXPECT_VIS(l, "S", "s"); /* it1's S is the s of "sole" */
        EXPECT_VIS(l, "sh", "SS");
        EXPECT_VIS(l, "ch", "tS");
        EXPECT_VIS(l, "gn", "n");
        EXPECT_VIS(l, "PP", "p");
        EXPECT_VIS(l, "A2", "a");
        EXPECT_VIS(l, "O1", "o");
        EXPECT_VIS(l, "TS", "t+s");
        emolip_lang_free(l);
    }
    l = load_table("it-sampa");
    if (l) {
        EXPECT_VIS(l, "S", "SS");
        EXPECT_VIS(l, "tS", "tS");
        EXPECT_VIS(l, "J", "n");
        EXPECT_VIS(l, "t:", "t"); /* a geminate, by the marks rule */
        EXPECT(l, "\"a", "a T 1");
        emolip_lang_free(l);
    }
    l = load_table("it-ipa");
    if (l) {
        EXPECT_VIS(l, "tː", "t");
        EXPECT_VIS(l, "ɲ", "n");
        EXPECT_VIS(l, "t͡s", "t+s");
        EXPECT_VIS(l, "ɔ", "o");
        emolip_lang_free(l);
    }
    l = load_table("fr-mfa1");
    if (l) {
        EXPECT_VIS(l, "@", "a");   /* the nasal vowel of "sans", not a schwa */
        EXPECT_VIS(l, "^", "o");   /* the schwa, rounded (fr.tsv's @) */
        EXPECT_VIS(l, "N", "o");   /* the nasal vowel of "bon" */
        EXPECT_VIS(l, "cinq", "e");
        EXPECT_VIS(l, "deux", "o");
        EXPECT_VIS(l, "huit", "w");
        EXPECT_VIS(l, "R", "r");
        EXPECT(l, "spn", "e T -1");
        emolip_lang_free(l);
    }
    l = load_table("fr-ipa");
    if (l) {
        EXPECT_VIS(l, "ʁ", "r");
        EXPECT_VIS(l, "ɑ̃", "a");
        EXPECT_VIS(l, "ɥ", "w");
        EXPECT_VIS(l, "mʲ", "m");
        emolip_lang_free(l);
    }
    l = load_table("fr");
    if (l) {
        EXPECT_VIS(l, "a:", "a"); /* marks xsampa */
        EXPECT_VIS(l, "@", "o");  /* today's choice, unchanged */
        emolip_lang_free(l);
    }
    l = load_table("de-sampa");
    if (l) {
        EXPECT_VIS(l, "Q", "k"); /* MAUS's glottal stop, not SAMPA's vowel Q */
        EXPECT_VIS(l, "S", "SS");
        EXPECT_VIS(l, "pf", "p+f");
        EXPECT_VIS(l, "aI", "a+i");
        EXPECT_VIS(l, "y:", "u");
        EXPECT_VIS(l, "6", "e");
        EXPECT_VIS(l, "<p:>", "-");
        emolip_lang_free(l);
    }
    l = load_table("de-ipa");
    if (l) {
        EXPECT_VIS(l, "ʁ", "r");
        EXPECT_VIS(l, "aː", "a");
        EXPECT_VIS(l, "p͡f", "p+f");
        EXPECT_VIS(l, "ʃ", "SS");
        emolip_lang_free(l);
    }
    l = load_table("ipa");
    if (l) { /* eSpeak NG's table reads its marks by the library's rule */
        EXPECT_VIS(l, "tʰ", "t");
        EXPECT_VIS(l, "a-", "a");
        EXPECT_MATCH(l, "ˈaː", "aː");
        emolip_lang_free(l);
    }
}

/* ---- 3. the choice of a table ---- */

static void expect_choice_(const char *lang, const char *list, const char *want,
                           double min_known, int where)
{
    char copy[1024], *sym[128];
    size_t n = 0;
    snprintf(copy, sizeof copy, "%s", list);
    for (char *t = strtok(copy, " "); t && n < 128; t = strtok(NULL, " "))
        sym[n++] = t;
    char got[64] = "";
    double known = -1;
    int rc = emolip_lang_choose(lang, (const char *const *)sym, n, got, sizeof got, &known);
    CHECK_MSG(rc == EMOLIP_OK, "line %d: status %d", where, rc);
    CHECK_MSG(strcmp(got, want) == 0, "line %d: %s chose '%s' (%.2f), want '%s'", where,
              lang, got, known, want);
    CHECK_MSG(known >= min_known && known <= 1.0, "line %d: known %.3f, want >= %.3f",
              where, known, min_known);
}
#define expect_choice(lang, list, want, min) expect_choice_(lang, list, want, min, __LINE__)

static void test_choose(void)
{
    setenv("EMOLIP_DATA_DIR", SRC, 1);
    unsetenv("EMOLIP_PATH");
    setenv("XDG_DATA_HOME", EMOLIP_BINARY_DIR "/tests/no-such-dir", 1);
    /* ARPAbet (CMUdict, MFA 1.x English), Festival's radio */
    expect_choice("en", "sil HH AH0 L OW1 W ER1 L D sil", "en", 1.0);
    expect_choice("en", "pau hh ax l ow w er l d pau", "en", 1.0);
    /* SAMPA (MBROLA us1, MAUS) */
    expect_choice("en", "_ h @ l @U w 3: l d _", "en-sampa", 1.0);
    expect_choice("en", "<p:> D V k { t s { t _", "en-sampa", 1.0);
    expect_choice("EN", "_ h @ l @U w 3: l d _", "en-sampa", 1.0);
    /* X-SAMPA */
    expect_choice("en", "_ h @ l oU w 3` l d r\\ _", "en-sampa", 1.0);
    /* IPA (MFA 2.x, eSpeak NG) */
    expect_choice("en", "sil h ə l ow w ɝ l d sil", "en-ipa", 1.0);
    expect_choice("en", "h ə ˈl oʊ tʰ aɪ", "en-ipa", 1.0);
    /* TIMIT, Buckeye */
    expect_choice("en", "h# sh iy hv ae dcl d y er dcl d aa r kcl k s uw epi h#",
                  "en-timit", 1.0);
    expect_choice("en", "{B_TRANS} IVER ah n aan dh ey w er VOCNOISE {E_TRANS}",
                  "en-buckeye", 1.0);
    /* Italian: Festival (and MBROLA it3, it4), it1, SAMPA, IPA */
    expect_choice("it", "# b w o n dZ o1 r n o #", "it", 1.0);
    expect_choice("it", "_ B U O N GH O2 R N O _", "it-mbrola", 1.0);
    expect_choice("it", "_ b w O n dZ o r n o L a <p:>", "it", 1.0); /* a tie: it first */
    expect_choice("it", "b w ɔ n d͡ʒ o r n o", "it-ipa", 1.0);
    /* French: SAMPA, MFA 1.x, IPA */
    expect_choice("fr", "_ b o~ Z u R _", "fr", 1.0);
    expect_choice("fr", "sil b N Z u R l ^ m @ cinq sil", "fr-mfa1", 1.0);
    expect_choice("fr", "b ɔ̃ ʒ u ʁ", "fr-ipa", 1.0);
    /* German */
    expect_choice("de", "<p:> g u: t @ n m O 6 g @ n", "de-sampa", 1.0);
    expect_choice("de", "ɡ uː t ə n m ɔ ʁ ɡ ə n", "de-ipa", 1.0);
    /* a table without a family: itself */
    expect_choice("mocha", "sil dh @ k a t sil", "mocha", 1.0);
    /* an alias names no family of its own */
    char got[64];
    CHECK(emolip_lang_choose("en-arpabet", NULL, 0, got, sizeof got, NULL) ==
          EMOLIP_ERR_NOT_FOUND);
    /* nothing to go by: the table named as the language */
    double known = -1;
    CHECK(emolip_lang_choose("en", NULL, 0, got, sizeof got, &known) == EMOLIP_OK);
    CHECK(strcmp(got, "en") == 0 && known == 0.0);
    /* mostly unknown everywhere: the best there is, and how little it knows */
    const char *words[] = {"hello", "world", "this", "is", "text"};
    CHECK(emolip_lang_choose("en", words, 5, got, sizeof got, &known) == EMOLIP_OK);
    CHECK_MSG(known < 0.5, "words: %s knows %.2f", got, known);
    /* SAMPA's V and S are en's v and s only by folding case: en-sampa */
    expect_choice("en", "_ V S _", "en-sampa", 1.0);
    /* one table's coverage, as the choice weighs it */
    emolip_lang *en = load_table("en");
    if (en) {
        const char *sampa[] = {"_", "V", "S", "{"};
        double k = -1, w = -1;
        CHECK(emolip_lang_coverage(en, sampa, 4, &k, &w) == EMOLIP_OK);
        CHECK_MSG(fabs(k - 2.0 / 3.0) < 1e-12 && w == 0.0, "en: %g %g", k, w);
        CHECK(emolip_lang_coverage(en, NULL, 0, &k, NULL) == EMOLIP_OK && k == 0.0);
        CHECK(emolip_lang_coverage(en, NULL, 1, &k, NULL) == EMOLIP_ERR_ARG);
        CHECK(emolip_lang_coverage(NULL, sampa, 4, &k, NULL) == EMOLIP_ERR_ARG);
        emolip_lang_free(en);
    }
    /* errors */
    CHECK(emolip_lang_choose("xx", words, 5, got, sizeof got, NULL) == EMOLIP_ERR_NOT_FOUND);
    CHECK(emolip_lang_choose("../en", words, 5, got, sizeof got, NULL) == EMOLIP_ERR_ARG);
    CHECK(emolip_lang_choose(NULL, words, 5, got, sizeof got, NULL) == EMOLIP_ERR_ARG);
    CHECK(emolip_lang_choose("en", NULL, 5, got, sizeof got, NULL) == EMOLIP_ERR_ARG);
    char tiny[3];
    size_t dummy = 0;
    (void)dummy;
    CHECK(emolip_lang_choose("en", words, 0, tiny, sizeof tiny, NULL) == EMOLIP_ERR_BUFFER ||
          strcmp(tiny, "en") == 0);
}

/* The pause and noise labels every table reads as a pause, in any case,
 * and words that only begin like them. */
static void test_silences(void)
{
    static const char *const yes[] = {"", "#", "_", "pau", "PAU", "sil", "SIL", "sp", "h#",
                                      "H#", "silence", "<sil>", "<p:>", "<P:>", "<p>", "<nib>",
                                      "<usb>", "{B_TRANS}", "{e_trans}", "IVER", "VOCNOISE",
                                      "noise", "LAUGH", "epi"};
    static const char *const no[] = {"a", "p", "pa", "paus", "s", "si", "sils", "spn", "h",
                                     "h##", "<", "<p", "<p:", "{B_TRANS", "iv", "ivers",
                                     "noises", "laughs", "ep", "e", "##", "__", "i", "n",
                                     "l", "v", "voc", "sh", "<sil", "si#"};
    for (size_t i = 0; i < sizeof yes / sizeof yes[0]; i++)
        CHECK_MSG(emo_is_silence(yes[i]), "'%s' is a silence", yes[i]);
    for (size_t i = 0; i < sizeof no / sizeof no[0]; i++)
        CHECK_MSG(!emo_is_silence(no[i]), "'%s' is not a silence", no[i]);
}

int main(void)
{
    char path[1024], err[512] = "";
    snprintf(path, sizeof path, "%s/data/default.emodb", SRC);
    if (emolip_db_load(&db, path, err, sizeof err) != EMOLIP_OK) {
        printf("skipped: %s does not load: %s\n", path, err);
        return 77;
    }
    test_silences();
    test_marks_ipa();
    test_marks_xsampa();
    test_format_version();
    test_all_resolve();
    test_english_sets();
    test_other_sets();
    test_choose();
    emolip_db_free(db);
    return check_report("test_phonesets");
}
