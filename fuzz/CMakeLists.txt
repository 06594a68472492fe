# libFuzzer targets, one per reader of outside input (option TUBEWATCH_FUZZ, clang
# only; the top-level CMakeLists.txt compiles the whole library with
# -fsanitize=fuzzer-no-link,address,undefined then). Run them with
# scripts/fuzz.sh, which builds the seed corpora (from examples/ and ../shared/data)
# and the dictionaries of this folder into the build tree.
#
#   fuzz_scene        scene YAML        parse_scene          scene/scene_file.hpp
#   fuzz_model        model YAML        parse_model          io/model_file.hpp
#   fuzz_mission      mission YAML      parse_mission_file   mission/mission.hpp
#   fuzz_flight_log   flight log CSV    read_flight_log      io/flight_log_csv.hpp (both formats)
#   fuzz_path_csv     path CSV          read_path_csv        io/path_csv.hpp
#   fuzz_tello_state  Tello state text  parse_tello_state    tello/tello_state.hpp
#   fuzz_ulog         PX4 ULog          parse_ulog, px4_flight_log  io/ulog.hpp, io/px4_flight_log.hpp
#   fuzz_certificate  certificate JSON  parse_certificate    certification/certificate_file.hpp
set(tw_fuzz_targets scene model mission flight_log path_csv tello_state ulog certificate)
set(tw_fuzz_libs_scene tubewatch_scene)
set(tw_fuzz_libs_model tubewatch_io tubewatch_models)   # UncertainModel::validate
set(tw_fuzz_libs_mission tubewatch_mission)
set(tw_fuzz_libs_flight_log tubewatch_io)
set(tw_fuzz_libs_path_csv tubewatch_io)
set(tw_fuzz_libs_tello_state tubewatch_tello)
set(tw_fuzz_libs_ulog tubewatch_io)
set(tw_fuzz_libs_certificate tubewatch_certification)
if(TUBEWATCH_ROS)
  #   fuzz_rosbag     ROS 1 bag         read_flight_bag      ros/include/tubewatch_ros/flight_bag.hpp
  # (scripts/fuzz.sh --ros). Its findings are fixed (fuzz/fuzz_rosbag.cpp says
  # which). rosbag's API reads files only, so each input is a file written and a
  # bag opened: about 1,000 executions a second, so its long job takes ~3 hours.
  list(APPEND tw_fuzz_targets rosbag)
  set(tw_fuzz_libs_rosbag tubewatch_ros_bag)
endif()

foreach(t IN LISTS tw_fuzz_targets)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE ${tw_fuzz_libs_${t}})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  # The long job (issue 13: 10^7 executions per target), label `long`:
  #   ctest --test-dir build-fuzz -L long --output-on-failure
  add_test(NAME fuzz_long_${t}
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build-dir ${CMAKE_BINARY_DIR} --no-build --jobs 1
                   --runs 10000000 --targets ${t}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # One at a time even under ctest -j: each one keeps a core busy for hours.
  set_tests_properties(fuzz_long_${t} PROPERTIES LABELS "long;fuzz" TIMEOUT 14400 RUN_SERIAL TRUE)
endforeach()
