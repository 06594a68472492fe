// libFuzzer target (ROS build only, TUBEWATCH_ROS): the rosbag flight reader
// (read_flight_bag, ros/include/tubewatch_ros/flight_bag.hpp) with its default
// topics. rosbag's API reads files only, so each input is written to a file of this
// process first. InputError is the documented answer to bad input; anything else is
// a finding. rosbag and roscpp_serialization are Debian's builds: the fuzzer gets no
// coverage from inside them and ASan sees only their allocations.
//
// Findings, fixed, their inputs kept in ros/tests/fuzz_regressions/ (read by
// RosBagApi.LengthsPastTheFileAreRefusedBeforeRosbagReadsThem): rosbag::Bag::open
// trusted a record's header length and allocated it (1.16 GB from a 9 KB input),
// read a header at an index_pos inside another record (2.3 GB), and
// ros::Header::parse read past a connection header whose field ran past it; the
// deserializer's StreamOverrunException (a message shorter than its type) escaped
// as an uncaught exception. read_bag_records now checks every length and position
// first (tubewatch_ros/bag_structure.hpp) and turns every ros::Exception into an
// InputError naming the topic and the message. The 10^7 run of 2026-12-22 found
// (both of its workers, after 2.3 and 2.5 million inputs) an index entry time past
// 2^32 s, for which rostime throws a std::runtime_error that is no ros::Exception;
// that too is an InputError now. Then, after about a million more inputs each, both
// workers found an index data record for a connection id that the index section
// never defines (rosbag dereferenced the missing connection: a SEGV); the
// structure check refuses it now (bag_structure.hpp).
//
// Speed: each rosbag::Bag owns a pluginlib loader, and opening a bag creates its
// encryptor plugin, so every input dlopen()ed librosbag_default_encryption_plugins
// and dlclose()d it when the bag went away: relocation, static destructors, and
// LeakSanitizer set off by the unload (126 executions a second with a 622-input
// corpus, 2026-12-22). One bag kept alive for the whole run, holding the same
// plugin, keeps the library loaded, so each input's open only finds it there: about
// 1,100 a second on the same corpus, leak check on. The inputs still go through the
// same open and read as the CLI's; only the library's lifetime changes. Most of
// what is left is bzip2's 3.6 MB decompressor per bz2 chunk, allocated twice (the
// structure check, then rosbag), and the file written per input.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include <rosbag/bag.h>

#include "tubewatch/core/error.hpp"
#include "tubewatch_ros/flight_bag.hpp"

namespace {

const std::filesystem::path& bag_path() {
  static const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("tubewatch_fuzz_rosbag_" + std::to_string(::getpid()) + ".bag");
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  // Holds the encryptor plugin (and so its shared library) for the process's life.
  static rosbag::Bag keeper;
  keeper.setEncryptorPlugin("rosbag/NoEncryptor");
  return 0;
}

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
