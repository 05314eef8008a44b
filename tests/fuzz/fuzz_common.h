/* fuzz_common.h: what the fuzz targets share.
 *
 * Each target defines LLVMFuzzerTestOneInput. Built with
 * -fsanitize=fuzzer it is a libFuzzer program (EMOLIP_FUZZ=ON, see
 * tests/fuzz.cmake); linked with replay.c it replays a corpus under ctest.
 *
 * A target checks what the library promises, not only that it does not
 * crash: a broken promise calls fuzz_fail(), which prints the reason and
 * aborts, so that libFuzzer records the input as a crash.
 *
 * The shipped data (data/default.emodb, lang_tables/it.tsv and en.tsv) is
 * loaded once per process from EMOLIP_SOURCE_DIR, or from $EMOLIP_DATA_DIR
 * when that is set (a fuzzer binary moved away from its source tree). */
#ifndef EMOLIP_FUZZ_COMMON_H
#define EMOLIP_FUZZ_COMMON_H

#include "emolip.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef EMOLIP_SOURCE_DIR
#define EMOLIP_SOURCE_DIR "."
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#if defined(__GNUC__)
__attribute__((noreturn, format(printf, 1, 2)))
#endif
static void fuzz_fail(const char *fmt, ...);

static void fuzz_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("fuzz: broken promise: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    abort();
}

