#pragma once
// Closed-loop tubes: the PI law runs inside the tube on the predicted set.
//
// A tube starts at a measurement like an open-loop one; at every control tick
// (the log's samples, or every 1 / control_rate_hz s) the command is the PI law
// (control/pi_controller.hpp, the one implementation, on Interval) over the
// predicted position box plus the sensor noise (+-sensor_box), saturated, and
// held until the next tick. The integral term is an interval state.
//
// Affine model: per axis, x+ = x + dt ([alpha] u(x + n) + [beta]) with u the
// saturated P law (ki = 0). For fixed alpha, n, beta this map is non-decreasing
// in x when dt * |alpha| * kp <= 1: u is Lipschitz with constant kp (a clamp of
// an affine map), so x2+ - x1+ >= (x2 - x1)(1 - dt |alpha| kp) >= 0. Hence the
// image of [x_lo, x_hi] lies in [f(x_lo), f(x_hi)] evaluated over the other
// intervals: the feedback's contraction is kept (a plain interval evaluation
// would treat the two occurrences of x as independent and grow by (1 + dt kp)
// per tick). Over the tick, for tau in [0, dt], the same argument puts the set
// in the hull of the boxes at both ends. Cross-axis terms (a full alpha
// matrix) are evaluated over the whole box. Parameters may change at every
// tick (kPerSample), which also encloses kConstant. With ki > 0, or when the
// condition fails, or for the lag model, the command interval over the whole
// box is held and the open-loop step (models/model_flow.hpp) encloses it.
//
// Way point switching (control/waypoint_tracker.hpp): a branch whose measured
// position may or may not be within the margin of its target splits into "not
// switched" and "switched" (the integral sum reset); "certainly" and "possibly"
// are decided with outward-rounded squared distances and a relative slack of
// 1e-12 for the controller's own double rounding. Branches with the same tracker
// state are merged every tick (box hull, integral hull): an enclosure, because
// each branch's set is inside the hull and the law is the same.
#include <cstddef>
#include <vector>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

class ObstacleSets;

/// Every closed-loop tube of one horizon (starts as in open loop). Throws
/// SettingError when the way points are missing.
std::vector<MonitoredTube> closed_loop_tubes(const FlightLog& log, const ObstacleSets& obstacles,
                                    const UncertainModel& model, const MonitorSettings& settings,
                                    double horizon_s);

}  // namespace tubewatch
