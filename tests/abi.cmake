# abi.cmake: the tests of the contract itself (included by tests/CMakeLists.txt).
#
#   abi_header_c99[_gcc|_clang]  include/emolip.h alone compiles as C99 with
#                                -std=c99 -pedantic -Werror -Wall -Wextra
#   abi_header_cxx               ... and as C++11 (g++ or clang++, found here
#                                without enabling CXX)
#   abi_header_cxx_link          that C++ program linked against the shared
#                                library and run: C linkage (not in sanitized
#                                builds)
#   abi_exports                  the shared library's exported functions are
#                                exactly the header's EMOLIP_API functions
#   abi_version                  header macros = runtime = project(VERSION)
#   abi_version_bindings         ... = bindings' Cargo.toml / pyproject.toml
#                                and the generated emolip.pc
#   abi_version_cli              `emolip --version` prints the version
#   abi_status                   status codes pinned, texts distinct; the
#                                emolip_*_size() functions equal sizeof
#
# Every test that cannot run here (no C++ compiler, no Python, no nm) exits 77
# and is reported as skipped.

set(EMOLIP_ABI_DIR ${CMAKE_CURRENT_LIST_DIR}/abi)
set(EMOLIP_ABI_OUT ${CMAKE_CURRENT_BINARY_DIR}/abi)
set(EMOLIP_ABI_INCLUDE ${PROJECT_SOURCE_DIR}/include)

# A test that only says why it is skipped.
function(emolip_abi_skipped_test name why)
  add_test(NAME ${name} COMMAND sh -c "echo '${name}: ${why}: skipped'; exit 77")
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS abi)
endfunction()

# --- The header alone, as C99 ------------------------------------------------
add_test(NAME abi_header_c99
  COMMAND sh ${EMOLIP_ABI_DIR}/header_test.sh c ${CMAKE_C_COMPILER}
          ${EMOLIP_ABI_INCLUDE} ${EMOLIP_ABI_DIR}/header_c99.c
          ${EMOLIP_ABI_OUT}/c99)
set_tests_properties(abi_header_c99 PROPERTIES SKIP_RETURN_CODE 77 LABELS abi)
# The other common compiler too, when it is installed: their warnings differ.
if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
  find_program(EMOLIP_CLANG NAMES clang)
  if(EMOLIP_CLANG)
    add_test(NAME abi_header_c99_clang
      COMMAND sh ${EMOLIP_ABI_DIR}/header_test.sh c ${EMOLIP_CLANG}
              ${EMOLIP_ABI_INCLUDE} ${EMOLIP_ABI_DIR}/header_c99.c
              ${EMOLIP_ABI_OUT}/c99-clang)
    set_tests_properties(abi_header_c99_clang PROPERTIES
      SKIP_RETURN_CODE 77 LABELS abi)
  endif()
endif()
if(NOT CMAKE_C_COMPILER_ID STREQUAL "GNU")
  find_program(EMOLIP_GCC NAMES gcc)
  if(EMOLIP_GCC)
    add_test(NAME abi_header_c99_gcc
      COMMAND sh ${EMOLIP_ABI_DIR}/header_test.sh c ${EMOLIP_GCC}
              ${EMOLIP_ABI_INCLUDE} ${EMOLIP_ABI_DIR}/header_c99.c
              ${EMOLIP_ABI_OUT}/c99-gcc)
    set_tests_properties(abi_header_c99_gcc PROPERTIES
      SKIP_RETURN_CODE 77 LABELS abi)
  endif()
endif()

# --- The header alone, as C++11 ----------------------------------------------
# The C++ compiler of the C compiler's family first; CXX stays disabled.
if(CMAKE_C_COMPILER_ID STREQUAL "Clang")
  find_program(EMOLIP_HEADER_CXX NAMES clang++ g++ c++)
else()
  find_program(EMOLIP_HEADER_CXX NAMES g++ clang++ c++)
