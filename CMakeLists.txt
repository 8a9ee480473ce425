cmake_minimum_required(VERSION 3.25)
project(fieldtrack VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the solver timings and the real-time factor are part of the product.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FIELDTRACK_NATIVE "Tune for this CPU (-march=native); the default build is portable" OFF)
option(FIELDTRACK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FIELDTRACK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FIELDTRACK_PYTHON "Build the Python module fieldtrack (pybind11, NumPy)" ON)

add_compile_options(-Wall -Wextra -Werror)

# Sanitizer flavour (docs/design.md, "Sanitizer and fuzz builds"): e.g. address,undefined. -O1 keeps
# it fast enough for the whole test suite; UBSan does not recover, so undefined behaviour fails
# the test that meets it. Its own build directory (build-asan), never the Release one.
set(FIELDTRACK_SANITIZE "" CACHE STRING "Sanitizers to build with (e.g. address,undefined); empty: none")
# libFuzzer targets (tests/fuzz/), clang only: -fsanitize=fuzzer,address,undefined.
option(FIELDTRACK_FUZZ "Build the libFuzzer targets of the parsers (clang, build-san)" OFF)
if(FIELDTRACK_FUZZ AND NOT FIELDTRACK_SANITIZE)
  set(FIELDTRACK_SANITIZE "address,undefined")
endif()
if(FIELDTRACK_SANITIZE)
  add_compile_options(-O1 -g -fno-omit-frame-pointer -fsanitize=${FIELDTRACK_SANITIZE}
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${FIELDTRACK_SANITIZE} -fno-sanitize-recover=all)
  if(FIELDTRACK_FUZZ)
    # The libraries get the coverage instrumentation; only the fuzz targets link libFuzzer's main.
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()
# Never -ffast-math: determinism and IEEE semantics are part of the contract
# (docs/design.md, section 10).
if(FIELDTRACK_NATIVE)
  add_compile_options(-march=native)
  # GCC 12's own AVX-512 headers self-initialize the result of _mm256_undefined_pd() (__Y = __Y),
  # and -Wmaybe-uninitialized reports it wherever Eigen's AVX-512 reductions are inlined: GCC bug
  # 105593, fixed for GCC 13. Only there is that warning left a warning rather than an error; the
  # portable build, which CI builds and tests, keeps it an error for our own code.
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-march=native")
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() {}"
                            FIELDTRACK_NATIVE_HAS_AVX512F)
  unset(CMAKE_REQUIRED_FLAGS)
  if(FIELDTRACK_NATIVE_HAS_AVX512F AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
     AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-error=maybe-uninitialized)
  endif()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(EIGEN3 REQUIRED IMPORTED_TARGET eigen3)
pkg_check_modules(YAMLCPP REQUIRED IMPORTED_TARGET yaml-cpp)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  pkg_check_modules(CLI11PC REQUIRED IMPORTED_TARGET CLI11)
  add_library(CLI11::CLI11 ALIAS PkgConfig::CLI11PC)
endif()
find_package(Threads REQUIRED)

# Version and commit, baked into summary.json and bench output. The header is written at configure
# time and again at every build (target ft_version), so it follows new commits and edits.
find_package(Git QUIET)
if(FIELDTRACK_NATIVE)
  set(FIELDTRACK_BUILD_FLAVOUR "${CMAKE_BUILD_TYPE}, native")
else()
  set(FIELDTRACK_BUILD_FLAVOUR "${CMAKE_BUILD_TYPE}, portable")
endif()
if(FIELDTRACK_SANITIZE)
  string(APPEND FIELDTRACK_BUILD_FLAVOUR ", sanitize=${FIELDTRACK_SANITIZE}")
endif()
set(FIELDTRACK_VERSION_ARGS
    -DTEMPLATE=${CMAKE_SOURCE_DIR}/engine/version.h.in
    -DOUTPUT=${CMAKE_BINARY_DIR}/generated/fieldtrack/version.h
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
    -DPROJECT_VERSION=${PROJECT_VERSION}
    -DFIELDTRACK_BUILD_FLAVOUR=${FIELDTRACK_BUILD_FLAVOUR})
execute_process(COMMAND ${CMAKE_COMMAND} ${FIELDTRACK_VERSION_ARGS}
                -P ${CMAKE_SOURCE_DIR}/scripts/write_version.cmake)
add_custom_target(ft_version
                  COMMAND ${CMAKE_COMMAND} ${FIELDTRACK_VERSION_ARGS}
                          -P ${CMAKE_SOURCE_DIR}/scripts/write_version.cmake
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/fieldtrack/version.h
                  VERBATIM)

include(GNUInstallDirs)
set(FIELDTRACK_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/fieldtrack)

add_subdirectory(engine)
add_subdirectory(terrain)
add_subdirectory(vehicle)
add_subdirectory(estimator)
add_subdirectory(controller)
add_subdirectory(render)
add_subdirectory(experiments)

# The Python module links the static libraries into a shared object, so their code must be
# position-independent; -fno-semantic-interposition lets the compiler call and inline the
# libraries' own functions directly, as in the executable (docs/results.md, Python module).
set(FIELDTRACK_LIBRARIES ft_engine ft_terrain ft_vehicle ft_estimator ft_controller ft_render
                         ft_video ft_experiments ft_cli)
if(FIELDTRACK_PYTHON)
  foreach(t ${FIELDTRACK_LIBRARIES})
    set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${t} PRIVATE -fno-semantic-interposition)
  endforeach()
  set(FIELDTRACK_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)  # the package in the build tree
  add_subdirectory(python)
endif()

include(cmake/install.cmake)

if(FIELDTRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FIELDTRACK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
