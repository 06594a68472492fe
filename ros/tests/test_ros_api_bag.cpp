// The C++17 half against rosbag's own C++ API: records written by
// write_bag_records are read back message by message with rosbag::View, and
// bags written directly with rosbag (as a live `rosbag record` would) are read
// by read_bag_records. (C++17: includes ROS headers, see plain_types.hpp.)
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/Int32.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch_ros/bag_records.hpp"
#include "tubewatch_ros/bag_structure.hpp"

namespace tubewatch::rosbridge {
namespace {

std::string temp_bag(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("tubewatch-ros-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

ros::Time at_ns(std::int64_t ns) {
  return ros::Time(static_cast<std::uint32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000));
}

geometry_msgs::PoseStamped pose_msg(std::int64_t stamp_ns, double x, double y, double z) {
  geometry_msgs::PoseStamped p;
  p.header.stamp = at_ns(stamp_ns);
  p.header.frame_id = "world";
  p.pose.position.x = x;
  p.pose.position.y = y;
  p.pose.position.z = z;
  p.pose.orientation.w = 1.0;
  return p;
}

TEST(RosBagApi, RecordsReadBackWithRosbagView) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  BagFlightRecords rec;
  rec.pose_topic = "/vrpn_client_node/tello/pose";
  rec.time_origin_s = 1'000'000'000;
  for (int i = 0; i < 50; ++i) {
    const std::int64_t ns = 1'000'000'000LL * 1'000'000'000LL + 10'500'000LL * i;
    rec.poses.push_back({ns, {d(rng), d(rng), d(rng)}});
    rec.commands.push_back({ns, {d(rng), d(rng), d(rng)}});
    rec.waypoint_indices.push_back({ns, 16 - i / 10});
  }
  BagTopics topics;
  const std::string path = temp_bag("records.bag");
  write_bag_records(path, topics, rec, "world");

  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::map<std::string, std::string> types;
  for (const rosbag::ConnectionInfo* c : view.getConnections()) types[c->topic] = c->datatype;
  EXPECT_EQ(types[rec.pose_topic], "geometry_msgs/PoseStamped");
  EXPECT_EQ(types["/tello/cmd_vel"], "geometry_msgs/Twist");
  EXPECT_EQ(types["/tubewatch/waypoint_index"], "std_msgs/Int32");
  EXPECT_EQ(types["/tubewatch/time_origin"], "std_msgs/Time");
  EXPECT_EQ(types.count("/tubewatch/waypoint"), 0u);  // empty records are not written
  std::size_t poses = 0, cmds = 0;
  std::int64_t last_ns = 0;
  for (const rosbag::MessageInstance& m : view) {
    const std::int64_t ns = static_cast<std::int64_t>(m.getTime().sec) * 1000000000 + m.getTime().nsec;
    EXPECT_GE(ns, last_ns);  // time order: `rosbag play` replays it as flown
    last_ns = ns;
    if (auto p = m.instantiate<geometry_msgs::PoseStamped>()) {
      const auto& r = rec.poses.at(poses++);
      EXPECT_EQ(p->pose.position.x, r.value.x);
      EXPECT_EQ(p->pose.position.y, r.value.y);
      EXPECT_EQ(p->pose.position.z, r.value.z);
      EXPECT_EQ(p->header.stamp, at_ns(r.ns));
      EXPECT_EQ(p->header.frame_id, "world");
    } else if (auto c = m.instantiate<geometry_msgs::Twist>()) {
      const auto& r = rec.commands.at(cmds++);
      EXPECT_EQ(c->linear.x, r.value.x);
      EXPECT_EQ(c->linear.z, r.value.z);
      EXPECT_EQ(m.getTime(), at_ns(r.ns));
    }
  }
  EXPECT_EQ(poses, 50u);
  EXPECT_EQ(cmds, 50u);
}

TEST(RosBagApi, ReadsALiveStyleBagAndFindsTheMocapTopic) {
  // As `rosbag record` would store a flight: mocap stamps a little before the
  // receipt time, commands 2 ms after each pose, an unrelated topic too.
  const std::string path = temp_bag("live.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    const std::int64_t t0 = 1'700'000'000LL * 1'000'000'000LL;
    for (int i = 0; i < 20; ++i) {
      const std::int64_t stamp = t0 + 10'000'000LL * i;
      bag.write("/mocap_node/drone1/pose", at_ns(stamp + 3'000'000), pose_msg(stamp, i, -i, 1.0));
      geometry_msgs::Twist c;
      c.linear.x = 0.1 * i;
      bag.write("/tello/cmd_vel", at_ns(stamp + 5'000'000), c);
      std_msgs::Int32 other;
      bag.write("/something/else", at_ns(stamp + 5'000'000), other);
    }
  }
  const BagFlightRecords rec = read_bag_records(path, BagTopics{});
  EXPECT_EQ(rec.pose_topic, "/mocap_node/drone1/pose");
  ASSERT_EQ(rec.poses.size(), 20u);
  ASSERT_EQ(rec.commands.size(), 20u);
  EXPECT_EQ(rec.poses[3].ns, 1'700'000'000LL * 1'000'000'000LL + 30'000'000LL);  // header stamp
  EXPECT_EQ(rec.commands[3].ns, 1'700'000'000LL * 1'000'000'000LL + 35'000'000LL);  // bag time
  EXPECT_EQ(rec.poses[7].value.y, -7.0);
  EXPECT_FALSE(rec.time_origin_s.has_value());
}

TEST(RosBagApi, ErrorsNameTheBagTheMessageAndTheTopic) {
  EXPECT_THROW(read_bag_records(temp_bag("does-not-exist.bag"), BagTopics{}), InputError);

  const std::string two = temp_bag("two.bag");
  {
    rosbag::Bag bag(two, rosbag::bagmode::Write);
    bag.write("/vrpn_client_node/a/pose", at_ns(2'000'000'000), pose_msg(2'000'000'000, 0, 0, 0));
    bag.write("/vrpn_client_node/b/pose", at_ns(2'000'000'000), pose_msg(2'000'000'000, 0, 0, 0));
  }
  try {
    read_bag_records(two, BagTopics{});
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "pose topic");
    EXPECT_NE(std::string(e.what()).find("/vrpn_client_node/b/pose"), std::string::npos);
  }
  BagTopics given;
  given.pose = "/vrpn_client_node/b/pose";
  EXPECT_EQ(read_bag_records(two, given).poses.size(), 1u);
  given.pose = "/nope";
  EXPECT_THROW(read_bag_records(two, given), InputError);