endif()
if(EMOLIP_HEADER_CXX)
  add_test(NAME abi_header_cxx
    COMMAND sh ${EMOLIP_ABI_DIR}/header_test.sh cxx ${EMOLIP_HEADER_CXX}
            ${EMOLIP_ABI_INCLUDE} ${EMOLIP_ABI_DIR}/header_cxx.cpp
            ${EMOLIP_ABI_OUT}/cxx)
  set_tests_properties(abi_header_cxx PROPERTIES SKIP_RETURN_CODE 77 LABELS abi)
  # The same program linked against the shared library and run: C linkage.
  # A plain C++ program cannot load a sanitized library, so not with
  # EMOLIP_SANITIZE.
  if(NOT EMOLIP_SANITIZE)
    add_test(NAME abi_header_cxx_link
      COMMAND sh ${EMOLIP_ABI_DIR}/header_test.sh cxx ${EMOLIP_HEADER_CXX}
              ${EMOLIP_ABI_INCLUDE} ${EMOLIP_ABI_DIR}/header_cxx.cpp
              ${EMOLIP_ABI_OUT}/cxx-link $<TARGET_FILE:emolip>)
    set_tests_properties(abi_header_cxx_link PROPERTIES
      SKIP_RETURN_CODE 77 LABELS abi)
  endif()
else()
  emolip_abi_skipped_test(abi_header_cxx "no C++ compiler (g++, clang++) found")
endif()

# --- C programs against the shared library -----------------------------------
# Linked with the shared library, not the static one: they test what a user
# of the installed library gets, through its exported symbols.
foreach(name abi_version abi_status)
  string(REPLACE "abi_" "test_" src ${name})
  add_executable(${name} ${EMOLIP_ABI_DIR}/${src}.c)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/unit)
  target_link_libraries(${name} PRIVATE emolip)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS abi)
endforeach()
target_compile_definitions(abi_version PRIVATE
  EMOLIP_CMAKE_VERSION="${PROJECT_VERSION}"
  EMOLIP_CMAKE_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
  EMOLIP_CMAKE_VERSION_MINOR=${PROJECT_VERSION_MINOR}
  EMOLIP_CMAKE_VERSION_PATCH=${PROJECT_VERSION_PATCH})

if(TARGET emolip_cli)
  add_test(NAME abi_version_cli COMMAND emolip_cli --version)
  string(REPLACE "." "\\." EMOLIP_ABI_VERSION_RE "${PROJECT_VERSION}")
  set_tests_properties(abi_version_cli PROPERTIES
    PASS_REGULAR_EXPRESSION "(^|[^0-9.])${EMOLIP_ABI_VERSION_RE}([^0-9.]|$)"
    LABELS abi)
endif()

# --- Python checks: exported symbols, the bindings' versions -----------------
find_package(Python3 COMPONENTS Interpreter QUIET)
set(EMOLIP_ABI_NM "${CMAKE_NM}")
if(NOT EMOLIP_ABI_NM)
  find_program(EMOLIP_ABI_NM NAMES nm)
endif()

if(NOT Python3_Interpreter_FOUND)
  emolip_abi_skipped_test(abi_exports "no Python 3 found")
  emolip_abi_skipped_test(abi_version_bindings "no Python 3 found")
else()
  if(EMOLIP_ABI_NM)
    add_test(NAME abi_exports
      COMMAND ${Python3_EXECUTABLE} ${EMOLIP_ABI_DIR}/check_exports.py
              --nm ${EMOLIP_ABI_NM} ${EMOLIP_ABI_INCLUDE}/emolip.h
              $<TARGET_FILE:emolip>)
    set_tests_properties(abi_exports PROPERTIES SKIP_RETURN_CODE 77 LABELS abi)
  else()
    emolip_abi_skipped_test(abi_exports "no nm found")
  endif()
  add_test(NAME abi_version_bindings
    COMMAND ${Python3_EXECUTABLE} ${EMOLIP_ABI_DIR}/check_versions.py
            --header ${EMOLIP_ABI_INCLUDE}/emolip.h
            --cmake-version ${PROJECT_VERSION}
            --source-dir ${PROJECT_SOURCE_DIR}
            --pkg-config ${PROJECT_BINARY_DIR}/emolip.pc)
  set_tests_properties(abi_version_bindings PROPERTIES
    SKIP_RETURN_CODE 77 LABELS abi)
endif()
