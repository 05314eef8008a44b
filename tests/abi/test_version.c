/* test_version.c: the versions agree. The header's EMOLIP_VERSION_* macros
 * with each other, with the linked library's emolip_version_number() and
 * emolip_version_string(), and with CMake's project(VERSION), which abi.cmake
 * passes in as EMOLIP_CMAKE_VERSION and EMOLIP_CMAKE_VERSION_MAJOR/MINOR/
 * PATCH. The bindings' versions are check_versions.py's. */
#include "emolip.h"

#include "check.h"

#ifndef EMOLIP_CMAKE_VERSION
#error "abi.cmake passes EMOLIP_CMAKE_VERSION (PROJECT_VERSION)"
#endif

/* "MAJOR.MINOR.PATCH" of three numbers into buf. */
static const char *version_text(char *buf, size_t cap, int major, int minor,
                                int patch)
{
    snprintf(buf, cap, "%d.%d.%d", major, minor, patch);
    return buf;
}

int main(void)
{
    char buf[64];

    /* The header agrees with itself. */
    CHECK(EMOLIP_VERSION_MAJOR >= 0);
    CHECK(EMOLIP_VERSION_MINOR >= 0 && EMOLIP_VERSION_MINOR < 100);
    CHECK(EMOLIP_VERSION_PATCH >= 0 && EMOLIP_VERSION_PATCH < 100);
    CHECK(EMOLIP_VERSION_NUMBER == EMOLIP_VERSION_MAJOR * 10000 +
                                       EMOLIP_VERSION_MINOR * 100 +
                                       EMOLIP_VERSION_PATCH);
    version_text(buf, sizeof buf, EMOLIP_VERSION_MAJOR, EMOLIP_VERSION_MINOR,
                 EMOLIP_VERSION_PATCH);
    CHECK_MSG(strcmp(EMOLIP_VERSION_STRING, buf) == 0,
              "EMOLIP_VERSION_STRING \"%s\", the numbers say \"%s\"",
              EMOLIP_VERSION_STRING, buf);

    /* The header agrees with CMake's project(VERSION). */
    CHECK_MSG(strcmp(EMOLIP_VERSION_STRING, EMOLIP_CMAKE_VERSION) == 0,
              "header \"%s\", CMake project(VERSION) \"%s\"",
              EMOLIP_VERSION_STRING, EMOLIP_CMAKE_VERSION);
    CHECK(EMOLIP_VERSION_MAJOR == EMOLIP_CMAKE_VERSION_MAJOR);
    CHECK(EMOLIP_VERSION_MINOR == EMOLIP_CMAKE_VERSION_MINOR);
    CHECK(EMOLIP_VERSION_PATCH == EMOLIP_CMAKE_VERSION_PATCH);

    /* The linked library agrees with the header. */
    CHECK_MSG(emolip_version_number() == EMOLIP_VERSION_NUMBER,
              "emolip_version_number() %d, header %d",
              emolip_version_number(), EMOLIP_VERSION_NUMBER);
    const char *rt = emolip_version_string();
    CHECK(rt != NULL);
    CHECK_MSG(rt && strcmp(rt, EMOLIP_VERSION_STRING) == 0,
              "emolip_version_string() \"%s\", header \"%s\"",
              rt ? rt : "(null)", EMOLIP_VERSION_STRING);
    int n = emolip_version_number();
    version_text(buf, sizeof buf, n / 10000, n / 100 % 100, n % 100);
    CHECK_MSG(rt && strcmp(rt, buf) == 0,
              "emolip_version_string() \"%s\", emolip_version_number() %d",
              rt ? rt : "(null)", n);

    /* The data-format versions form a range the linked library reads. */
    CHECK(EMOLIP_DB_FORMAT_MIN_COMPATIBLE >= 1);
    CHECK(EMOLIP_DB_FORMAT_MIN_COMPATIBLE <= EMOLIP_DB_FORMAT_VERSION);
    CHECK(EMOLIP_LANG_FORMAT_VERSION >= 1);
    CHECK(EMOLIP_EMOTION_FORMAT_VERSION >= 1);
    CHECK_MSG(emolip_db_format_version_supported() == EMOLIP_DB_FORMAT_VERSION,
              "emolip_db_format_version_supported() %d, header %d",
              emolip_db_format_version_supported(), EMOLIP_DB_FORMAT_VERSION);

    printf("header %s (%d), library %s (%d), CMake %s\n",
           EMOLIP_VERSION_STRING, EMOLIP_VERSION_NUMBER, rt ? rt : "(null)",
           emolip_version_number(), EMOLIP_CMAKE_VERSION);
    return check_report("abi_version");
}
