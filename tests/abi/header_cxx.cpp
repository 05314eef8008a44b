// header_cxx.cpp: the public header alone, as strict C++11 (see abi.cmake).
// It includes nothing but emolip.h. When the test links it against the
// shared library and runs it, it also proves that the declarations have C
// linkage (a missing extern "C" gives undefined mangled names). The program
// calls only the version, status and size functions; the rest is checked by
// compiling use() (an inline function that is never emitted) and, for the
// symbols, by the export test.
#include "emolip.h"

static_assert(EMOLIP_NLIPS == 7, "seven labial parameters");
static_assert(EMOLIP_NFAPS == 68, "68 FAPs");
static_assert(sizeof(emolip_frame) % 8 == 0, "frame size a multiple of 8");

inline int use(emolip_session *s, emolip_frame *frame)
{
    emolip_phoneme ph = {"a", 0.1, EMOLIP_STRESS_AUTO, 0};
    size_t accepted = 0;
    int rc = emolip_session_set(s, EMOLIP_PARAM_FPS, 25.0);
    if (rc == EMOLIP_OK)
        rc = emolip_session_push_n(s, &ph, 1, &accepted);
    if (rc == EMOLIP_OK)
        rc = emolip_session_pull(s, frame);
    return rc;
}

int main(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    const char *v = emolip_version_string();
    const char *ok = emolip_status_str(EMOLIP_OK);
    if (v == nullptr || ok == nullptr ||
        emolip_version_number() != EMOLIP_VERSION_NUMBER ||
        emolip_frame_size() != sizeof(emolip_frame))
        return 1;
    return 0;
}
