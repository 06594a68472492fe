find_package(benchmark REQUIRED)

# The optional anchors (Boost.Interval, MPFI, OMPL) are comparisons, never
# requirements: each is used only when complete, that is found and every header
# directory and library file it names exists (Debian's omplConfig.cmake names
# libboost_serialization.so, libboost_filesystem.so and libboost_system.so, which
# libompl-dev does not pull in). A missing or incomplete anchor is said in one
# line and tubewatch_bench builds without that comparison. To leave one out on
# purpose: -DCMAKE_DISABLE_FIND_PACKAGE_Boost=ON, ..._MPFI=ON, ..._ompl=ON.

# tw_bench_missing(<out> <item>...): the items that do not exist. An item is a
# directory or library file (absolute path), a bare library name (searched like
# -l<name>), a target, a linker flag or a debug/optimized keyword (both taken
# as present).
function(tw_bench_missing out)
  set(missing)
  foreach(item IN LISTS ARGN)
    if(item STREQUAL "" OR item MATCHES "^(debug|optimized|general)$" OR item MATCHES "^-" OR TARGET "${item}")
      continue()
    endif()
    if(IS_ABSOLUTE "${item}")
      if(NOT EXISTS "${item}")
        list(APPEND missing "${item}")
      endif()
    else()
      find_library(tw_bench_lib NAMES "${item}" NO_CACHE)
      if(NOT tw_bench_lib)
        list(APPEND missing "lib${item}")
      endif()
    endif()
  endforeach()
  set(${out} "${missing}" PARENT_SCOPE)
endfunction()

# tw_bench_without(<anchor> <benchmarks> <reason>): the one line that says so.
function(tw_bench_without anchor benchmarks reason)
  message(STATUS "tubewatch_bench: without the ${anchor} comparison (${benchmarks}): ${reason}")
endfunction()

# Boost.Interval: header-only.
set(tw_have_boost OFF)
find_package(Boost 1.74 QUIET)
if(CMAKE_DISABLE_FIND_PACKAGE_Boost)
  tw_bench_without(Boost.Interval "Interval/*/boost" "CMAKE_DISABLE_FIND_PACKAGE_Boost is set")
elseif(NOT Boost_FOUND OR NOT TARGET Boost::headers)
  tw_bench_without(Boost.Interval "Interval/*/boost" "Boost >= 1.74 not found (Debian: libboost-dev)")
else()
  find_path(tw_boost_interval_dir boost/numeric/interval.hpp HINTS ${Boost_INCLUDE_DIRS} NO_CACHE)
  if(NOT tw_boost_interval_dir)
    tw_bench_without(Boost.Interval "Interval/*/boost" "boost/numeric/interval.hpp not found")
  else()
    set(tw_have_boost ON)
  endif()
endif()

# MPFI (with MPFR and GMP): the 53-bit interval library and the oracle of bench_interval.cpp.
set(tw_have_mpfi OFF)
if(CMAKE_DISABLE_FIND_PACKAGE_MPFI)
  tw_bench_without(MPFI "Interval/*/mpfi" "CMAKE_DISABLE_FIND_PACKAGE_MPFI is set")
else()
  find_library(MPFI_LIB mpfi)
  find_library(MPFR_LIB mpfr)
  find_library(GMP_LIB gmp)
  find_path(MPFI_INCLUDE_DIR mpfi.h)
  find_path(MPFR_INCLUDE_DIR mpfr.h)
  find_path(GMP_INCLUDE_DIR gmp.h)
  set(tw_mpfi_missing)
  foreach(v IN ITEMS MPFI_LIB MPFR_LIB GMP_LIB MPFI_INCLUDE_DIR MPFR_INCLUDE_DIR GMP_INCLUDE_DIR)
    if(NOT ${v})
      list(APPEND tw_mpfi_missing "${v} not found")
    else()
      tw_bench_missing(m "${${v}}")
      list(TRANSFORM m PREPEND "missing ")
      list(APPEND tw_mpfi_missing ${m})
    endif()
  endforeach()
  if(tw_mpfi_missing)
    list(JOIN tw_mpfi_missing ", " tw_mpfi_missing)
    tw_bench_without(MPFI "Interval/*/mpfi" "${tw_mpfi_missing} (Debian: libmpfi-dev)")
  else()
    set(tw_have_mpfi ON)
  endif()
