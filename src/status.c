/* status.c: versions, status strings and the static names of the fixed
 * vocabularies. */
#include "internal.h"

#include <string.h>

int emolip_version_number(void) { return EMOLIP_VERSION_NUMBER; }

const char *emolip_version_string(void) { return EMOLIP_VERSION_STRING; }

int emolip_db_format_version_supported(void) { return EMOLIP_DB_FORMAT_VERSION; }

const char *emolip_status_str(int status)
{
    switch (status) {
#define EMOLIP_STATUS_CASE_(name, value, text) \
    case value:                               \
        return text;
        EMOLIP_STATUS_LIST(EMOLIP_STATUS_CASE_)
#undef EMOLIP_STATUS_CASE_
    default:
        return "unknown status";
    }
}

static const char *const lip_names[EMO_NL] = {"ULH", "LLH", "JAW", "LW",
                                              "UP",  "LP",  "LC"};
static const char *const emotion_names[EMO_NE] = {
    "neutral", "joy", "surprise", "fear", "anger", "disgust", "sadness"};

const char *emolip_lip_name(int lip)
{
    return lip >= 0 && lip < EMO_NL ? lip_names[lip] : NULL;
}

const char *emolip_emotion_id_name(int emotion)
{
    return emotion >= 0 && emotion < EMO_NE ? emotion_names[emotion] : NULL;
}

int emolip_emotion_id_find(const char *name)
{
    if (name)
        for (int e = 0; e < EMO_NE; e++) {
            const char *a = name, *b = emotion_names[e];
            while (*a && (*a == *b || (*a >= 'A' && *a <= 'Z' && *a - 'A' + 'a' == *b)))
                a++, b++;
            if (!*a && !*b)
                return e;
        }
    return EMOLIP_ERR_NOT_FOUND;
}

size_t emolip_frame_size(void) { return sizeof(emolip_frame); }
size_t emolip_phoneme_size(void) { return sizeof(emolip_phoneme); }
size_t emolip_phoneme_info_size(void) { return sizeof(emolip_phoneme_info); }
size_t emolip_lookup_size(void) { return sizeof(emolip_lookup); }

int emo_lip_parse(const char *s)
{
    if (s)
        for (int p = 0; p < EMO_NL; p++) {
            /* names of three bytes at most: compared here, not by a call
             * (a database asks for every line) */
            const char *a = s, *b = lip_names[p];
            while (*a && *a == *b)
                a++, b++;
            if (*a == *b)
                return p;
        }
    return -1;
}
