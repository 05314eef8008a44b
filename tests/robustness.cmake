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

# --- The command-line program on hostile input ---------------------------------
#   cli_hostile_unknown_symbols  200000 distinct symbols no table lists: one
#                                warning each for the first few, then one
#                                line; finishes in about a second (was
#                                quadratic: minutes)
#   cli_hostile_textgrid_count   a TextGrid that declares ten million tiers
#                                in a few bytes: refused at once, exit 2 (it
#                                made the reader allocate gigabytes)
if(TARGET emolip_cli)
  set(EMOLIP_HOSTILE_DIR ${CMAKE_CURRENT_BINARY_DIR}/hostile)
  file(MAKE_DIRECTORY ${EMOLIP_HOSTILE_DIR})
  add_test(NAME cli_hostile_unknown_symbols
    COMMAND sh -c "awk 'BEGIN { for (i = 0; i < 200000; i++) printf \"zq%d\\t5\\n\", i }' > unknown.tsv && \"$0\" synth -q unknown.tsv -o unknown.csv && test -s unknown.csv"
            $<TARGET_FILE:emolip_cli>
    WORKING_DIRECTORY ${EMOLIP_HOSTILE_DIR})
  set_tests_properties(cli_hostile_unknown_symbols PROPERTIES
    LABELS "hostile;cli" TIMEOUT 120)
  add_test(NAME cli_hostile_textgrid_count
    COMMAND sh -c "printf 'File type = \"ooTextFile\"\\nObject class = \"TextGrid\"\\n0\\n1\\n<exists>\\n10000000\\n' > count.TextGrid; \"$0\" synth count.TextGrid -o count.csv; test $? -eq 2"
            $<TARGET_FILE:emolip_cli>
    WORKING_DIRECTORY ${EMOLIP_HOSTILE_DIR})
  set_tests_properties(cli_hostile_textgrid_count PROPERTIES
    LABELS "hostile;cli" TIMEOUT 60
    PASS_REGULAR_EXPRESSION "count.TextGrid:6: the number of tiers \\(10000000\\) is more than the rest of the file holds")
endif()