/* Aborts with the condition's text when it does not hold. */
#define FUZZ_CHECK(cond)                                                      \
    do {                                                                      \
        if (!(cond))                                                          \
            fuzz_fail("%s:%d: %s", __FILE__, __LINE__, #cond);                \
    } while (0)

/* ---- the shipped data, loaded once ---- */

static inline const char *fuzz_data_dir(void)
{
    const char *d = getenv("EMOLIP_DATA_DIR");
    return d && *d ? d : EMOLIP_SOURCE_DIR;
}

static inline void *fuzz_load(int kind, const char *rel)
{
    char path[4096], err[512];
    snprintf(path, sizeof path, "%s/%s", fuzz_data_dir(), rel);
    void *obj = NULL;
    int rc;
    if (kind == 0)
        rc = emolip_db_load((emolip_db **)&obj, path, err, sizeof err);
    else
        rc = emolip_lang_load((emolip_lang **)&obj, path, err, sizeof err);
    if (rc != EMOLIP_OK) {
        fprintf(stderr, "fuzz: cannot load the shipped data: %s\n", err);
        exit(2);
    }
    return obj;
}

static inline const emolip_db *fuzz_db(void)
{
    static emolip_db *db;
    if (!db)
        db = fuzz_load(0, "data/default.emodb");
    return db;
}

/* which: 0 Italian, 1 English. */
static inline const emolip_lang *fuzz_lang(int which)
{
    static emolip_lang *lang[2];
    which = which ? 1 : 0;
    if (!lang[which])
        lang[which] = fuzz_load(1, which ? "lang_tables/en.tsv" : "lang_tables/it.tsv");
    return lang[which];
}

/* ---- promises every frame keeps ---- */

/* A frame the library hands out: finite, in order, writable in both
 * formats. The frame number is checked by the caller. */
static inline void fuzz_check_frame(const emolip_frame *f, double fps)
{
    FUZZ_CHECK(f->index >= 0);
    FUZZ_CHECK(isfinite(f->time) && f->time >= 0.0);
    FUZZ_CHECK(f->time == (double)f->index / fps);
    FUZZ_CHECK(f->phoneme >= -1);
    for (int p = 0; p < EMOLIP_NLIPS; p++)
        FUZZ_CHECK(isfinite(f->lip[p]) && fabs(f->lip[p]) < 1e6);
    FUZZ_CHECK(f->mask[0] == 0 && f->mask[1] == 0);
    for (int i = 0; i < EMOLIP_NFAPS; i++) {
        FUZZ_CHECK(f->mask[i] <= 1);
        FUZZ_CHECK(f->mask[i] || f->fap[i] == 0);
    }
    char buf[2048];
    size_t len = 0;
    int rc = emolip_format_frame(EMOLIP_FORMAT_FAP, f, buf, sizeof buf, &len);
    FUZZ_CHECK(rc == EMOLIP_OK && len == strlen(buf));
    rc = emolip_format_frame(EMOLIP_FORMAT_CSV, f, buf, sizeof buf, &len);
    FUZZ_CHECK(rc == EMOLIP_OK && len == strlen(buf));
}

/* Pulls up to max_frames frames of a finished session, checking each, and
 * then that the stream ends as counted. Returns the number pulled. */
static inline int64_t fuzz_drain(emolip_session *s, int64_t max_frames)
{
    double fps;
    FUZZ_CHECK(emolip_session_get(s, EMOLIP_PARAM_FPS, &fps) == EMOLIP_OK);
    int64_t total = emolip_session_counter(s, EMOLIP_COUNT_TOTAL_FRAMES);
    int64_t n = emolip_session_counter(s, EMOLIP_COUNT_FRAMES);
    FUZZ_CHECK(total >= 1 && n >= 0 && n <= total);
    emolip_frame f;
    while (n < max_frames) {
        int rc = emolip_session_pull(s, &f);
        if (rc == EMOLIP_DONE) {
            FUZZ_CHECK(n == total);
            return n;
        }
        FUZZ_CHECK(rc == EMOLIP_OK);
        FUZZ_CHECK(f.index == n);
        fuzz_check_frame(&f, fps);
        n++;
    }
    return n;
}

/* A small deterministic utterance over every symbol of a table: a pause,
 * then each symbol, with a vowel every few symbols; finished and drained.
 * Exercises a database or a table the fuzzer made. */
static inline void fuzz_run_table(const emolip_db *db, const emolip_lang *lang,
                           const emolip_emotion *emotion, int info)
{
    emolip_session *s = NULL;
    if (emolip_session_new(&s, db, lang) != EMOLIP_OK)
        fuzz_fail("emolip_session_new failed on a loaded database and table");
    if (emotion) {
        int rc = emolip_session_set_emotion(s, emotion);
        FUZZ_CHECK(rc == EMOLIP_OK || rc == EMOLIP_ERR_NOT_FOUND);
    }
    FUZZ_CHECK(emolip_session_set(s, EMOLIP_PARAM_INFO, info) == EMOLIP_OK);
    int n = emolip_lang_symbol_count(lang);
    FUZZ_CHECK(n >= 0);
    if (n > 200)
        n = 200;
    for (int i = 0; i < n; i++) {
        const char *sym = emolip_lang_symbol(lang, i);
        FUZZ_CHECK(sym != NULL);
        emolip_lookup lk;
        int rc = emolip_lang_lookup(lang, db, sym, &lk);
        FUZZ_CHECK(rc == EMOLIP_OK || rc == EMOLIP_ERR_NOT_FOUND);
        if (rc == EMOLIP_OK) {
            FUZZ_CHECK(lk.nvisemes >= 0 && lk.nvisemes <= 2);
            for (int j = 0; j < lk.nvisemes; j++)
                FUZZ_CHECK(lk.viseme[j] >= 0 &&
                           lk.viseme[j] < emolip_db_viseme_count(db));
            FUZZ_CHECK(lk.split > 0.0 && lk.split <= 1.0);
        }
        rc = emolip_session_push(s, sym, 0.02 + 0.01 * (i % 7), EMOLIP_STRESS_AUTO);
        FUZZ_CHECK(rc == EMOLIP_OK || rc == EMOLIP_ERR_NOT_FOUND ||
                   rc == EMOLIP_ERR_ARG);
        emolip_frame f;
        while ((rc = emolip_session_pull(s, &f)) == EMOLIP_OK)
            fuzz_check_frame(&f, 25.0);
        FUZZ_CHECK(rc == EMOLIP_AGAIN);
    }
    /* and a symbol no table lists */
    int rc = emolip_session_push(s, "\x7f?unknown", 0.05, EMOLIP_STRESS_AUTO);
    FUZZ_CHECK(rc == EMOLIP_OK || rc == EMOLIP_ERR_NOT_FOUND);
    FUZZ_CHECK(emolip_session_finish(s) == EMOLIP_OK);
    fuzz_drain(s, 1000000);
    if (info) {
        emolip_phoneme_info in;
        int64_t last = -1;
        while ((rc = emolip_session_pull_info(s, &in)) == EMOLIP_OK) {
            FUZZ_CHECK(in.index > last);
            FUZZ_CHECK(in.ntargets >= 0 && in.ntargets <= EMOLIP_MAX_TARGETS);
            FUZZ_CHECK(memchr(in.symbol, '\0', sizeof in.symbol) != NULL);
            last = in.index;
        }
        FUZZ_CHECK(rc == EMOLIP_DONE);
    }
    emolip_session_free(s);
}

#endif
