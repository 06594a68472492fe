#pragma once
// OnlineTube: one closed-loop tube of the online monitor, built a few ticks at a
// time, with each tick's verdict (obstacles met, arena) stored as it is computed.
//
// A tube starts at an anchor (an enclosure of the state at t_a, the command sent at
// t_a, the controller's state) and advances tick by tick, t_a + k * period, with the
// ClosedLoopStepper (the one closed-loop implementation). Every tick's set over
// [t_k, t_{k+1}] is checked against every inflated obstacle swept over that same
// interval, and the result is stored with the tick.
//
// Why a tube may be built over several updates and used long after its anchor
// (the incremental scheme of online_monitor.hpp): the tube started at t_a contains
// every trajectory the model allows from the anchor box, whatever happens later;
// the true position was in the anchor box at t_a, so the truth stays in the tube's
// tick sets at every time the tube covers. Later measurements would make a
// tighter tube, never a more valid one. Each stored tick verdict depends only on
// the tick's set and interval, so it stays true too. Hence, at a later time t, the
// ticks of an older tube that overlap [t, t + h] enclose the positions over
// [t, t + h] and their stored verdicts are the verdicts of that window (a tube
// from an older anchor is wider: sound, less sharp).
//
// Storage: a ring of ticks reserved up front; drop_before() forgets the past.
#include <cstddef>
#include <span>
#include <limits>
#include <vector>

#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/models/position_box.hpp"

namespace tubewatch {

/// One tick of an online tube and its verdicts.
struct OnlineTick {
  double t0 = 0.0, t1 = 0.0;     ///< the tick's interval, s
  PositionBox over{};            ///< enclosure of the positions over [t0, t1]
  bool hit = false;              ///< `over` meets an inflated (swept) obstacle
  std::size_t obstacle = 0;      ///< the first obstacle met (scene order)
  double depth_m = 0.0;          ///< largest penetration over the obstacles met, m
  bool leaves_arena = false;     ///< `over` is not inside the arena
};

class OnlineTube {
 public:
  /// model, route and obstacles must outlive the tube. capacity: ticks reserved.
  OnlineTube(const UncertainModel& model, const ClosedLoopRoute& route, const ObstacleSets& obstacles,
             double sensor_box_m, std::size_t max_branches, double period_s, std::size_t capacity);

  /// Starts a new tube at t from `anchor`; the first tick holds `first_command`
  /// (an enclosure of the command acting until the next control loop).
  /// For a delayed lag model `sent` holds the commands sent up to t (the
  /// stepper's delay line, ClosedLoopStepper::reset).
  void start(const OpenLoopPropagator& anchor, double t, const IntervalVector3& first_command,
             const PiState<Interval>& pi, const TrackerState& tracker, std::span<const SentCommand> sent = {});
  void clear() noexcept { started_ = false; head_ = 0; ticks_.clear(); }
  bool started() const noexcept { return started_; }

  /// Adds ticks until the tube reaches t_target or `budget` branch-ticks (ticks times
  /// branches) are spent (at least one tick when not yet reached). Returns true when
  /// reached() >= t_target. Throws ValidationError like the stepper.
  bool extend(double t_target, std::size_t budget);
  /// Forgets the ticks that end at or before t (they cannot matter for the future).
  void drop_before(double t) noexcept;

  double anchor_time() const noexcept { return t_anchor_; }
  /// The end of the last tick computed, s.
  double reached() const noexcept { return reached_; }
  /// The enclosure at reached() (the stepper's hull).
  PositionBox end_box() const { return stepper_.hull(); }
  std::size_t branches() const noexcept { return stepper_.branches(); }
  /// The stored ticks, oldest first.
  const OnlineTick* begin() const noexcept { return ticks_.data() + head_; }
  const OnlineTick* end() const noexcept { return ticks_.data() + ticks_.size(); }

 private:
  void push(double t0, double t1, const PositionBox& over);

  const ObstacleSets* obstacles_;
  ClosedLoopStepper stepper_;
  double period_;
  bool started_ = false;
  double t_anchor_ = 0.0, reached_ = 0.0;
  std::size_t k_ = 0;  // ticks computed since the anchor
  std::vector<OnlineTick> ticks_;
  std::size_t head_ = 0;
  CollisionVerdict scratch_;  // reused: keeps its string's capacity
};

}  // namespace tubewatch
