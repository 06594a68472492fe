// Flight topics of a bag <-> plain records, with rosbag's C++ API (C++17 half;
// see bag_records.hpp).
#include "tubewatch_ros/bag_records.hpp"

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/Int32.h>
#include <std_msgs/Time.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <system_error>

#include "tubewatch/core/error.hpp"
#include "tubewatch_ros/bag_structure.hpp"
#include "tubewatch_ros/ros_messages.hpp"

namespace tubewatch::rosbridge {
namespace {

// A bag is written whole or not at all, as every tubewatch output file
// (core/atomic_file.hpp): rosbag writes to a temporary name beside the target,
// renamed onto it once the bag is closed; the destructor removes the temporary
// file when that did not happen (an exception on the way).
class WholeBagFile {
 public:
  explicit WholeBagFile(const std::string& path)
      : path_(path), tmp_(path + ".partial-" + std::to_string(static_cast<long long>(::getpid()))) {}
  WholeBagFile(const WholeBagFile&) = delete;
  WholeBagFile& operator=(const WholeBagFile&) = delete;
  ~WholeBagFile() {
    if (committed_) return;
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
  const std::string& temporary() const { return tmp_; }
  void commit() {
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) throw Error("cannot write '" + path_ + "': " + ec.message());
    committed_ = true;
  }

