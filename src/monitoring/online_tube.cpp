// One online tube, built tick by tick (online_tube.hpp: why it stays sound).
#include "tubewatch/monitoring/online_tube.hpp"

#include <algorithm>

namespace tubewatch {

OnlineTube::OnlineTube(const UncertainModel& model, const ClosedLoopRoute& route, const ObstacleSets& obstacles,
                       double sensor_box_m, std::size_t max_branches, double period_s, std::size_t capacity)
    : obstacles_(&obstacles), stepper_(model, route, sensor_box_m, max_branches), period_(period_s) {
  ticks_.reserve(capacity);
  scratch_.obstacle.reserve(64);
}

void OnlineTube::push(double t0, double t1, const PositionBox& over) {
  scratch_.possible = false;
  scratch_.first_t = std::numeric_limits<double>::infinity();
  scratch_.depth_m = 0.0;
  scratch_.obstacle_index = 0;
  obstacles_->check(over, t0, t1, &scratch_);
  OnlineTick tick;
  tick.t0 = t0;
  tick.t1 = t1;
  tick.over = over;
  tick.hit = scratch_.possible;
  tick.obstacle = scratch_.obstacle_index;
  tick.depth_m = scratch_.depth_m;
  tick.leaves_arena = !obstacles_->inside_arena(over);
  if (ticks_.size() == ticks_.capacity() && head_ > 0) {
    // Compact in place rather than grow: the dropped past is at the front.
    ticks_.erase(ticks_.begin(), ticks_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  ticks_.push_back(tick);
}

void OnlineTube::start(const OpenLoopPropagator& anchor, double t, const IntervalVector3& first_command,
                       const PiState<Interval>& pi, const TrackerState& tracker, std::span<const SentCommand> sent) {
  ticks_.clear();
  head_ = 0;
  started_ = true;
  t_anchor_ = t;
  k_ = 1;
  // The first control period: the command actually sent, held (exact or an
  // enclosure of it); the propagator's step encloses every position over it.
  OpenLoopPropagator first = anchor;
  const double t1 = t + period_;
  const PositionBox over = first.step(Interval(t1) - Interval(t), first_command);
  push(t, t1, over);
  reached_ = t1;
  // From there on the PI law runs on the predicted set.
  stepper_.reset(first, pi, tracker, t1, sent);
}

bool OnlineTube::extend(double t_target, std::size_t budget) {
  std::size_t spent = 0;
  while (reached_ < t_target) {
    if (spent > 0 && spent + stepper_.branches() > budget) return false;
    // Ticks at t_a + k * period computed from the anchor time: no accumulated drift.
    const double t0 = reached_;
    double t1 = t_anchor_ + static_cast<double>(k_ + 1) * period_;
    if (!(t1 > t0)) t1 = rounding::next_up(t0);
    spent += stepper_.branches();
    const PositionBox over = stepper_.advance(Interval(t1) - Interval(t0));
    push(t0, t1, over);
    reached_ = t1;
    ++k_;
  }
  return true;
}

void OnlineTube::drop_before(double t) noexcept {
  while (head_ < ticks_.size() && ticks_[head_].t1 <= t) ++head_;
}

}  // namespace tubewatch
