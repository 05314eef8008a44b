/* header_c99.c: the public header alone, as strict C99 (see abi.cmake). It
 * includes nothing but emolip.h and uses a few of its declarations, so that
 * the header must carry every type and include it needs itself. */
#include "emolip.h"

/* C99 has no _Static_assert: a negative array size fails the compile. */
typedef char emolip_check_nlips_[EMOLIP_NLIPS == 7 ? 1 : -1];
typedef char emolip_check_nfaps_[EMOLIP_NFAPS == 68 ? 1 : -1];
typedef char emolip_check_ok_[EMOLIP_OK == 0 ? 1 : -1];

int header_c99_use(emolip_session *s, emolip_frame *frame);

int header_c99_use(emolip_session *s, emolip_frame *frame)
{
    emolip_phoneme ph = {"a", 0.1, EMOLIP_STRESS_AUTO, 0};
    emolip_lookup lookup;
    size_t accepted = 0;
    int rc;

    lookup.kind = EMOLIP_KIND_VOWEL;
    rc = emolip_session_set(s, EMOLIP_PARAM_FPS, 25.0);
    if (rc == EMOLIP_OK)
        rc = emolip_session_push_n(s, &ph, 1, &accepted);
    if (rc == EMOLIP_OK)
        rc = emolip_session_pull(s, frame);
    if (rc < 0 && emolip_status_str(rc)[0] == '\0')
        rc = EMOLIP_ERR_STATE;
    return rc + (int)lookup.kind + (int)frame->mask[0] +
           (int)sizeof(emolip_phoneme_info) + EMOLIP_VERSION_NUMBER;
}