 private:
  std::string path_, tmp_;
  bool committed_ = false;
};

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t to_ns(const ros::Time& t) {
  return static_cast<std::int64_t>(t.sec) * kNsPerS + static_cast<std::int64_t>(t.nsec);
}

ros::Time from_ns(std::int64_t ns) {
  return ros::Time(static_cast<std::uint32_t>(ns / kNsPerS), static_cast<std::uint32_t>(ns % kNsPerS));
}

bool finite(const PlainPoint& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

[[noreturn]] void bad(const std::string& bag, std::size_t index, const std::string& topic,
                      const std::string& message) {
  throw InputError({bag, index, topic}, message);
}

bool matches_mocap_convention(const std::string& topic) {
  for (const std::string prefix : {"/vrpn_client_node/", "/mocap_node/"}) {
    const std::string suffix = "/pose";
    if (topic.rfind(prefix, 0) == 0 && topic.size() > prefix.size() + suffix.size() &&
        topic.compare(topic.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        topic.find('/', prefix.size()) == topic.size() - suffix.size()) {
      return true;
    }
  }
  return false;
}

PlainPoint point_of(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }

}  // namespace

const char* to_string(BoxVerdict v) noexcept {
  switch (v) {
    case BoxVerdict::kSafe: return "safe";
    case BoxVerdict::kCollisionPossible: return "collision-possible";
    case BoxVerdict::kReachGuaranteed: return "reach-guaranteed";
    case BoxVerdict::kMayLeaveArena: return "may-leave-arena";
    case BoxVerdict::kObstacle: return "obstacle";
    case BoxVerdict::kArena: return "arena";
  }
  return "?";
}

std::string vrpn_pose_topic(const std::string& body) { return "/vrpn_client_node/" + body + "/pose"; }
std::string mocap_pose_topic(const std::string& body) { return "/mocap_node/" + body + "/pose"; }

BagFlightRecords read_bag_records(const std::string& path, const BagTopics& tp) {
  BagFlightRecords rec;
  // rosbag allocates the lengths it reads before checking them against the file
  // (bag_structure.hpp): every length is checked first.
  if (!std::filesystem::exists(path)) throw InputError({path, 0, ""}, "cannot read the bag: no such file");
  check_bag_structure(path);
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::runtime_error& e) {
    // rosbag's BagException (a ros::Exception, itself a std::runtime_error), and
    // rostime's range check, a plain std::runtime_error: an index entry's time past
    // 2^32 s ("Time is out of dual 32-bit range", ros::normalizeSecNSec under
    // Bag::open; the long fuzz_rosbag run of 2026-12-22, inputs kept in
    // tests/fuzz_regressions).
    throw InputError({path, 0, ""}, std::string("cannot read the bag: ") + e.what());
  }
  // The message being read when rosbag or the deserializer throws (its topic and
  // its number on that topic), for the error.
  std::string at_topic;
  std::size_t at_index = 0;
  try {
    std::string pose_topic = tp.pose;
    {
      rosbag::View all(bag);
      std::vector<std::string> candidates;
      bool given_found = false;
      for (const rosbag::ConnectionInfo* c : all.getConnections()) {
        if (!pose_topic.empty() && c->topic == pose_topic) given_found = true;
        if (pose_topic.empty() && matches_mocap_convention(c->topic) &&
            std::find(candidates.begin(), candidates.end(), c->topic) == candidates.end()) {
          candidates.push_back(c->topic);
        }
      }
      if (pose_topic.empty()) {
        if (candidates.size() != 1) {
          std::string list;
          for (const auto& c : candidates) list += " " + c;
          bad(path, 0, "pose topic",
              candidates.empty() ? "no topic /vrpn_client_node/<body>/pose or /mocap_node/<body>/pose "
                                   "in the bag: give the pose topic"
                                 : "several mocap pose topics in the bag, give one:" + list);
        }
        pose_topic = candidates.front();
      } else if (!given_found) {
        bad(path, 0, pose_topic, "topic not in the bag");
      }
    }
    rec.pose_topic = pose_topic;

    const std::vector<std::string> wanted{pose_topic, tp.command, tp.waypoint, tp.waypoint_index,
                                          tp.truth, tp.time_origin};
    rosbag::View view(bag, rosbag::TopicQuery(wanted));
    std::size_t n_pose = 0, n_cmd = 0, n_wp = 0, n_idx = 0, n_truth = 0, n_origin = 0;
    std::map<std::string, std::size_t> per_topic;
    for (const rosbag::MessageInstance& m : view) {
      const std::string& topic = m.getTopic();
      at_topic = topic;
      at_index = ++per_topic[topic];
      const std::int64_t bag_ns = to_ns(m.getTime());
      if (topic == pose_topic || topic == tp.truth) {
        const bool is_pose = topic == pose_topic;
        const std::size_t index = is_pose ? ++n_pose : ++n_truth;
        auto msg = m.instantiate<geometry_msgs::PoseStamped>();
        if (!msg) bad(path, index, topic, "not a geometry_msgs/PoseStamped");
        const PlainPoint p = point_of(msg->pose.position);
        if (!finite(p)) bad(path, index, topic, "non-finite position");
        const std::int64_t ns = msg->header.stamp.isZero() ? bag_ns : to_ns(msg->header.stamp);
        (is_pose ? rec.poses : rec.truths).push_back({ns, p});
      } else if (topic == tp.command) {
        ++n_cmd;
        auto msg = m.instantiate<geometry_msgs::Twist>();
        if (!msg) bad(path, n_cmd, topic, "not a geometry_msgs/Twist");
        const PlainPoint u{msg->linear.x, msg->linear.y, msg->linear.z};
        if (!finite(u)) bad(path, n_cmd, topic, "non-finite command");
        rec.commands.push_back({bag_ns, u});
      } else if (topic == tp.waypoint) {
        ++n_wp;
        auto msg = m.instantiate<geometry_msgs::PointStamped>();
        if (!msg) bad(path, n_wp, topic, "not a geometry_msgs/PointStamped");
        const PlainPoint w = point_of(msg->point);
        if (!finite(w)) bad(path, n_wp, topic, "non-finite way point");
        rec.waypoints.push_back({msg->header.stamp.isZero() ? bag_ns : to_ns(msg->header.stamp), w});
      } else if (topic == tp.waypoint_index) {
        ++n_idx;
        auto msg = m.instantiate<std_msgs::Int32>();
        if (!msg) bad(path, n_idx, topic, "not a std_msgs/Int32");
        rec.waypoint_indices.push_back({bag_ns, msg->data});
      } else if (topic == tp.time_origin) {
        ++n_origin;
        auto msg = m.instantiate<std_msgs::Time>();
        if (!msg) bad(path, n_origin, topic, "not a std_msgs/Time");
        if (msg->data.nsec != 0) bad(path, n_origin, topic, "the time origin must be a whole second");
        rec.time_origin_s = static_cast<std::int64_t>(msg->data.sec);
      }
    }
  } catch (const Error&) {
    throw;  // ours (bad() above): already an InputError naming the message
  } catch (const std::runtime_error& e) {
    // StreamOverrunException (a message shorter than its type) and BagException
    // (a record rosbag cannot parse), both ros::Exceptions, and rostime's range
    // check (see the open above), from a message's time.
    throw InputError({path, at_index, at_topic}, std::string("cannot read the bag: ") + e.what());
  }
  bag.close();
  return rec;
}

void write_bag_records(const std::string& path, const BagTopics& tp, const BagFlightRecords& rec,
                       const std::string& frame_id) {
  try {
    WholeBagFile file(path);
    rosbag::Bag bag(file.temporary(), rosbag::bagmode::Write);
    if (rec.time_origin_s && !rec.poses.empty()) {
      std_msgs::Time origin;
      origin.data = ros::Time(static_cast<std::uint32_t>(*rec.time_origin_s), 0);
      bag.write(tp.time_origin, from_ns(rec.poses.front().ns), origin);
    }
    // Interleaved in time order so that `rosbag play` replays them as flown.
    std::size_t ip = 0, ic = 0, iw = 0, ii = 0, it = 0;
    std::uint32_t seq = 0;
    const auto stamped_header = [&](std::int64_t ns) {
      std_msgs::Header h;
      h.seq = seq++;
      h.stamp = from_ns(ns);
      h.frame_id = frame_id;
      return h;
    };
    for (;;) {
      // The next message by time; at equal times poses first, then their command
      // (the order in which a controller receives and answers).
      std::int64_t best = INT64_MAX;
      int which = -1;
      const auto consider = [&](std::size_t i, const auto& v, int id) {
        if (i < v.size() && v[i].ns < best) best = v[i].ns, which = id;
      };
      consider(ip, rec.poses, 0);
      consider(it, rec.truths, 1);
      consider(iw, rec.waypoints, 2);
      consider(ii, rec.waypoint_indices, 3);
      consider(ic, rec.commands, 4);
      if (which < 0) break;
      const ros::Time t = from_ns(best);
      if (which == 0 || which == 1) {
        const TimedPoint& r = which == 0 ? rec.poses[ip++] : rec.truths[it++];
        geometry_msgs::PoseStamped pose;
        pose.header = stamped_header(r.ns);
        pose.pose.position.x = r.value.x;
        pose.pose.position.y = r.value.y;
        pose.pose.position.z = r.value.z;
        pose.pose.orientation.w = 1.0;  // a flight log has no attitude: identity
        bag.write(which == 0 ? rec.pose_topic : tp.truth, t, pose);
      } else if (which == 2) {
        const TimedPoint& r = rec.waypoints[iw++];
        geometry_msgs::PointStamped w;
        w.header = stamped_header(r.ns);
        w.point.x = r.value.x;
        w.point.y = r.value.y;
        w.point.z = r.value.z;
        bag.write(tp.waypoint, t, w);
      } else if (which == 3) {
        std_msgs::Int32 index;
        index.data = rec.waypoint_indices[ii++].value;
        bag.write(tp.waypoint_index, t, index);
      } else {
        const TimedPoint& r = rec.commands[ic++];
        geometry_msgs::Twist cmd;
        cmd.linear.x = r.value.x;
        cmd.linear.y = r.value.y;
        cmd.linear.z = r.value.z;
        bag.write(tp.command, t, cmd);
      }
    }
    bag.close();
    file.commit();
  } catch (const rosbag::BagException& e) {
    throw Error("bag writer: " + path + ": " + e.what());
  }
}

void write_marker_bag(const std::string& path, const std::string& frame_id,
                      const std::vector<PlainBox>& scene,
                      const std::vector<std::pair<std::int64_t, std::vector<PlainBox>>>& tubes,
                      const std::string& topic, const std::string& scene_topic) {
  try {
    WholeBagFile file(path);
    rosbag::Bag bag(file.temporary(), rosbag::bagmode::Write);
    if (!tubes.empty()) {
      const ros::Time t0 = from_ns(tubes.front().first);
      bag.write(scene_topic, t0, box_markers(scene, frame_id, t0, "scene"));
    }
    for (const auto& [ns, boxes] : tubes) {
      const ros::Time t = from_ns(ns);
      bag.write(topic, t, box_markers(boxes, frame_id, t, "tube"));
    }
    bag.close();
    file.commit();
  } catch (const rosbag::BagException& e) {
    throw Error("marker bag: " + path + ": " + e.what());
  }
}

}  // namespace tubewatch::rosbridge
