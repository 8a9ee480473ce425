find_package(GTest REQUIRED)
include(GoogleTest)

# ft_add_test(NAME [USES_STD_REGEX] [COST C] SOURCES... LIBS ...): one GoogleTest binary,
# registered with CTest. COST (CTest's scheduling weight) puts a long test first, so that on a
# clean tree, without CTest's timings of an earlier run, it does not start last and run alone.
function(ft_add_test name)
  cmake_parse_arguments(ARG "USES_STD_REGEX" "COST" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if(ARG_USES_STD_REGEX AND FIELDTRACK_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 at -O1 under ASan reports -Wmaybe-uninitialized inside <regex>: the std::function
    # members of a regex automaton state (bits/std_function.h:247 and :405), the library's code,
    # not ours. The warning is placed in bits/std_function.h, so a pragma around `#include <regex>`
    # would hold only where no earlier header pulled that file in; instead this one flag is
    # dropped for the test binaries that use std::regex, only in the sanitizer flavour. The
    # Release build (-O3, where the same warning runs) keeps it for them.
    target_compile_options(${name} PRIVATE -Wno-maybe-uninitialized)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  set(cost 0)
  if(ARG_COST)
    set(cost ${ARG_COST})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" COST ${cost} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(engine)
add_subdirectory(estimator)
add_subdirectory(terrain)
add_subdirectory(vehicle)
add_subdirectory(controller)
add_subdirectory(render)
add_subdirectory(experiments)
add_subdirectory(examples)
if(FIELDTRACK_PYTHON)
  add_subdirectory(python)
endif()