  const std::string nan = temp_bag("nan.bag");
  {
    rosbag::Bag bag(nan, rosbag::bagmode::Write);
    for (int i = 0; i < 3; ++i) {
      const double x = i == 2 ? std::numeric_limits<double>::quiet_NaN() : 1.0;
      bag.write("/vrpn_client_node/t/pose", at_ns(2'000'000'000 + i), pose_msg(2'000'000'000 + i, x, 0, 0));
    }
  }
  try {
    read_bag_records(nan, BagTopics{});
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3u);
    EXPECT_EQ(e.where().field, "/vrpn_client_node/t/pose");
    EXPECT_EQ(e.where().file, nan);
  }

  const std::string wrong = temp_bag("wrong.bag");
  {
    rosbag::Bag bag(wrong, rosbag::bagmode::Write);
    geometry_msgs::Twist c;
    bag.write("/vrpn_client_node/t/pose", at_ns(2'000'000'000), c);
  }
  EXPECT_THROW(read_bag_records(wrong, BagTopics{}), InputError);
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// The InputError's field ("byte N") and message, or "" when it does not throw one.
std::string structure_error(const std::string& path) {
  try {
    check_bag_structure(path);
  } catch (const InputError& e) {
    return e.where().field + ": " + e.message();
  }
  return "";
}

std::uint32_t u32(const std::string& b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3])) << 24;
}

void put_u32(std::string& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}

// Bags rosbag writes (uncompressed and bz2 chunks) pass the length check; the fuzz
// finding (a record header length of 3 GB in a 9 KB file, which made rosbag
// allocate it) and lengths patched past the file are InputErrors naming the byte,
// and read_bag_records stops there before rosbag allocates anything.
TEST(RosBagApi, AMessageShorterThanItsTypeNamesTheTopicAndTheMessage) {
  const std::string path = std::string(TUBEWATCH_ROS_TEST_DIR) + "/fuzz_regressions/rosbag-crash-message-shorter-than-its-type.bag";
  EXPECT_EQ(structure_error(path), "");  // the lengths hold; the message's bytes do not
  try {
    read_bag_records(path, BagTopics{});
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "/tubewatch/waypoint");
    EXPECT_EQ(e.where().line, 3u);
    EXPECT_NE(e.message().find("Buffer Overrun"), std::string::npos) << e.message();
  }
}

