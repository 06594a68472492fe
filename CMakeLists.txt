cmake_minimum_required(VERSION 3.25)
project(tubewatch VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Guaranteed trajectory monitoring for a drone with interval analysis")

# ---------------------------------------------------------------------------
# Language and warnings
# ---------------------------------------------------------------------------
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)            # -std=c++20, not gnu++20
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TUBEWATCH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(TUBEWATCH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TUBEWATCH_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(TUBEWATCH_ROS "Build the ROS 1 parts (rosbag I/O, tubewatch_node)" OFF)
option(TUBEWATCH_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)
option(TUBEWATCH_PYTHON "Build the Python module tubewatch._core (pybind11; `pip install .` sets it)" OFF)
# Position-independent code always: the static libraries also go into the Python
# module, and one setting for every build means switching TUBEWATCH_PYTHON on in a
# tree (scripts/test.sh after scripts/demo.sh) rebuilds nothing but the module.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Soundness of the interval arithmetic rests on these flags (see
# include/tubewatch/arithmetic/rounding.hpp): IEEE 754 double arithmetic with
# round-to-nearest, no excess precision (x86-64 SSE2), no contraction of a*b+c
# into an FMA, no value-changing "fast math". They are PUBLIC so that every
# translation unit that instantiates the inline arithmetic gets them.
add_library(tubewatch_flags INTERFACE)
target_compile_options(tubewatch_flags INTERFACE
  -Wall -Wextra -Wpedantic
  -ffp-contract=off -fno-fast-math)
if(TUBEWATCH_SANITIZE)
  target_compile_options(tubewatch_flags INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(tubewatch_flags INTERFACE -fsanitize=address,undefined)
endif()
if(TUBEWATCH_FUZZ)
  # libFuzzer ships with clang only (Debian: clang, libclang-rt-14-dev).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TUBEWATCH_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with CXX=clang++ (scripts/fuzz.sh does)")
  endif()
  # The whole library gets libFuzzer's coverage instrumentation and ASan + UBSan
  # (a UBSan report aborts, so the fuzzer sees it); the fuzz targets add the
  # libFuzzer runtime and its main() (fuzz/CMakeLists.txt).
  target_compile_options(tubewatch_flags INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(tubewatch_flags INTERFACE -fsanitize=address,undefined)
endif()

# ---------------------------------------------------------------------------
# Dependencies (all Debian packages, installed by scripts/setup-debian.sh)
# ---------------------------------------------------------------------------
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/tubewatch/version.hpp @ONLY)

# ---------------------------------------------------------------------------
# The library, one static library per layer (DESIGN.md): a layer links only the
# layers below it. `tubewatch::tubewatch` is the whole library for users.
# ---------------------------------------------------------------------------
function(tw_module name)
  cmake_parse_arguments(M "" "" "DEPS;LIBS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(srcs)
    add_library(tubewatch_${name} STATIC ${srcs})
    set(scope PUBLIC)
  else()
    add_library(tubewatch_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(tubewatch_${name} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
  target_link_libraries(tubewatch_${name} ${scope} tubewatch_flags)
  foreach(d IN LISTS M_DEPS)
    target_link_libraries(tubewatch_${name} ${scope} tubewatch_${d})
  endforeach()
  if(M_LIBS)
    target_link_libraries(tubewatch_${name} ${scope} ${M_LIBS})
  endif()
  add_library(tubewatch::${name} ALIAS tubewatch_${name})
endfunction()

tw_module(core)
tw_module(arithmetic  DEPS core)
tw_module(integration DEPS arithmetic)
# Eigen: the QR frame of qr_condensation.cpp only (not in any header).
target_link_libraries(tubewatch_integration PRIVATE Eigen3::Eigen)
tw_module(geometry    DEPS core)
tw_module(scene       DEPS geometry arithmetic LIBS yaml-cpp)
tw_module(planning    DEPS scene LIBS nanoflann::nanoflann)
tw_module(control     DEPS core)
tw_module(io          DEPS scene control LIBS yaml-cpp nlohmann_json::nlohmann_json)
tw_module(simulation  DEPS control scene io)
tw_module(models      DEPS arithmetic geometry io LIBS yaml-cpp)
tw_module(monitoring  DEPS integration scene control io simulation models)
tw_module(identification DEPS monitoring simulation)
tw_module(report      DEPS monitoring planning mission)
include(cmake/Viewer.cmake)
target_sources(tubewatch_report PRIVATE ${TUBEWATCH_VIEWER_SOURCE})
tw_module(certification DEPS monitoring planning)
tw_module(mission     DEPS monitoring planning simulation certification)
tw_module(tello       DEPS core geometry LIBS Threads::Threads)
tw_module(pipeline    DEPS report simulation identification)

add_library(tubewatch INTERFACE)
target_link_libraries(tubewatch INTERFACE
  tubewatch_core tubewatch_arithmetic tubewatch_integration tubewatch_geometry
  tubewatch_scene tubewatch_planning tubewatch_control tubewatch_io
  tubewatch_simulation tubewatch_models tubewatch_monitoring tubewatch_identification tubewatch_report tubewatch_tello
  tubewatch_certification tubewatch_mission tubewatch_pipeline)
add_library(tubewatch::tubewatch ALIAS tubewatch)

# ---------------------------------------------------------------------------
# The Python module (python/, setup.py): pybind11 over the library.
# ---------------------------------------------------------------------------
if(TUBEWATCH_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  # NO_EXTRAS: no link-time optimisation (a minute of serial LTO on 2 cores).
  pybind11_add_module(tubewatch_python MODULE NO_EXTRAS ${PROJECT_SOURCE_DIR}/python/src/module.cpp)
  # The package assembled in build/python/tubewatch/ (the module beside the .py
  # files): PYTHONPATH=build/python imports it; setup.py copies the module from there.
  set_target_properties(tubewatch_python PROPERTIES OUTPUT_NAME _core
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/tubewatch)
  target_link_libraries(tubewatch_python PRIVATE tubewatch tubewatch_flags)
  file(GLOB tw_py_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/tubewatch/*.py)
  foreach(f IN LISTS tw_py_sources)
    get_filename_component(n ${f} NAME)
    add_custom_command(TARGET tubewatch_python POST_BUILD
                       COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${CMAKE_BINARY_DIR}/python/tubewatch/${n})
  endforeach()
endif()

# ---------------------------------------------------------------------------
# The command-line program: a thin layer over the library.
# ---------------------------------------------------------------------------
file(GLOB cli_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/tubewatch/*.cpp)
add_executable(tubewatch_cli ${cli_srcs})
set_target_properties(tubewatch_cli PROPERTIES OUTPUT_NAME tubewatch
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(tubewatch_cli PRIVATE tubewatch CLI11::CLI11)
# One translation unit for the whole program: CLI11 (header-only in Debian 12)
# costs some 10 s per file that uses it in Release and 35-80 s under the
# sanitizers, most of the CLI's build time; compiled once, it is paid once.
# The subcommand files keep distinct names in their anonymous namespaces.
set_target_properties(tubewatch_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_compile_definitions(tubewatch_cli PRIVATE
  TUBEWATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ---------------------------------------------------------------------------
# Tests and benchmarks
# ---------------------------------------------------------------------------
if(TUBEWATCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The ARCH-COMP problems as user programs (examples/arch; run as tests when the
# tests are built).
add_subdirectory(examples/arch)
if(TUBEWATCH_BUILD_BENCH AND NOT TUBEWATCH_SANITIZE)
  add_subdirectory(bench)
endif()
if(TUBEWATCH_ROS)
  add_subdirectory(ros)
endif()
if(TUBEWATCH_FUZZ)
  enable_testing()  # the long fuzz runs are ctest entries (label `long`)
  add_subdirectory(fuzz)
endif()
