// tubewatch_ros: flights and tubes as ROS 1 bags. A separate program so that the
// core `tubewatch` program never links ROS. Thin: the work is in tubewatch_ros
// (flight_bag.hpp, tube_markers.hpp) and in libtubewatch.
//   bag-from-csv  a flight log (CSV or the authors' command.txt) -> bag
//   bag-to-csv    bag -> tubewatch CSV
//   monitor       `tubewatch monitor` on a bag: the bag is converted exactly (see
//                 flight_bag.hpp) to a temporary CSV and the core program runs on
//                 it with every option after `--`, so bag and CSV get the very same
//                 monitor and the same scores.
//   identify      `tubewatch identify` on a bag, the same way (the model identified
//                 from the bag is the one identified from the CSV)
//   tubes         open-loop tubes of a flight as a bag of MarkerArrays for RViz
#include <CLI/CLI.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_file.hpp"
#include "tubewatch_ros/flight_bag.hpp"
#include "tubewatch_ros/bag_records.hpp"
#include "tubewatch_ros/tube_boxes.hpp"

namespace {

using namespace tubewatch;
using namespace tubewatch::rosbridge;

struct TopicOptions {
  std::string pose, body, convention = "vrpn", command = "/tello/cmd_vel";
  std::string alignment = "latest";
};

void add_topic_options(CLI::App& sub, TopicOptions& o, bool reading) {
  sub.add_option("--pose-topic", o.pose, "PoseStamped topic of the mocap pose");
  sub.add_option("--body", o.body, "rigid body name: /vrpn_client_node/<body>/pose or /mocap_node/<body>/pose");
  sub.add_option("--convention", o.convention, "vrpn | mocap (with --body)")->check(CLI::IsMember({"vrpn", "mocap"}));
  sub.add_option("--cmd-topic", o.command, "Twist topic of the velocity command")->capture_default_str();
  if (reading) {
    sub.add_option("--alignment", o.alignment,
                   "latest: latest command at each pose; response: last command before the next pose")
        ->check(CLI::IsMember({"latest", "response"}))
        ->capture_default_str();
  }
}

std::string pose_topic(const TopicOptions& o, bool required) {
  if (!o.pose.empty()) return o.pose;
  if (!o.body.empty()) return o.convention == "mocap" ? mocap_pose_topic(o.body) : vrpn_pose_topic(o.body);
  if (required) return vrpn_pose_topic("tello");
  return "";  // reading: auto-detect
}

BagReadSettings read_settings(const TopicOptions& o) {
  BagReadSettings s;
  s.topics.pose = pose_topic(o, false);
  s.topics.command = o.command;
  s.alignment = o.alignment == "response" ? CommandAlignment::kResponseToPose : CommandAlignment::kLatestAtPose;
  return s;
}

void print_report(const BagReadReport& r, std::size_t samples) {
  std::cerr << "tubewatch_ros: read " << samples << " samples from " << r.pose_topic << " (" << r.poses
            << " poses, " << r.commands << " commands, " << r.skipped_without_command
            << " poses before the first command skipped" << (r.waypoints ? "" : ", no way points")
            << ")\n";
}

std::filesystem::path core_cli() {
  if (const char* env = std::getenv("TUBEWATCH_CLI")) return env;
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto sibling = self.parent_path() / "tubewatch";
    if (std::filesystem::exists(sibling)) return sibling;
  }
  return TUBEWATCH_CLI;
}

