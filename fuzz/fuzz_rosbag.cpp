// libFuzzer target (ROS build only, TUBEWATCH_ROS): the rosbag flight reader
// (read_flight_bag, ros/include/tubewatch_ros/flight_bag.hpp) with its default
// topics. rosbag's API reads files only, so each input is written to a file of this
// process first. InputError is the documented answer to bad input; anything else is
// a finding. rosbag and roscpp_serialization are Debian's builds: the fuzzer gets no
// coverage from inside them and ASan sees only their allocations.
//
// Open finding (not fixed): rosbag::Bag::open trusts a record's header length and
// allocates it before checking it against the file (Bag::readHeader ->
// Buffer::ensureCapacity: malloc(1157627904) from a 15 KB input), an out-of-memory
// within seconds. A fix belongs before rosbag: a walk over the bag's records
// checking every length field against the file size (and chunk sizes before
// decompression), in read_bag_records. The target is also slow: 4 executions per
// second in its one 60 s run (a file written and a bag opened per input).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch_ros/flight_bag.hpp"

namespace {

const std::filesystem::path& bag_path() {
  static const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("tubewatch_fuzz_rosbag_" + std::to_string(::getpid()) + ".bag");
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(bag_path().c_str(), "wb");
  if (f == nullptr) return 0;
  const bool written = std::fwrite(data, 1, size, f) == size;
  if (std::fclose(f) != 0 || !written) return 0;
  try {
    (void)tubewatch::rosbridge::read_flight_bag(bag_path());
  } catch (const tubewatch::InputError&) {
  }
  return 0;
}