TEST(RosBagApi, LengthsPastTheFileAreRefusedBeforeRosbagReadsThem) {
  for (const auto compression : {rosbag::compression::Uncompressed, rosbag::compression::BZ2, rosbag::compression::LZ4}) {
    const std::string path = temp_bag(compression == rosbag::compression::BZ2   ? "valid-bz2.bag"
                                      : compression == rosbag::compression::LZ4 ? "valid-lz4.bag"
                                                                                 : "valid.bag");
    {
      rosbag::Bag bag(path, rosbag::bagmode::Write);
      bag.setCompression(compression);
      for (std::int64_t i = 0; i < 200; ++i) {
        const std::int64_t ns = 2'000'000'000 + i * 10'000'000;
        bag.write("/vrpn_client_node/t/pose", at_ns(ns), pose_msg(ns, 0.01 * static_cast<double>(i), 0, 1));
      }
    }
    EXPECT_EQ(structure_error(path), "");
    EXPECT_EQ(read_bag_records(path, BagTopics{}).poses.size(), 200u);

    // The first chunk record follows the 4096-byte bag header record.
    const std::string good = file_bytes(path);
    const std::size_t chunk = 13 + 4 + u32(good, 13) + 4 + u32(good, 13 + 4 + u32(good, 13));
    std::string bad = good;
    put_u32(bad, chunk, 0xB87D4BC3u);
    write_bytes(path, bad);
    EXPECT_NE(structure_error(path).find("byte " + std::to_string(chunk) + ": record header length"),
              std::string::npos)
        << structure_error(path);
    EXPECT_THROW(read_bag_records(path, BagTopics{}), InputError);

    write_bytes(path, good.substr(0, good.size() / 2));
    EXPECT_NE(structure_error(path), "");
    EXPECT_THROW(read_bag_records(path, BagTopics{}), InputError);
  }
  const std::string found = std::string(TUBEWATCH_ROS_TEST_DIR) + "/fuzz_regressions/rosbag-oom-record-header-length.bag";
  EXPECT_EQ(structure_error(found), "byte 4117: record header length 3095245507 runs past the file (5154 bytes left)");
  EXPECT_THROW(read_bag_records(found, BagTopics{}), InputError);
  // The second finding: an index_pos into the middle of a connection record
  // (rosbag read a length there and allocated 2.3 GB).
  const std::string inside = std::string(TUBEWATCH_ROS_TEST_DIR) + "/fuzz_regressions/rosbag-oom-index-pos-inside-a-record.bag";
  EXPECT_EQ(structure_error(inside), "byte 13: index_pos 11765 is not where a record starts");
  EXPECT_THROW(read_bag_records(inside, BagTopics{}), InputError);
  // The third: a connection header whose field runs past it (ros::Header::parse
  // read past its buffer).
  const std::string field = std::string(TUBEWATCH_ROS_TEST_DIR) + "/fuzz_regressions/rosbag-asan-connection-header-field-length.bag";
  EXPECT_EQ(structure_error(field), "byte 13499: header field length 24884 runs past its header (625 bytes left)");
  EXPECT_THROW(read_bag_records(field, BagTopics{}), InputError);
  // The fourth (the long run of 2026-12-22, after 84,220 inputs): a bz2 chunk
  // whose decompressed record has a header length past the chunk (rosbag read
  // past its buffer in ros::Header::parse): an index offset into the middle of
  // a decompressed record. Compressed chunks are now decompressed and walked
  // before rosbag reads them, and their index offsets checked like the others.
  const std::string bz2 = std::string(TUBEWATCH_ROS_TEST_DIR) + "/fuzz_regressions/rosbag-asan-bz2-chunk-record-header.bag";
  EXPECT_EQ(structure_error(bz2), "byte 6408: index offset 4400 is not a record of its chunk");
  EXPECT_THROW(read_bag_records(bz2, BagTopics{}), InputError);
  // The fifth and sixth (the 10^7 run of 2026-12-22, both workers): an index
  // entry whose time is past 2^32 s; rostime throws a std::runtime_error that is no
  // ros::Exception, and it escaped.
  for (const char* name : {"rosbag-crash-index-time-out-of-range.bag", "rosbag-crash-index-time-out-of-range-2.bag"}) {
    const std::string time = std::string(TUBEWATCH_ROS_TEST_DIR) + "/fuzz_regressions/" + name;
    EXPECT_EQ(structure_error(time), "") << name;  // its lengths hold
    try {
      read_bag_records(time, BagTopics{});
      ADD_FAILURE() << name << ": no throw";
    } catch (const InputError& e) {
      EXPECT_NE(e.message().find("dual 32-bit range"), std::string::npos) << e.message();
    }
  }
  // The seventh and eighth (after the fix above, both workers again, after 0.99
  // and 1.04 million inputs): an index data record for a connection id the index
  // section never defines; rosbag logged the invalid time with that connection's
  // topic through a null pointer (SEGV in readConnectionIndexRecord200).
  for (const char* name :
       {"rosbag-segv-index-for-an-undefined-connection.bag", "rosbag-segv-index-for-an-undefined-connection-2.bag"}) {
    const std::string undefined = std::string(TUBEWATCH_ROS_TEST_DIR) + "/fuzz_regressions/" + name;
    EXPECT_NE(structure_error(undefined).find("which the bag's index section does not define"), std::string::npos)
        << name << ": " << structure_error(undefined);
    EXPECT_THROW(read_bag_records(undefined, BagTopics{}), InputError) << name;
  }
  // Every input the fuzzer found (fuzz/fuzz_rosbag.cpp), these and any later one:
  // an InputError, nothing else.
  std::size_t kept = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(TUBEWATCH_ROS_TEST_DIR) + "/fuzz_regressions")) {
    ++kept;
    EXPECT_THROW(read_bag_records(e.path().string(), BagTopics{}), InputError) << e.path();
  }
  EXPECT_GE(kept, 9u);

  const std::string text = temp_bag("text.bag");
  write_bytes(text, "x,y,z\n1,2,3\n");
  EXPECT_NE(structure_error(text).find("not a ROS bag"), std::string::npos);
}

