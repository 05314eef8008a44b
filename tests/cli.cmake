# cli.cmake: the tests of the emolip program (included by tests/CMakeLists.txt).
#
#   cli           tests/cli/test_cli.py: commands, options, every input format
#                 (round trips and malformed files), every output format (an
#                 independent .fap reader), plot, info, check
#   cli_festival  the same script's Festival tests: say in Italian and English,
#                 "mostra" said equals "mostra" synthesized from its segments,
#                 standard input, --wav; reported as skipped without festival
#   frame_rate    tools/frame_rate.py --check: docs/MODEL.md's table of the
#                 peaks each frame rate shows is what the program gives
#   cli_numbers   tests/cli/test_numbers.c: the numbers and JSON strings of
#                 every text output (util.c, json.c) against printf
#
# Both run on the source tree's data (EMOLIP_DATA_DIR), never on an installed
# copy, so that they test the data they were written against.

if(NOT TARGET emolip_cli)
  return()
endif()

# The program's number and string writers, compiled into a test of their own
add_executable(test_cli_numbers ${CMAKE_CURRENT_LIST_DIR}/cli/test_numbers.c
               ${PROJECT_SOURCE_DIR}/src/cli/util.c ${PROJECT_SOURCE_DIR}/src/cli/json.c)
target_include_directories(test_cli_numbers PRIVATE ${PROJECT_SOURCE_DIR}/src/cli
                           ${CMAKE_CURRENT_LIST_DIR}/unit)
target_link_libraries(test_cli_numbers PRIVATE emolip_static m)
add_test(NAME cli_numbers COMMAND test_cli_numbers)
set_tests_properties(cli_numbers PROPERTIES LABELS cli)

find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "emolip: no Python 3; the CLI tests are not registered")
  return()
endif()

set(EMOLIP_CLI_TEST ${CMAKE_CURRENT_LIST_DIR}/cli/test_cli.py)

add_test(NAME cli
  COMMAND ${Python3_EXECUTABLE} ${EMOLIP_CLI_TEST} $<TARGET_FILE:emolip_cli> core)
add_test(NAME cli_festival
  COMMAND ${Python3_EXECUTABLE} ${EMOLIP_CLI_TEST} $<TARGET_FILE:emolip_cli>
          festival)
set_tests_properties(cli cli_festival PROPERTIES
  ENVIRONMENT "EMOLIP_DATA_DIR=${PROJECT_SOURCE_DIR}"
  LABELS cli
  TIMEOUT 600)
set_tests_properties(cli_festival PROPERTIES
  SKIP_REGULAR_EXPRESSION "skipping the Festival tests")

# docs/MODEL.md's table of what the frame rate costs is what the program gives
add_test(NAME frame_rate
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/frame_rate.py
          $<TARGET_FILE:emolip_cli> --check)
set_tests_properties(frame_rate PROPERTIES
  ENVIRONMENT "EMOLIP_DATA_DIR=${PROJECT_SOURCE_DIR}" LABELS cli)