endif()

# OMPL: Debian's config names its Boost libraries and ODE by absolute path or name.
set(tw_have_ompl OFF)
find_package(ompl QUIET)
if(CMAKE_DISABLE_FIND_PACKAGE_ompl)
  tw_bench_without(OMPL "PlanningVsOmpl, OmplCostOn40Seeds" "CMAKE_DISABLE_FIND_PACKAGE_ompl is set")
elseif(NOT ompl_FOUND)
  tw_bench_without(OMPL "PlanningVsOmpl, OmplCostOn40Seeds" "OMPL not found (Debian: libompl-dev)")
else()
  tw_bench_missing(tw_ompl_missing ${OMPL_INCLUDE_DIRS} ${OMPL_LIBRARIES})
  if(tw_ompl_missing)
    list(JOIN tw_ompl_missing ", " tw_ompl_missing)
    tw_bench_without(OMPL "PlanningVsOmpl, OmplCostOn40Seeds"
                     "its config names files that do not exist: ${tw_ompl_missing} (scripts/setup-debian.sh installs them)")
  else()
    set(tw_have_ompl ON)
  endif()
endif()

# All benchmark sources of bench/ go into one program, tubewatch_bench, so that
# `tubewatch_bench --benchmark_filter=DroneTube --benchmark_format=json` compares
# versions. Optional anchors are announced to the sources by compile
# definitions (TUBEWATCH_BENCH_HAVE_BOOST, TUBEWATCH_BENCH_HAVE_MPFI,
# TUBEWATCH_HAVE_OMPL); a source guards the code that needs one with
# #if defined(...), so every source always compiles.
# The comparison programs of bench/comparisons/ print tables, one program each.
add_executable(tubewatch_compare_certified_planning comparisons/compare_certified_planning.cpp)
target_link_libraries(tubewatch_compare_certified_planning PRIVATE tubewatch)
set_target_properties(tubewatch_compare_certified_planning PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(tubewatch_compare_certified_planning PRIVATE TUBEWATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(tubewatch_probe_switching comparisons/probe_switch_superposition.cpp)
target_link_libraries(tubewatch_probe_switching PRIVATE tubewatch)
set_target_properties(tubewatch_probe_switching PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(tubewatch_probe_switching PRIVATE TUBEWATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT bench_srcs)
  return()
endif()
add_executable(tubewatch_bench ${bench_srcs})
target_link_libraries(tubewatch_bench PRIVATE tubewatch benchmark::benchmark_main)
set_target_properties(tubewatch_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(tubewatch_bench PRIVATE
  TUBEWATCH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  TUBEWATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(tw_have_boost)
  target_link_libraries(tubewatch_bench PRIVATE Boost::headers)
  target_compile_definitions(tubewatch_bench PRIVATE TUBEWATCH_BENCH_HAVE_BOOST=1)
endif()
if(tw_have_mpfi)
  target_include_directories(tubewatch_bench SYSTEM PRIVATE ${MPFI_INCLUDE_DIR} ${MPFR_INCLUDE_DIR} ${GMP_INCLUDE_DIR})
  target_link_libraries(tubewatch_bench PRIVATE ${MPFI_LIB} ${MPFR_LIB} ${GMP_LIB})
  target_compile_definitions(tubewatch_bench PRIVATE TUBEWATCH_BENCH_HAVE_MPFI=1)
endif()
if(tw_have_ompl)  # bench_planning.cpp: the OMPL comparison (bench only, never the library)
  target_include_directories(tubewatch_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(tubewatch_bench PRIVATE ${OMPL_LIBRARIES})
  target_compile_definitions(tubewatch_bench PRIVATE TUBEWATCH_HAVE_OMPL=1)
endif()

add_executable(tubewatch_probe_zonotope_route comparisons/probe_zonotope_route.cpp)
target_link_libraries(tubewatch_probe_zonotope_route PRIVATE tubewatch)
set_target_properties(tubewatch_probe_zonotope_route PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(tubewatch_probe_zonotope_route PRIVATE TUBEWATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