TEST(RosBagApi, MarkerBagHoldsOneCubePerBox) {
  std::vector<PlainBox> scene{{{0, 0, 0}, {1, 1, 1}, BoxVerdict::kObstacle},
                              {{-2, -2, 0}, {2, 2, 3}, BoxVerdict::kArena}};
  std::vector<std::pair<std::int64_t, std::vector<PlainBox>>> tubes;
  for (int k = 0; k < 3; ++k) {
    std::vector<PlainBox> boxes;
    for (int j = 0; j <= k; ++j) {
      boxes.push_back({{0.1 * j, 0, 0}, {0.1 * j + 0.2, 0.5, 0.25},
                       j == k ? BoxVerdict::kCollisionPossible : BoxVerdict::kSafe});
    }
    tubes.emplace_back(1'000'000'000LL * 1'000'000'000LL + k * 1'000'000'000LL, boxes);
  }
  const std::string path = temp_bag("markers.bag");
  write_marker_bag(path, "world", scene, tubes);
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tubewatch/tube"}));
  std::size_t k = 0;
  for (const rosbag::MessageInstance& m : view) {
    auto a = m.instantiate<visualization_msgs::MarkerArray>();
    ASSERT_TRUE(a);
    ASSERT_EQ(a->markers.size(), k + 2);  // DELETEALL + k + 1 cubes
    EXPECT_EQ(a->markers[0].action, visualization_msgs::Marker::DELETEALL);
    for (std::size_t j = 0; j <= k; ++j) {
      const auto& c = a->markers[j + 1];
      const PlainBox& b = tubes[k].second[j];
      EXPECT_EQ(c.type, visualization_msgs::Marker::CUBE);
      EXPECT_NEAR(c.pose.position.x - c.scale.x / 2, b.lo.x, 1e-12);
      EXPECT_NEAR(c.pose.position.x + c.scale.x / 2, b.hi.x, 1e-12);
      EXPECT_NEAR(c.scale.z, b.hi.z - b.lo.z, 1e-12);
      // red for the box that may collide, green otherwise
      EXPECT_EQ(c.color.r > 0.5f, j == k);
      EXPECT_EQ(c.color.g > 0.5f, j != k);
    }
    ++k;
  }
  EXPECT_EQ(k, 3u);
  rosbag::View sv(bag, rosbag::TopicQuery(std::vector<std::string>{"/tubewatch/scene"}));
  EXPECT_EQ(sv.size(), 1u);
}

}  // namespace
}  // namespace tubewatch::rosbridge
