# fuzz.cmake: the fuzz targets (included by tests/CMakeLists.txt).
#
# Every target tests/fuzz/fuzz_<name>.c defines LLVMFuzzerTestOneInput. Two
# ways to build it:
#
#   fuzz_<name>_replay   always: the target linked with tests/fuzz/replay.c
#                        and the ordinary library; the test fuzz_corpus_<name>
#                        feeds it every file of tests/fuzz/corpus/<name>/, so
#                        each build (and the asan preset, under ASan and
#                        UBSan) replays the committed corpora.
#   fuzz_<name>          with EMOLIP_FUZZ=ON and clang: a libFuzzer program
#                        (-fsanitize=fuzzer,address,undefined) over its own
#                        instrumented copy of the library, so that the rest
#                        of the build is unchanged. The `fuzz` preset builds
#                        them in build-fuzz/; tests/fuzz/run.sh runs them.
#
# Targets: db (emolip_db_load_mem), lang (emolip_lang_load_mem), emotion
# (emolip_emotion_load_mem), writer (emolip_format_header/_frame/_frames), session
# (the session state machine), readers (emolip_phonemes_read: every phoneme format), rig
# (emolip_rig_load_mem, a rig's weights and cues).

option(EMOLIP_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

set(EMOLIP_FUZZ_DIR ${CMAKE_CURRENT_LIST_DIR}/fuzz)
set(EMOLIP_FUZZ_TARGETS db lang emotion writer session rig readers)

# Settings every build of a target shares.
function(emolip_fuzz_target_setup target name)
  target_include_directories(${target} PRIVATE
    ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src ${EMOLIP_FUZZ_DIR})
  target_compile_definitions(${target} PRIVATE
    EMOLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# --- Corpus replay under ctest ---------------------------------------------------
foreach(name ${EMOLIP_FUZZ_TARGETS})
  add_executable(fuzz_${name}_replay
    ${EMOLIP_FUZZ_DIR}/fuzz_${name}.c ${EMOLIP_FUZZ_DIR}/replay.c)
  emolip_fuzz_target_setup(fuzz_${name}_replay ${name})
  target_link_libraries(fuzz_${name}_replay PRIVATE emolip_static m)
  add_test(NAME fuzz_corpus_${name}
    COMMAND fuzz_${name}_replay ${EMOLIP_FUZZ_DIR}/corpus/${name})
  set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fuzz)
endforeach()

# --- libFuzzer programs ------------------------------------------------------------
if(EMOLIP_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EMOLIP_FUZZ needs clang (configure with "
                        "-DCMAKE_C_COMPILER=clang, or use the fuzz preset)")
  endif()
  set(EMOLIP_FUZZ_SANITIZERS -fsanitize=address,undefined
      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  # The library once more, instrumented for coverage and the sanitizers.
  set(EMOLIP_FUZZ_LIB_SOURCES)
  foreach(src ${EMOLIP_SOURCES})
    list(APPEND EMOLIP_FUZZ_LIB_SOURCES ${PROJECT_SOURCE_DIR}/${src})
  endforeach()
  add_library(emolip_fuzzlib STATIC ${EMOLIP_FUZZ_LIB_SOURCES})
  target_include_directories(emolip_fuzzlib PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(emolip_fuzzlib PRIVATE
    -fsanitize=fuzzer-no-link ${EMOLIP_FUZZ_SANITIZERS})
  target_link_libraries(emolip_fuzzlib PUBLIC m)
  foreach(name ${EMOLIP_FUZZ_TARGETS})
    add_executable(fuzz_${name} ${EMOLIP_FUZZ_DIR}/fuzz_${name}.c)
    emolip_fuzz_target_setup(fuzz_${name} ${name})
    target_compile_options(fuzz_${name} PRIVATE
      -fsanitize=fuzzer ${EMOLIP_FUZZ_SANITIZERS})
    target_link_options(fuzz_${name} PRIVATE
      -fsanitize=fuzzer ${EMOLIP_FUZZ_SANITIZERS})
    target_link_libraries(fuzz_${name} PRIVATE emolip_fuzzlib m)
  endforeach()
endif()
