# ROS 1 parts of tubewatch (option TUBEWATCH_ROS, off by default): rosbag I/O, RViz
# markers, the `tubewatch_ros` program and the `tubewatch_node` ROS node. The core
# library never includes anything from here. Debian 12 packages: see
# scripts/setup-debian.sh --ros. Tests carry the ctest label `ros`.

# rosbag_storage's CMake config looks Python 3 up; on this platform the ROS python
# modules live under /usr/bin/python3, not under another python found first on PATH.
if(NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 of the ROS tools")
endif()

# Only the libraries are looked up with their (catkin-generated) CMake configs. The
# message packages are header-only: their configs would pull catkin in (which wants
# catkin_pkg under whatever python is first on PATH, and adds its own test targets),
# so their headers are only checked for.
set(TW_ROS_INCLUDE_DIRS "")
set(TW_ROS_LIBRARIES "")
foreach(pkg IN ITEMS roscpp rosbag rosbag_storage)
  find_package(${pkg} REQUIRED)
  list(APPEND TW_ROS_INCLUDE_DIRS ${${pkg}_INCLUDE_DIRS})
  list(APPEND TW_ROS_LIBRARIES ${${pkg}_LIBRARIES})
endforeach()
foreach(hdr IN ITEMS std_msgs/String.h geometry_msgs/PoseStamped.h nav_msgs/Path.h
                     visualization_msgs/MarkerArray.h)
  string(MAKE_C_IDENTIFIER ${hdr} var)
  find_path(TW_${var}_DIR ${hdr} REQUIRED)
  list(APPEND TW_ROS_INCLUDE_DIRS ${TW_${var}_DIR})
endforeach()
list(REMOVE_DUPLICATES TW_ROS_INCLUDE_DIRS)

# Two halves (plain_types.hpp says why): ROS 1 message headers need C++17 (they use
# std::allocator<void>::rebind, removed in C++20), tubewatch is C++20. They meet only
# through plain types.
#   tubewatch_ros_io  C++17, includes ROS: rosbag records, RViz messages
#   tubewatch_ros     C++20, includes tubewatch: FlightLog <-> bag, tubes as boxes,
#                     the node's logic (NodeCore, TubePredictor, NodeFacade) and its
#                     direct Tello driver (TelloDriver over TelloClient)
add_library(tubewatch_ros_io STATIC src/bag_records.cpp src/bag_structure.cpp src/ros_messages.cpp)
set_target_properties(tubewatch_ros_io PROPERTIES CXX_STANDARD 17)
target_include_directories(tubewatch_ros_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# ROS headers are not -Wpedantic clean: SYSTEM keeps their warnings out of ours.
target_include_directories(tubewatch_ros_io SYSTEM PUBLIC ${TW_ROS_INCLUDE_DIRS})
# bag_structure.cpp decompresses chunks with the libraries rosbag uses (bz2, roslz4).
find_package(BZip2 REQUIRED)
find_path(TW_ROSLZ4_INCLUDE_DIR roslz4/lz4s.h REQUIRED)
find_library(TW_ROSLZ4_LIBRARY roslz4 REQUIRED)
target_include_directories(tubewatch_ros_io SYSTEM PRIVATE ${TW_ROSLZ4_INCLUDE_DIR})
target_link_libraries(tubewatch_ros_io PUBLIC tubewatch_core ${TW_ROS_LIBRARIES} BZip2::BZip2 ${TW_ROSLZ4_LIBRARY})

# The bag <-> FlightLog reader and writer alone (C++20, over tubewatch_io): what
# fuzz_rosbag links, so that the fuzz build does not compile the whole library.
add_library(tubewatch_ros_bag STATIC src/flight_bag.cpp)
target_link_libraries(tubewatch_ros_bag PUBLIC tubewatch_io tubewatch_ros_io)

add_library(tubewatch_ros STATIC
  src/tube_boxes.cpp
  src/tube_predictor.cpp
  src/node_core.cpp
  src/node_facade.cpp
  src/tello_driver.cpp)
target_link_libraries(tubewatch_ros PUBLIC tubewatch tubewatch_tello tubewatch_ros_bag tubewatch_ros_io)

# The command-line program for bags (C++20; the core `tubewatch` program does not link ROS).
add_executable(tubewatch_ros_cli apps/tubewatch_ros.cpp)
set_target_properties(tubewatch_ros_cli PROPERTIES OUTPUT_NAME tubewatch_ros
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(tubewatch_ros_cli PRIVATE tubewatch_ros CLI11::CLI11)
target_compile_definitions(tubewatch_ros_cli PRIVATE
  TUBEWATCH_CLI="$<TARGET_FILE:tubewatch_cli>")
add_dependencies(tubewatch_ros_cli tubewatch_cli)

# The ROS node (C++17: ROS headers; its logic through NodeFacade).
add_executable(tubewatch_node apps/tubewatch_node.cpp)
set_target_properties(tubewatch_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      CXX_STANDARD 17)
target_link_libraries(tubewatch_node PRIVATE tubewatch_ros tubewatch_ros_io)

# roslaunch finds a node by package: <build>/ros_package/tubewatch is a package
# `tubewatch` holding only its manifest and a link to the node, so that
# ROS_PACKAGE_PATH=<build>/ros_package makes ros/launch/tubewatch.launch work
# without catkin and without writing into the source tree.
set(TW_ROS_PACKAGE_DIR ${CMAKE_BINARY_DIR}/ros_package/tubewatch)
configure_file(package.xml.in ${TW_ROS_PACKAGE_DIR}/package.xml COPYONLY)
add_custom_command(TARGET tubewatch_node POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:tubewatch_node> ${TW_ROS_PACKAGE_DIR}/tubewatch_node
  VERBATIM)

if(TUBEWATCH_BUILD_TESTS)
  find_package(GTest REQUIRED)  # imported targets are local to tests/: look them up here too
  include(GoogleTest)
  file(GLOB ros_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.cpp)
  foreach(src IN LISTS ros_tests)
    get_filename_component(tname ${src} NAME_WE)
    add_executable(${tname} ${src})
    target_link_libraries(${tname} PRIVATE tubewatch_ros tubewatch_test_support GTest::gtest_main)
    # test_ros_api_*: rosbag's own API (ROS headers), so C++17 like the io half.
    if(tname MATCHES "^test_ros_api_")
      set_target_properties(${tname} PROPERTIES CXX_STANDARD 17)
    endif()
    add_dependencies(${tname} tubewatch_ros_cli tubewatch_cli tubewatch_node)
    target_compile_definitions(${tname} PRIVATE
      TUBEWATCH_CLI="$<TARGET_FILE:tubewatch_cli>"
      TUBEWATCH_ROS_CLI="$<TARGET_FILE:tubewatch_ros_cli>"
      TUBEWATCH_NODE="$<TARGET_FILE:tubewatch_node>"
      TUBEWATCH_ROS_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests")
    gtest_discover_tests(${tname}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      TEST_FILTER "-*Long*"
      PROPERTIES LABELS "ros"
      DISCOVERY_TIMEOUT 60)
  endforeach()
  # The live test: a ROS master on 127.0.0.1, the node, poses played, outputs checked.
  add_test(NAME ros_node_live
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/node_live_test.sh
                   $<TARGET_FILE:tubewatch_node> ${CMAKE_CURRENT_SOURCE_DIR}/tests
                   $<TARGET_FILE:tubewatch_ros_cli> ${TUBEWATCH_SHARED_DIR})
  set_tests_properties(ros_node_live PROPERTIES LABELS "ros" TIMEOUT 120)
  # The launch file parses and resolves the node (roslaunch --dump-params / --args:
  # no master needed).
  add_test(NAME ros_launch_file
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/launch_file_test.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/launch/tubewatch.launch ${CMAKE_BINARY_DIR}/ros_package
                   $<TARGET_FILE:tubewatch_node>)
  set_tests_properties(ros_launch_file PROPERTIES LABELS "ros" TIMEOUT 60)
endif()