int run_process(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("cannot fork");
  if (pid == 0) {
    ::execv(args[0], args.data());
    std::perror("tubewatch_ros: execv");
    std::_Exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error("waitpid failed");
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tubewatch_ros: tubewatch flights and tubes as ROS 1 bags"};
  app.require_subcommand(1);
  int exit_code = 0;

  // bag-from-csv
  TopicOptions w;
  std::string w_csv, w_bag, frame = "world";
  long long origin = 1'000'000'000;
  bool no_waypoints = false;
  auto* from = app.add_subcommand("bag-from-csv", "Write a flight log (CSV or command.txt) as a bag");
  from->add_option("--csv", w_csv, "flight log")->required();
  from->add_option("--bag", w_bag, "bag to write")->required();
  add_topic_options(*from, w, false);
  from->add_option("--frame", frame, "frame_id of the poses")->capture_default_str();
  from->add_option("--time-origin", origin, "ROS time (s) of t = 0")->capture_default_str();
  from->add_flag("--no-waypoints", no_waypoints, "do not write the way point topics");
  from->callback([&] {
    const FlightLog log = read_flight_log(w_csv);
    BagWriteSettings s;
    s.topics.pose = pose_topic(w, true);
    s.topics.command = w.command;
    s.frame_id = frame;
    s.time_origin_s = origin;
    s.waypoints = !no_waypoints;
    write_flight_bag(w_bag, log, s);
    std::cerr << "tubewatch_ros: wrote " << log.samples.size() << " samples to " << w_bag << " ("
              << s.topics.pose << ", " << s.topics.command << ")\n";
  });

  // bag-to-csv
  TopicOptions r;
  std::string r_bag, r_csv;
  auto* to = app.add_subcommand("bag-to-csv", "Read a flight from a bag into a tubewatch CSV");
  to->add_option("--bag", r_bag, "bag to read")->required();
  to->add_option("--csv", r_csv, "CSV to write")->required();
  add_topic_options(*to, r, true);
  to->callback([&] {
    BagReadReport rep;
    const FlightLog log = read_flight_bag(r_bag, read_settings(r), &rep);
    write_flight_log(std::filesystem::path(r_csv), log);
    print_report(rep, log.samples.size());
  });

  // monitor, identify: the bag converted exactly to a temporary CSV, then the core
  // program's own subcommand on it (one code path, so bag and CSV cannot disagree).
  struct CoreOnBag {
    TopicOptions topics;
    std::string bag, keep_csv;
    std::vector<std::string> args;
  };
  auto add_core_on_bag = [&](const std::string& name, const std::string& help, CoreOnBag& o) {
    auto* sub = app.add_subcommand(name, help);
    sub->add_option("--bag", o.bag, "bag to read")->required();
    add_topic_options(*sub, o.topics, true);
    sub->add_option("--keep-csv", o.keep_csv, "keep the converted log at this path");
    sub->add_option(name + "-options", o.args, "options of `tubewatch " + name + "`, after --");
    sub->callback([&, name] {
      BagReadReport rep;
      const FlightLog log = read_flight_bag(o.bag, read_settings(o.topics), &rep);
      print_report(rep, log.samples.size());
      const std::filesystem::path csv =
          o.keep_csv.empty()
              ? std::filesystem::temp_directory_path() /
                    ("tubewatch_ros-" + name + "-" + std::to_string(::getpid()) + ".csv")
              : std::filesystem::path(o.keep_csv);
      write_flight_log(csv, log);
      std::vector<std::string> args{core_cli().string(), name, "--log", csv.string()};
      for (const std::string& e : o.args) args.push_back(e);
      exit_code = run_process(args);
      if (o.keep_csv.empty()) std::filesystem::remove(csv);
    });
  };
  CoreOnBag m, id;
  add_core_on_bag("monitor", "Run `tubewatch monitor` on a bag (its options after --)", m);
  add_core_on_bag("identify", "Run `tubewatch identify` on a bag (its options after --, e.g. --out)", id);

  // tubes
  TopicOptions t;
  std::string t_bag, t_out, t_scene, t_model = "paper";
  double horizon = 1.0, sensor_box = 0.1, inflation = -1.0;
  auto* tubes = app.add_subcommand("tubes", "Open-loop tubes of a flight as MarkerArrays in a bag (RViz)");
  tubes->add_option("--bag", t_bag, "flight bag to read")->required();
  tubes->add_option("--out", t_out, "bag to write: /tubewatch/tube, /tubewatch/scene")->required();
  add_topic_options(*tubes, t, true);
  tubes->add_option("--scene", t_scene, "scene YAML (default: the built-in U2IS paper scene)");
  tubes->add_option("--model", t_model, "model preset or YAML file")->capture_default_str();
  tubes->add_option("--horizon", horizon, "horizon, s")->capture_default_str();
  tubes->add_option("--sensor-box", sensor_box, "measurement box half-width, m")->capture_default_str();
  tubes->add_option("--inflation", inflation, "obstacle inflation, m (< 0: the scene's)");
  tubes->add_option("--frame", frame, "frame_id")->capture_default_str();
  tubes->callback([&] {
    BagReadReport rep;
    const FlightLog log = read_flight_bag(t_bag, read_settings(t), &rep);
    const Scene scene = t_scene.empty() ? u2is_paper_scene() : load_scene(t_scene);
    const UncertainModel model = model_preset(t_model) ? *model_preset(t_model) : load_model(t_model);
    MonitorSettings ms;
    ms.horizons_s = {horizon};
    ms.sensor_box_m = sensor_box;
    if (inflation >= 0.0) ms.inflation_m = inflation;
    const HorizonResult res = monitor_horizon(log, scene, model, ms, horizon);
    const double infl = ms.inflation_m.value_or(scene.inflation);
    // Each tube at the flight's ROS time origin + its start time, so that playing
    // both bags together shows each tube when its flight reaches it.
    const std::int64_t origin_ns = rep.time_origin_s * 1'000'000'000LL;
    std::vector<std::pair<std::int64_t, std::vector<PlainBox>>> shown;
    std::size_t boxes = 0, red = 0;
    for (const MonitoredTube& tube : res.tubes) {
      auto marked = mark_tube(tube, scene, infl);
      for (const auto& b : marked) red += b.verdict == BoxVerdict::kCollisionPossible;
      boxes += marked.size();
      shown.emplace_back(origin_ns + static_cast<std::int64_t>(std::llround(std::max(0.0, tube.t_start) * 1e9)),
                         std::move(marked));
    }
    write_marker_bag(t_out, frame, scene_boxes(scene), shown);
    std::cout << "tubes " << res.tubes.size() << " boxes " << boxes << " collision_boxes " << red
              << " c_cap " << res.scores.c_cap << " c_sub " << res.scores.c_sub << '\n';
  });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const InputError& e) {
    std::cerr << "tubewatch_ros: error: " << e.what() << '\n';
    return 2;
  } catch (const SettingError& e) {
    std::cerr << "tubewatch_ros: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tubewatch_ros: error: " << e.what() << '\n';
    return 1;
  }
  return exit_code;
}
