#include "tubewatch/monitoring/airframe_split.hpp"

#include <algorithm>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/position_box.hpp"

namespace tubewatch {

namespace {

[[noreturn]] void mismatch(const std::string& what) {
  throw ValidationError("airframe split: the sub-models' tubes do not match (" + what + ")");
}

}  // namespace

// The inner cut points are round-to-nearest values of lb + (ub - lb) j / parts:
// any double between the bounds will do, since both neighbours use the same one,
// so the parts cover [lb, ub] exactly (the file comment's soundness needs nothing
// else).
std::vector<Interval> split_interval(const Interval& x, std::size_t parts) {
  const auto cut = [&](std::size_t j) {
    if (j == 0) return x.lb();
    if (j == parts) return x.ub();
    const double c = x.lb() + (x.ub() - x.lb()) * static_cast<double>(j) / static_cast<double>(parts);
    return std::clamp(c, x.lb(), x.ub());
  };
  std::vector<Interval> out;
  out.reserve(parts);
  for (std::size_t i = 0; i < parts; ++i) out.emplace_back(cut(i), cut(i + 1));
  return out;
}

std::vector<UncertainModel> split_airframe(const UncertainModel& model, std::size_t parts) {
  if (parts == 0 || parts > 16) throw SettingError("airframe-splits: must be between 1 and 16");
  if (parts == 1) return {model};
  if (!model.is_lag()) throw SettingError("airframe-splits: only the drone (lag) model has an airframe to split");
  if (model.variation != ParameterVariation::kConstant) {
    throw SettingError("airframe-splits: needs constant parameters (a per-sample tau may cross parts)");
  }
  const LagVelocityModel& lag = model.lag();
  const std::vector<Interval> tx = split_interval(lag.tau[0], parts), ty = split_interval(lag.tau[1], parts),
                              tz = split_interval(lag.tau[2], parts);
  std::vector<UncertainModel> out;
  out.reserve(parts * parts * parts);
  for (std::size_t iz = 0; iz < parts; ++iz) {
    for (std::size_t iy = 0; iy < parts; ++iy) {
      for (std::size_t ix = 0; ix < parts; ++ix) {
        UncertainModel m = model;
        LagVelocityModel& l = std::get<LagVelocityModel>(m.dynamics);
        l.tau[0] = tx[ix];
        l.tau[1] = ty[iy];
        l.tau[2] = tz[iz];
        out.push_back(std::move(m));
      }
    }
  }
  return out;
}

std::vector<MonitoredTube> unite_tubes(const std::vector<std::vector<MonitoredTube>>& per_model) {
  if (per_model.empty()) mismatch("no sub-model");
  if (per_model.size() == 1) return per_model.front();
  const std::size_t n = per_model.front().size();
  for (const auto& tubes : per_model) {
    if (tubes.size() != n) mismatch("number of tubes");
  }
  std::vector<MonitoredTube> out;
  out.reserve(n);
  std::vector<const MonitoredTube*> live;
  for (std::size_t i = 0; i < n; ++i) {
    const MonitoredTube& first = per_model.front()[i];
    live.clear();
    for (const auto& tubes : per_model) {
      const MonitoredTube& t = tubes[i];
      if (t.start_sample != first.start_sample || t.end_sample != first.end_sample ||
          t.comparisons.size() != first.comparisons.size() || t.steps.size() != first.steps.size()) {
        mismatch("tube " + std::to_string(i) + "'s start, end, comparisons or steps");
      }
      if (!t.model_contradicted) live.push_back(&t);
    }
    const bool refuted = live.empty();
    if (refuted) {
      for (const auto& tubes : per_model) live.push_back(&tubes[i]);
    }
    MonitoredTube u = first;
    u.model_contradicted = refuted;
    u.collision = {};
    u.reach_guaranteed = true;
    u.reach_possible = false;
    u.may_leave_arena = false;
    u.branches = 0;
    for (std::size_t c = 0; c < u.comparisons.size(); ++c) {
      Comparison& uc = u.comparisons[c];
      uc = live.front()->comparisons[c];
      for (const MonitoredTube* t : live) {
        const Comparison& tc = t->comparisons[c];
        if (tc.sample != uc.sample) mismatch("compared samples of tube " + std::to_string(i));
        uc.meets = uc.meets || tc.meets;
        uc.inside = uc.inside || tc.inside;
        uc.box = box_hull(uc.box, tc.box);
      }
      uc.box_width_m = largest_side(uc.box);
    }
    for (std::size_t s = 0; s < u.steps.size(); ++s) {
      PositionStep& us = u.steps[s];
      us = live.front()->steps[s];
      for (const MonitoredTube* t : live) {
        us.at_end = box_hull(us.at_end, t->steps[s].at_end);
        us.over_step = box_hull(us.over_step, t->steps[s].over_step);
      }
    }
    for (const MonitoredTube* t : live) {
      const CollisionVerdict& tc = t->collision;
      if (tc.possible) {
        if (!u.collision.possible || tc.first_t < u.collision.first_t) {
          u.collision.obstacle = tc.obstacle;
          u.collision.obstacle_index = tc.obstacle_index;
          u.collision.first_t = tc.first_t;
        }
        u.collision.possible = true;
        u.collision.depth_m = std::max(u.collision.depth_m, tc.depth_m);
      }
      u.reach_guaranteed = u.reach_guaranteed && t->reach_guaranteed;
      u.reach_possible = u.reach_possible || t->reach_possible;
      u.may_leave_arena = u.may_leave_arena || t->may_leave_arena;
      u.branches = std::max(u.branches, t->branches);
    }
    out.push_back(std::move(u));
  }
  return out;
}

}  // namespace tubewatch
