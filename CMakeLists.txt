# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.22)
project(quadsoccer VERSION 0.1.0 LANGUAGES C CXX
  DESCRIPTION "simulated quadruped robots playing RoboCup-98 soccer over DDS (Apache-2.0)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Optimised builds use -O3; invariants are checked by QS_CHECK, which stays on.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")

option(QS_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
set(QS_WARNINGS -Wall -Wextra)
if(QS_WERROR)
  list(APPEND QS_WARNINGS -Werror)
  # GCC 12 reports -Wrestrict falsely inside std::string's operator+ at -O3 (GCC bug 105329):
  # it stays a warning, shown, but does not fail the build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    list(APPEND QS_WARNINGS -Wno-error=restrict)
  endif()
endif()

find_package(CycloneDDS REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(tinyxml2 REQUIRED)  # merging a user's DDS configuration into the project's (common/dds)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

# OpenCV: Debian's split -dev packages (core, imgproc, imgcodecs) ship no CMake config.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs)
  find_library(OPENCV_${m}_LIB opencv_${m} REQUIRED)
endforeach()
add_library(qs_opencv INTERFACE)
target_include_directories(qs_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
target_link_libraries(qs_opencv INTERFACE ${OPENCV_core_LIB} ${OPENCV_imgproc_LIB} ${OPENCV_imgcodecs_LIB})

enable_testing()
include(cmake/QuadsoccerPackage.cmake)
qs_install_dev(TARGETS qs_opencv)  # the vision's OpenCV, for the installed qs_vision
include(GoogleTest)

# qs_add_test(NAME SOURCES... LIBS ...): one GoogleTest binary registered with CTest.
function(qs_add_test name)
  # PROPERTIES: more test properties for every test of the binary (e.g. FIXTURES_REQUIRED x)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${QS_WARNINGS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30
    PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}" ENVIRONMENT "QS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    ${T_PROPERTIES})
  # one variable only: gtest_discover_tests splits a list. The build path reaches tests
  # through qs_testing, where both paths are compiled in as fallbacks.
endfunction()

# the programs cmake --install installs (cmake/install_programs.cmake); the suite checks
# each one's command line (tests/integration/bad_input_test.cpp)
set(QS_INSTALLED_PROGRAMS
  quadsoccer-launch quadsoccer-sim quadsoccer-robot quadsoccer-monitor quadsoccer-replay
  quadsoccer-view quadsoccer-vision quadsoccer-calibrate quadsoccer-gait-test quadsoccer-deploy
  quadsoccer-config-doc
  # benchmarks and measuring tools: programs that print figures (docs/performance.md)
  match_bench dds_latency_bench physics_bench render_bench vision_bench vision_accuracy
  viewer_bench recording_bench strategy_bench localisation_replay gait_stability)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(services)
add_subdirectory(tools)
add_subdirectory(examples)
qs_install_package()
add_subdirectory(tests)

# cmake --install and the Debian package (cpack -G DEB, ./quadsoccer package)
include(cmake/install_programs.cmake)
include(cmake/package.cmake)
