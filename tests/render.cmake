# render.cmake: the tests of the render command (included by
# tests/CMakeLists.txt).
#
#   render          tests/render/test_render.py: the single-frame SVG and the
#                   contact sheet parse as XML; the lip geometry at a frame of
#                   /a/ of examples/mamma.segs is more open than at a frame of
#                   /m/ (feature points 2.2/2.3 and the mouth path); .fap and
#                   JSON inputs, side by side, errors, the page's contents
#   render_browser  tests/render/test_browser.py: the player page in headless
#                   Chromium (DevTools protocol over a pipe, --dump-dom): it
#                   loads, plays, pauses, scrubs, plays on the audio clock, and
#                   the mouth measured in the page (SVG geometry and screenshot
#                   pixels) is more open at /a/ than at /m/; skipped (77)
#                   without chromium
#
# Both run on the source tree's data (EMOLIP_DATA_DIR).

if(NOT TARGET emolip_cli)
  return()
endif()

find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "emolip: no Python 3; the render tests are not registered")
  return()
endif()

add_test(NAME render
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/render/test_render.py
          $<TARGET_FILE:emolip_cli>)
add_test(NAME render_browser
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/render/test_browser.py
          $<TARGET_FILE:emolip_cli>)
set_tests_properties(render render_browser PROPERTIES
  ENVIRONMENT "EMOLIP_DATA_DIR=${PROJECT_SOURCE_DIR}"
  LABELS render
  TIMEOUT 180)
set_tests_properties(render_browser PROPERTIES SKIP_RETURN_CODE 77)
