# Every tests/unit/test_*.c is one C test program, linked with the static
# library (so that it may also test internal stages through src/internal.h).
file(GLOB EMOLIP_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.c)
foreach(src ${EMOLIP_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src
                                             ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_link_libraries(${name} PRIVATE emolip_static m)
  target_compile_definitions(${name} PRIVATE
    EMOLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EMOLIP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# Further test groups register themselves from their own files.
file(GLOB EMOLIP_TEST_GROUPS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(group ${EMOLIP_TEST_GROUPS})
  include(${group})
endforeach()
