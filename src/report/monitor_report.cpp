#include "tubewatch/report/monitor_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "tubewatch/monitoring/paper_reference.hpp"
#include "tubewatch/models/position_box.hpp"
#include "tubewatch/report/svg_canvas.hpp"

namespace tubewatch {
namespace {

std::string interval_text(const Interval& x) {
  std::ostringstream os;
  os.precision(6);
  os << '[' << x.lb() << ", " << x.ub() << ']';
  return os.str();
}

// The colour rule of a tube box: kCollision when it meets an inflated obstacle,
// else kLeavesArena when it is not inside the arena, else kFree.
struct BoxColouring {
  std::vector<AlignedBox> inflated;  // the obstacles, inflated
  std::vector<PositionBox> obstacles;  // the same as intervals
  PositionBox arena;
  BoxColouring(const Scene& scene, double inflation_m) : arena(to_position_box(scene.arena)) {
    for (const Obstacle& o : scene.obstacles) {
      inflated.push_back(o.box.inflated(inflation_m));
      obstacles.push_back(to_position_box(inflated.back()));
    }
  }
  BoxVerdict operator()(const PositionBox& b) const {
    for (const PositionBox& o : obstacles) {
      if (boxes_meet(b, o)) return BoxVerdict::kCollision;
    }
    return box_inside(b, arena) ? BoxVerdict::kFree : BoxVerdict::kLeavesArena;
  }
};

}  // namespace

std::vector<FigureBox> tube_figure_boxes(const HorizonResult& h, const Scene& scene, double inflation_m,
                                         std::size_t max_boxes) {
  std::size_t total = 0;
  for (const MonitoredTube& t : h.tubes) total += std::max<std::size_t>(t.steps.size(), 1);
  const std::size_t every = (max_boxes > 0 && total > max_boxes) ? (total + max_boxes - 1) / max_boxes : 1;
  const BoxColouring verdict(scene, inflation_m);
  std::vector<FigureBox> out;
  std::size_t n = 0;
  for (const MonitoredTube& t : h.tubes) {
    if (t.steps.empty()) {
      if (n++ % every == 0) out.push_back({to_aligned_box(t.start_box), verdict(t.start_box)});
      continue;
    }
    for (std::size_t k = 0; k < t.steps.size(); ++k) {
      // Keep the last step of each tube too: the end of a tube is what the reader looks for.
      if (n++ % every == 0 || k + 1 == t.steps.size()) {
        out.push_back({to_aligned_box(t.steps[k].over_step), verdict(t.steps[k].over_step)});
      }
    }
  }
  return out;
}

ViewerTubeSet viewer_tube_set(const HorizonResult& h, const Scene& scene, double inflation_m, double t0) {
  const BoxColouring verdict(scene, inflation_m);
  ViewerTubeSet out;
  out.horizon_s = h.horizon_s;
  out.mode = to_string(h.mode);
  for (const MonitoredTube& t : h.tubes) {
    ViewerTube v;
    v.t_start = t.t_start - t0;
    v.alarm = t.collision.possible;
    v.model_failure = t.model_contradicted;
    for (const Comparison& c : t.comparisons) v.model_failure = v.model_failure || !c.inside;
    auto add = [&](const PositionBox& b, double t_end) {
      v.boxes.push_back(to_aligned_box(b));
      v.box_t_end.push_back(t_end - t0);
      v.verdicts.push_back(verdict(b));
    };
    if (t.steps.empty()) add(t.start_box, t.t_start);
    for (const PositionStep& s : t.steps) add(s.over_step, s.t1);
    // A flagged tube's clearance is 0 (the monitor's verdict); else the least gap.
    v.clearance_m = v.alarm ? 0.0 : std::numeric_limits<double>::infinity();
    if (!v.alarm) {
      for (const AlignedBox& b : v.boxes) {
        for (const AlignedBox& o : verdict.inflated) v.clearance_m = std::min(v.clearance_m, box_gap(b, o));
      }
    }
    out.tubes.push_back(std::move(v));
  }
  return out;
}

std::vector<FigureBox> tube_figure_outlines(const ViewerTubeSet& set, std::size_t max_tubes, std::size_t max_boxes) {
  const std::size_t n = set.tubes.size();
  std::vector<std::size_t> chosen;
  if (n > 0 && max_tubes > 0) {
    // The first and the last flagged tubes, then instants spread over the flight.
    std::size_t first = n, last = n;
    for (std::size_t k = 0; k < n; ++k) {
      if (!set.tubes[k].alarm) continue;
      if (first == n) first = k;
      last = k;
    }
    if (first < n) chosen.push_back(first);
    if (last < n && last != first && chosen.size() < max_tubes) chosen.push_back(last);
    const std::size_t even = max_tubes - chosen.size();
    for (std::size_t j = 0; j < even; ++j) {
      chosen.push_back(even == 1 ? n / 2 : j * (n - 1) / (even - 1));
    }
    std::sort(chosen.begin(), chosen.end());
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  }
  const std::size_t per_tube = chosen.empty() ? 0 : std::max<std::size_t>(1, max_boxes / chosen.size());
  std::vector<FigureBox> out;
  for (const std::size_t k : chosen) {
    const ViewerTube t = merged_tube(set.tubes[k], per_tube);
    for (std::size_t j = 0; j < t.boxes.size(); ++j) out.push_back({t.boxes[j], t.verdicts[j]});
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> model_lines(const UncertainModel& m) {
  std::vector<std::pair<std::string, std::string>> out;
  out.emplace_back("name", m.name);
  out.emplace_back("parameters", m.variation == ParameterVariation::kConstant
                                     ? "constant over a tube"
                                     : "may change at every sample (per-sample)");
  const char* axes = "xyz";
  if (m.is_affine()) {
    const AffineVelocityModel& a = m.affine();
    out.emplace_back("kind", "affine: w' = [alpha] u + [beta]");
    for (std::size_t i = 0; i < 3; ++i) {
      if (a.diagonal) {
        out.emplace_back(std::string("alpha_") + axes[i], interval_text(a.alpha[i][i]) + " (m/s) per command unit");
      } else {
        for (std::size_t j = 0; j < 3; ++j) {
          out.emplace_back(std::string("alpha_") + axes[i] + axes[j],
                           interval_text(a.alpha[i][j]) + " (m/s) per command unit");
        }
      }
    }
    for (std::size_t i = 0; i < 3; ++i) {
      out.emplace_back(std::string("beta_") + axes[i], interval_text(a.beta[i]) + " m/s");
    }
  } else {
    const LagVelocityModel& l = m.lag();
    out.emplace_back("kind", "lag: v' = ([k] u - v) / [tau] + [beta_v], w' = v");
    for (std::size_t i = 0; i < 3; ++i) {
      out.emplace_back(std::string("k_") + axes[i], interval_text(l.k[i]) + " (m/s) per command unit");
      out.emplace_back(std::string("tau_") + axes[i], interval_text(l.tau[i]) + " s");
      out.emplace_back(std::string("beta_v_") + axes[i], interval_text(l.beta_v[i]) + " m/s^2");
      out.emplace_back(std::string("v_max_") + axes[i], format_number(l.v_max[i], 6) + " m/s");
    }
  }
  return out;
}

ReportInput report_from_monitor(const MonitorResult& r, const FlightLog& log, const Scene& scene,
                                const std::vector<Vec3>& path, bool paper_values,
                                const std::string& model_yaml, std::size_t max_boxes_per_set) {
  ReportInput in;
  in.title = "tubewatch: " + (log.source.empty() ? std::string("flight") : log.source);
  in.scene = scene;
  for (const FlightSample& s : log.samples) in.trajectory.push_back(s.position);
  if (!path.empty()) {
    in.path = path;
  } else {
    for (const FlightSample& s : log.samples) {
      if (in.path.empty() || !(in.path.back() == s.waypoint)) in.path.push_back(s.waypoint);
    }
  }
  const double inflation = r.settings.inflation_m.value_or(scene.inflation);
  in.scene.inflation = inflation;
  const double t0 = log.samples.empty() ? 0.0 : log.samples.front().t;
  for (const FlightSample& s : log.samples) in.viewer.t.push_back(s.t - t0);
  for (const HorizonResult& h : r.horizons) in.viewer.sets.push_back(viewer_tube_set(h, scene, inflation, t0));
  for (std::size_t k = 0; k < r.horizons.size(); ++k) {
    const HorizonResult& h = r.horizons[k];
    in.tube_sets.push_back({h.horizon_s, to_string(h.mode),
                            max_boxes_per_set == 0 ? tube_figure_boxes(h, scene, inflation, 0)
                                                   : tube_figure_outlines(in.viewer.sets[k], 4, max_boxes_per_set)});
    ReportScoreRow row;
    row.horizon_s = h.horizon_s;
    row.mode = to_string(h.mode);
    row.c_cap = h.scores.c_cap;
    row.c_sub = h.scores.c_sub;
    row.comparisons = h.scores.comparisons;
    row.tubes = h.tubes.size();
    row.collision = h.collision;
    if (h.collision && std::isfinite(h.first_collision_t)) {
      row.first_collision_t = h.first_collision_t - (log.samples.empty() ? 0.0 : log.samples.front().t);
    }
    row.collision_obstacle = h.first_collision_obstacle;
    row.mean_width_m = h.scores.mean_width_m;
    row.max_width_m = h.scores.max_width_m;
    if (paper_values && h.mode == MonitorMode::kOpenLoop) {
      if (const auto c = paper_table_column(h.horizon_s)) {
        row.paper_c_cap = c->c_cap;
        row.paper_c_sub = c->c_sub;
        row.paper_collision = c->collision;
      }
    }
    in.scores.push_back(row);
  }
  in.model = model_lines(r.model);
  in.model_text = model_yaml;
  const MonitorSettings& st = r.settings;
  in.settings = {
      {"log", log.source + " (" + std::to_string(log.samples.size()) + " samples)"},
      {"scene", scene.source},
      {"mode", to_string(st.mode)},
      {"stride", st.stride == 0 ? std::string("0 (restart chain only)") : std::to_string(st.stride)},
      {"sensor box", format_number(st.sensor_box_m, 6) + " m (half-width)"},
      {"obstacle inflation", format_number(inflation, 6) + " m"},
      {"reach margin", format_number(st.reach_margin_m, 6) + " m"},
      {"runtime", format_number(r.runtime_s, 4) + " s"},
  };
  if (st.mode == MonitorMode::kClosedLoop) {
    const ClosedLoopSettings& c = st.closed_loop;
    in.settings.push_back({"controller", "kp " + format_number(c.kp, 6) + ", ki " + format_number(c.ki, 6) +
                                             ", saturation " + format_number(c.saturation, 6) + ", " +
                                             format_number(c.control_rate_hz, 6) + " Hz"});
  }
  return in;
}

}  // namespace tubewatch
