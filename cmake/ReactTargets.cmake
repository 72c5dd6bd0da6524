# Helpers shared by every project target.
#
# react_warnings: interface target carrying the project's warning flags. Generated code (IDL)
# does not link it; project code links it PRIVATE, so the flags never leak to dependants.
add_library(react_warnings INTERFACE)
target_compile_options(react_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
                       $<$<BOOL:${REACT_WERROR}>:-Werror>)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string operator+ at -O2 and
# above (GCC bug 105329); the warning is unusable there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(react_warnings INTERFACE -Wno-restrict)
endif()

# react_library(NAME SOURCES... [DEPS ...] [PRIVATE_DEPS ...])
# A library laid out as include/react/<lib>/ (public headers) and src/.
function(react_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  add_library(react::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE react_warnings ${ARG_PRIVATE_DEPS})
endfunction()

# react_executable(NAME SOURCES... [DEPS ...])
function(react_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE react_warnings ${ARG_DEPS})
endfunction()

# react_test(NAME SOURCES... [DEPS ...] [LABELS ...] [RESOURCE_LOCK name])
# A GoogleTest binary whose tests are discovered into CTest. Tests sharing a RESOURCE_LOCK never
# run at the same time (e.g. DDS tests: no two see each other's traffic whatever their ids).
function(react_test name)
  cmake_parse_arguments(ARG "" "RESOURCE_LOCK;TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE react_warnings GTest::gtest GTest::gtest_main ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE REACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             REACT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Test names are prefixed with the first label ("dds.", "config.", ...) so that
  # `ctest -R config` selects a library's tests as `ctest -L config` does.
  list(GET ARG_LABELS 0 prefix)
  set(lock)
  if(ARG_RESOURCE_LOCK)
    set(lock RESOURCE_LOCK ${ARG_RESOURCE_LOCK})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${prefix}."
                       PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT} ${lock})
endfunction()
include(GoogleTest)
