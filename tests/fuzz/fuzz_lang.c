/* fuzz_lang.c: the language-table parser (emolip_lang_load_mem).
 *
 * Any bytes: either a table whose every symbol looks up on the shipped
 * database and drives a session without a broken frame, or an error with a
 * "source:line: message" text. */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    emolip_lang *lang = (emolip_lang *)1;
    char err[256];
    err[0] = 'x';
    int rc = emolip_lang_load_mem(&lang, (const char *)data, size, "fuzz.tsv", err,
                                  sizeof err);
    if (rc != EMOLIP_OK) {
        FUZZ_CHECK(rc < 0 && lang == NULL);
        FUZZ_CHECK(memchr(err, '\0', sizeof err) != NULL);
        FUZZ_CHECK(strncmp(err, "fuzz.tsv:", 9) == 0);
        return 0;
    }
    FUZZ_CHECK(lang != NULL);
    FUZZ_CHECK(emolip_lang_name(lang) != NULL && emolip_lang_phoneset(lang) != NULL);
    int n = emolip_lang_symbol_count(lang);
    FUZZ_CHECK(n >= 1);
    FUZZ_CHECK(emolip_lang_symbol(lang, n) == NULL);
    FUZZ_CHECK(emolip_lang_symbol(lang, -1) == NULL);
    const emolip_db *db = fuzz_db();
    for (int i = 0; i < n; i++) {
        const char *sym = emolip_lang_symbol(lang, i);
        FUZZ_CHECK(sym && strlen(sym) < EMOLIP_MAX_SYMBOL);
        emolip_lookup lk;
        /* the shipped database has vowels and consonants: every lookup of a
         * listed symbol is answered from the table or by the nearest viseme */
        FUZZ_CHECK(emolip_lang_lookup(lang, db, sym, &lk) == EMOLIP_OK);
        FUZZ_CHECK(lk.source == EMOLIP_SOURCE_TABLE || lk.source == EMOLIP_SOURCE_NEAREST);
    }
    /* a symbol the table lacks falls back to its default entry */
    emolip_lookup lk;
    rc = emolip_lang_lookup(lang, db, "\x01not-a-symbol", &lk);
    FUZZ_CHECK(rc == EMOLIP_OK && lk.source == EMOLIP_SOURCE_UNKNOWN);
    /* the bytes themselves as a symbol, whatever they are */
    char sym[64];
    size_t m = size < sizeof sym - 1 ? size : sizeof sym - 1;
    memcpy(sym, data, m);
    sym[m] = '\0';
    rc = emolip_lang_lookup(lang, db, sym, &lk);
    FUZZ_CHECK(rc == EMOLIP_OK);
    fuzz_run_table(db, lang, NULL, 1);
    emolip_lang_free(lang);
    return 0;
}
