# robustness.cmake: threads and ThreadSanitizer (included by
# tests/CMakeLists.txt, after the unit tests are defined).
#
#   test_threads   tests/unit/test_threads.c (built by the unit-test glob):
#                  many threads sharing one database, table and emotion
#                  give the same frames as one thread. Linked here with the
#                  platform's thread library.
#   test_hostile   tests/unit/test_hostile.c (the glob too): bad files, bad
#                  values, huge streams and API misuse.
#
# EMOLIP_TSAN marks a ThreadSanitizer build. The tsan preset sets the flags
# (CMAKE_C_FLAGS and the linker flags -fsanitize=thread) so that every
# target, wherever it is defined, is instrumented; this option only adapts
# what a TSan build needs: the shared library is linked without
# --no-undefined, since the TSan runtime lives in the programs (clang links
# it statically into executables only).

option(EMOLIP_TSAN "This is a ThreadSanitizer build (use the tsan preset)" OFF)

find_package(Threads REQUIRED)
if(TARGET test_threads)
  target_link_libraries(test_threads PRIVATE Threads::Threads)
  set_tests_properties(test_threads PROPERTIES LABELS "threads" TIMEOUT 600)
endif()
if(TARGET test_hostile)
  set_tests_properties(test_hostile PROPERTIES LABELS "hostile" TIMEOUT 600)
endif()

if(EMOLIP_TSAN)
  if(EMOLIP_SANITIZE)
    message(FATAL_ERROR "EMOLIP_TSAN and EMOLIP_SANITIZE (ASan) cannot be combined")
  endif()
  if(NOT CMAKE_C_FLAGS MATCHES "-fsanitize=thread")
    message(WARNING "EMOLIP_TSAN is ON but CMAKE_C_FLAGS lacks -fsanitize=thread: "
                    "configure with the tsan preset")
  endif()
  get_target_property(emolip_tsan_link_options emolip LINK_OPTIONS)
  if(emolip_tsan_link_options)
    list(REMOVE_ITEM emolip_tsan_link_options "LINKER:--no-undefined")
    set_property(TARGET emolip PROPERTY LINK_OPTIONS ${emolip_tsan_link_options})
  endif()
endif()
