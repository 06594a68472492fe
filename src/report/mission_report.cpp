#include "tubewatch/report/mission_report.hpp"

#include "tubewatch/report/svg_canvas.hpp"

namespace tubewatch {

ReportInput report_from_mission(const MissionResult& r, const Scene& scene, double period_s,
                                const std::string& model_name) {
  ReportInput in;
  in.title = "tubewatch mission: " + scene.source + (r.reached_goal ? ", goal reached" : ", goal not reached");
  in.scene = scene;
  if (!r.plans.empty()) in.path = r.plans.back();
  in.trajectory = r.truth;
  for (std::size_t k = 0; k < r.truth.size(); ++k) in.viewer.t.push_back(static_cast<double>(k) * period_s);
  in.viewer.plans = r.plans;
  for (const MissionEvent& e : r.events) in.viewer.events.push_back({e.t, e.kind, e.detail});
  in.settings = {
      {"model", model_name},
      {"goal", r.reached_goal ? "reached" : "not reached"},
      {"plans", std::to_string(r.plans.size()) + " (" + std::to_string(r.replans) + " replans)"},
      {"alarms", std::to_string(r.alarms)},
      {"true contacts", std::to_string(r.collisions)},
      {"least true clearance", format_number(r.min_clearance_m, 4) + " m"},
      {"duration", format_number(r.duration_s, 4) + " s"},
  };
  return in;
}

}  // namespace tubewatch
