/* fuzz_emotion.c: the emotion-matrix parser (emolip_emotion_load_mem).
 *
 * Any bytes: either an emotion whose matrix is finite with columns summing
 * to 1, which a session on the shipped database turns into finite frames,
 * or an error with a "source:line: message" text. */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    emolip_emotion *emo = (emolip_emotion *)1;
    char err[256];
    err[0] = 'x';
    int rc = emolip_emotion_load_mem(&emo, (const char *)data, size, "dir/fuzz.emo",
                                     err, sizeof err);
    if (rc != EMOLIP_OK) {
        FUZZ_CHECK(rc < 0 && emo == NULL);
        FUZZ_CHECK(memchr(err, '\0', sizeof err) != NULL);
        FUZZ_CHECK(strncmp(err, "dir/fuzz.emo:", 13) == 0);
        return 0;
    }
    FUZZ_CHECK(emo != NULL);
    const char *name = emolip_emotion_name(emo);
    FUZZ_CHECK(name && *name);
    double m[49];
    FUZZ_CHECK(emolip_emotion_matrix(emo, m) == EMOLIP_OK);
    for (int p = 0; p < EMOLIP_NLIPS; p++) {
        double sum = 0.0;
        for (int e = 0; e < EMOLIP_NEMOTIONS; e++) {
            FUZZ_CHECK(isfinite(m[e * 7 + p]));
            sum += m[e * 7 + p];
        }
        FUZZ_CHECK(fabs(sum - 1.0) <= 1e-6);
    }
    /* the same matrix through the other constructor */
    emolip_emotion *copy = NULL;
    FUZZ_CHECK(emolip_emotion_from_matrix(&copy, name, m, err, sizeof err) == EMOLIP_OK);
    emolip_emotion_free(copy);
    fuzz_run_table(fuzz_db(), fuzz_lang(0), emo, 1);
    emolip_emotion_free(emo);
    return 0;
}
