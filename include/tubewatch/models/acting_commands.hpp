#pragma once
// The commands a drone feels: the logged or sent commands delayed by the model's
// latency [L] and turned by its heading offset [psi] (uncertain_model.hpp), as
// enclosures over a step (delay_line.hpp holds the commands sent online).
#include <vector>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/models/delay_line.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

/// R([psi]) [u]: the command box turned by the heading offset about z (x' = c u_x - s u_y,
/// y' = s u_x + c u_y, z' = u_z with c, s the enclosures of cos and sin over [psi]):
/// an outward-rounded enclosure of R(psi) u for every psi in [psi] and u in [u].
IntervalVector3 rotate_command(const Interval& heading, const IntervalVector3& u) noexcept;

/// The commands of a log as the drone feels them under the lag model's latency and
/// heading: element k (k < samples) encloses R(psi) u(t - L) for every t in
/// [t_k, t_{k+1}] (the last sample: t = t_k), every L in [L] and psi in [psi], where
/// u(s) is the logged command j on [t_j, t_{j+1}) and, before t_0, any command with
/// |u_i| <= u_max. Proof: s = t - L ranges over [t_k - L_hi, t_{k+1} - L_lo], whose
/// ends are computed outward (a wider range only adds commands); u is piecewise
/// constant, so u(s) is one of the commands active somewhere in that range, all of
/// which the hull holds; rotate_command then encloses R(psi) of the hull. A
/// command that changes within the step is covered too: the lag's closed form with
/// an interval forcing encloses every forcing function with values in it
/// (lag_axis_advance: the weights of the convolution are positive). Without
/// latency or heading (model.delayed() false) the logged command itself, exactly.
std::vector<IntervalVector3> acting_commands(const FlightLog& log, const LagVelocityModel& model);

/// The command acting over [t0, t1] from the commands sent in `line` (DelayLine):
/// every command in force at some time of [t0 - L_hi, t1 - L_lo] (ends rounded
/// outward), turned by R([psi]) (rotate_command). An enclosure for every L in [L]
/// and psi in [psi]; before the line's oldest command, any |u_i| <= u_max.
IntervalVector3 acting_command(const DelayLine& line, const LagVelocityModel& model, double t0, double t1) noexcept;

}  // namespace tubewatch
