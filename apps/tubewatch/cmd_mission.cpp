// `tubewatch mission`: the replanning loop (plan, fly, monitor online, replan) in
// the flight simulator. The work is run_mission (include/tubewatch/mission/mission.hpp).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "command.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/mission/mission.hpp"
#include "tubewatch/report/mission_report.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_file.hpp"
#include "tubewatch/core/atomic_file.hpp"

namespace tubewatch::cli {
namespace {

struct MissionOptions {
  std::string mission, scene, model, report;
  std::optional<double> horizon;
  std::optional<std::uint64_t> seed;
  bool json = false;
  bool certify = false;
};

nlohmann::json to_json(const MissionResult& r) {
  nlohmann::json j;
  j["reached_goal"] = r.reached_goal;
  j["replans"] = r.replans;
  j["collisions"] = r.collisions;
  j["alarms"] = r.alarms;
  j["min_clearance_m"] = std::isfinite(r.min_clearance_m) ? nlohmann::json(r.min_clearance_m) : nlohmann::json(nullptr);
  j["duration_s"] = r.duration_s;
  j["no_safe_plan"] = r.no_safe_plan;
  j["monitor_outliers"] = r.monitor_outliers;
  j["events"] = nlohmann::json::array();
  for (const MissionEvent& e : r.events) j["events"].push_back({{"t", e.t}, {"kind", e.kind}, {"detail", e.detail}});
  return j;
}

void run(const MissionOptions& o) {
  MissionFile mf;
  if (!o.mission.empty()) mf = load_mission_file(o.mission);
  MissionSettings st = mf.settings;
  if (o.horizon) st.horizon_s = *o.horizon;
  if (o.seed) st.seed = *o.seed;
  if (o.certify) st.certify = true;
  Scene scene = !o.scene.empty() ? load_scene(o.scene) : (mf.scene ? load_scene(*mf.scene) : u2is_scene());
  const std::string model_name = !o.model.empty() ? o.model : mf.model.value_or("sim-drone");
  const UncertainModel model = model_by_name(model_name);

  const MissionResult r = run_mission(scene, model, st);
  const nlohmann::json j = to_json(r);
  if (!o.report.empty()) {
    std::filesystem::create_directories(o.report);
    nlohmann::json full = j;
    full["scene"] = scene.source;
    full["model"] = model.name;
    full["plans"] = nlohmann::json::array();
    for (const auto& p : r.plans) {
      nlohmann::json pj = nlohmann::json::array();
      for (const Vec3& v : p) pj.push_back({v.x, v.y, v.z});
      full["plans"].push_back(pj);
    }
    write_file_atomically(std::filesystem::path(o.report) / "mission.json", full.dump(2) + "\n");
    const ReportFiles files = write_report(o.report, report_from_mission(r, scene, st.pi.period(), model.name));
    std::cerr << "tubewatch mission: report written to " << o.report << "/mission.json and " << files.html.string()
              << '\n';
  }
  if (o.json) {
    std::cout << j.dump(2) << '\n';
    return;
  }
  for (const MissionEvent& e : r.events) std::cout << "t = " << e.t << " s  " << e.kind << ": " << e.detail << '\n';
  std::cout << (r.reached_goal ? "goal reached" : "goal NOT reached") << ", replans " << r.replans << ", alarms "
            << r.alarms << ", true contacts " << r.collisions << ", min clearance " << r.min_clearance_m << " m, "
            << r.duration_s << " s\n";
}

const Registration register_mission{
    {60, "mission", "Plan, fly and monitor online in the simulator, replanning when a collision becomes possible",
     [](CLI::App& sub) {
       auto o = std::make_shared<MissionOptions>();
       sub.add_option("--mission", o->mission, "Mission file (examples/missions/*.yaml): scene, model, settings")
           ->check(CLI::ExistingFile);
       sub.add_option("--scene", o->scene, "Scene YAML (overrides the mission file's; default: built-in U2IS)")
           ->check(CLI::ExistingFile);
       sub.add_option("--model", o->model, "Model: a preset (paper, paper-eq8, sim-drone) or a model YAML (default: the mission file's, or sim-drone: the simulated drone's identified model)");
       sub.add_option("--horizon", o->horizon, "Monitor horizon, s")->check(CLI::PositiveNumber);
       sub.add_option("--seed", o->seed, "Seed of the simulator and the planner");
       sub.add_option("--report", o->report, "Folder to write mission.json (result, events, plans) and report.html (the 3-D viewer: plans, replans, alarms, the flown trajectory) into");
       sub.add_flag("--json", o->json, "Print the result as one JSON object on stdout");
       sub.add_flag("--certify", o->certify,
                    "Certified mode: every plan is the certifying tree's and flies only with its certificate; an "
                    "alarm replans, certified, from the monitor's state (examples/missions/certified.yaml)");
       sub.callback([o] { run(*o); });
     }}};

}  // namespace
}  // namespace tubewatch::cli
