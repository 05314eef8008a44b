# eval.cmake: the tests of build-db, evaluate and tools/mocha_to_csv.py
# (included by tests/CMakeLists.txt).
#
#   eval        tests/eval/test_eval.py core: the build-db round trip on
#               synthetic recordings of a known database (targets given back
#               within stated tolerances), missing visemes and parameters
#               filled and reported, merging, evaluate's JSON, table and SVG
#               (r = 1 and RMSE ~ 0 on a synthesized utterance against
#               itself), malformed input, the converter on hand-made EMA
#   eval_mocha  the same script's MOCHA-TIMIT tests, on the utterance in
#               ../shared/eval/mocha-fsew0_001 beside the source tree: the
#               converter, evaluate with and without coarticulation, build-db
#               from continuous speech; reported as skipped when that
#               directory is absent (the project never needs it)
#
# Both run on the source tree's data (EMOLIP_DATA_DIR).

if(NOT TARGET emolip_cli)
  return()
endif()

find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "emolip: no Python 3; the evaluation tests are not registered")
  return()
endif()

set(EMOLIP_EVAL_TEST ${CMAKE_CURRENT_LIST_DIR}/eval/test_eval.py)
set(EMOLIP_MOCHA_DIR ${PROJECT_SOURCE_DIR}/../shared/eval/mocha-fsew0_001)

add_test(NAME eval
  COMMAND ${Python3_EXECUTABLE} ${EMOLIP_EVAL_TEST} $<TARGET_FILE:emolip_cli> core)
add_test(NAME eval_mocha
  COMMAND ${Python3_EXECUTABLE} ${EMOLIP_EVAL_TEST} $<TARGET_FILE:emolip_cli>
          mocha ${EMOLIP_MOCHA_DIR})
set_tests_properties(eval eval_mocha PROPERTIES
  ENVIRONMENT "EMOLIP_DATA_DIR=${PROJECT_SOURCE_DIR}"
  LABELS eval
  TIMEOUT 600)
set_tests_properties(eval_mocha PROPERTIES
  SKIP_REGULAR_EXPRESSION "skipping the MOCHA tests")
