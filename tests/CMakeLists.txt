find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per layer: tests/<layer>/*.cpp -> test_<layer>.
# Tests find the shared data (paper, ITF1788, the authors' flight) through
# TUBEWATCH_SHARED_DIR; tests/support/shared_data.hpp skips with a visible
# message when it is absent, and fails instead when CI=true.
set(TUBEWATCH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Path of ../shared")

add_library(tubewatch_test_support INTERFACE)
target_include_directories(tubewatch_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(tubewatch_test_support INTERFACE
  TUBEWATCH_SHARED_DIR="${TUBEWATCH_SHARED_DIR}"
  TUBEWATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TUBEWATCH_BINARY_DIR="${CMAKE_BINARY_DIR}")

# The tests' precompiled header: GoogleTest's and the standard headers every test
# program includes, parsed once instead of in each of the ~120 programs (about 1 s
# of each one's compile: the sanitizer build of .ci/run compiles them all). Every
# test program has the same flags and definitions, so it can reuse this one
# (REUSE_FROM). The tests still include what they use; the header only saves time.
add_executable(tubewatch_test_pch support/precompiled.cpp)  # an executable: the same -fPIE as the tests
target_link_libraries(tubewatch_test_pch PRIVATE tubewatch tubewatch_test_support GTest::gtest_main)
target_compile_definitions(tubewatch_test_pch PRIVATE TUBEWATCH_CLI="$<TARGET_FILE:tubewatch_cli>")
target_precompile_headers(tubewatch_test_pch PRIVATE
  <gtest/gtest.h> <algorithm> <array> <cmath> <cstddef> <cstdint> <filesystem> <fstream> <functional>
  <map> <memory> <optional> <random> <set> <sstream> <string> <string_view> <utility> <vector>)

find_library(MPFI_LIB mpfi)
find_library(MPFR_LIB mpfr)
find_library(GMP_LIB gmp)

# One test program per file: tests/<layer>/test_<name>.cpp -> test_<name>, so that
# each suite builds on its own (`cmake --build build --target test_<name>`).
set(layers core arithmetic integration geometry scene planning control simulation io models monitoring identification certification report tello mission pipeline cli)
foreach(layer IN LISTS layers)
  file(GLOB tsrcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/test_*.cpp)
  foreach(src IN LISTS tsrcs)
    get_filename_component(tname ${src} NAME_WE)
    add_executable(${tname} ${src})
    target_link_libraries(${tname} PRIVATE tubewatch tubewatch_test_support GTest::gtest_main)
    if(layer STREQUAL "arithmetic" OR layer STREQUAL "integration")
      target_link_libraries(${tname} PRIVATE ${MPFI_LIB} ${MPFR_LIB} ${GMP_LIB})
    endif()
    if(layer STREQUAL "cli")
      add_dependencies(${tname} tubewatch_cli)
    endif()
    target_compile_definitions(${tname} PRIVATE TUBEWATCH_CLI="$<TARGET_FILE:tubewatch_cli>")
    target_precompile_headers(${tname} REUSE_FROM tubewatch_test_pch)
    # Suites or cases whose name contains "Long" are the long runs (10^5..10^6 random
    # cases): one ctest entry per program with the label `long`, excluded by
    # scripts/test.sh; run them by hand with `ctest --test-dir build -L long`.
    gtest_discover_tests(${tname}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      TEST_FILTER "-*Long*"
      PROPERTIES LABELS "${layer}"
      DISCOVERY_TIMEOUT 60)
    add_test(NAME long_${tname} COMMAND ${tname} --gtest_filter=*Long*
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(long_${tname} PROPERTIES LABELS "long;${layer}")
  endforeach()
endforeach()

# The closed-loop stepper's monotone tick has three rounding paths (TickRounding
# in closed_loop_stepper.hpp): the default run takes the fastest this CPU has;
# the regression suite runs once more on each path by name, so every path is
# compared with the reference on any machine (a path the CPU lacks resolves to
# the branchless one).
foreach(path IN ITEMS avx512 mxcsr branchless)
  add_test(NAME closed_loop_regression_${path} COMMAND test_closed_loop_regression --gtest_filter=-*Long*
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(closed_loop_regression_${path} PROPERTIES LABELS "monitoring"
                       ENVIRONMENT "TUBEWATCH_TICK_ROUNDING=${path}")
endforeach()

# The 3-D viewer in headless Chromium (tests/web/viewer_in_chromium.sh): skipped
# (77) where there is no chromium, failed on a CI machine without one.
if(TUBEWATCH_HAVE_VIEWER)
  add_test(NAME viewer_in_chromium
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/web/viewer_in_chromium.sh $<TARGET_FILE:tubewatch_cli>
                   ${CMAKE_CURRENT_BINARY_DIR}/viewer_in_chromium)
  # Label browser: the sanitizer run leaves it out (it tests the page, not the C++).
  set_tests_properties(viewer_in_chromium PROPERTIES LABELS "report;browser" SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The Python package (python/, issue 16): pytest against the CLI on the same
# inputs (PYTHONPATH=build/python, where the module and the .py files are put),
# `pip install .` into a venv, and the example script. Skipped (77) without
# pytest or matplotlib, failed on a CI machine without them.
if(TUBEWATCH_PYTHON)
  set(tw_py_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "TUBEWATCH_CLI=$<TARGET_FILE:tubewatch_cli>" "MPLBACKEND=Agg")
  add_test(NAME python_pytest
           COMMAND sh -c "${Python3_EXECUTABLE} -c 'import pytest' 2>/dev/null || { [ \"$CI\" = true ] && exit 1; echo 'SKIP: no pytest'; exit 77; }; exec ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME python_example_paper_table
           COMMAND sh -c "${Python3_EXECUTABLE} -c 'import matplotlib' 2>/dev/null || { [ \"$CI\" = true ] && exit 1; echo 'SKIP: no matplotlib'; exit 77; }; exec ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/paper_table.py --out ${CMAKE_CURRENT_BINARY_DIR}/paper_table_tube.png"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME python_pip_install COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test-pip-install.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(python_pytest python_example_paper_table PROPERTIES ENVIRONMENT "${tw_py_env}")
  set_tests_properties(python_pytest python_example_paper_table python_pip_install PROPERTIES
                       LABELS "python" SKIP_RETURN_CODE 77 TIMEOUT 900)
  # The install builds in the same tree: not beside the other Python tests.
  set_tests_properties(python_pip_install PROPERTIES RUN_SERIAL TRUE)
endif()
