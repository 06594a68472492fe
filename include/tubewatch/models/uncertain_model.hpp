#pragma once
// The uncertain drone models the monitor encloses.
//
//  * AffineVelocityModel (the paper's eq. 6):  w' = [alpha] * u + [beta]
//      w  position (m, arena frame), u the velocity command (the driver's
//      units: a fraction of full stick for the Tello log, m/s for simulated logs),
//      [alpha] either a per-axis 3-vector (diagonal) or a full 3x3 interval
//      matrix (cross-axis coupling, e.g. a yaw offset), unit (m/s) per command
//      unit; [beta] a 3-vector, m/s.
//  * LagVelocityModel (velocity state, the real drone's 0.5-1 s lag):
//      v' = ([k] * u - v) / [tau] + [beta_v],   w' = v
//      [k] (m/s) per command unit, [tau] seconds (> 0), [beta_v] m/s^2, per axis;
//      [v_max] an a priori bound of |v| per axis (m/s), used to enclose the
//      initial velocity soundly (see lag_initial_velocity in velocity_contractor.hpp).
//    With a latency [L] and a heading offset [psi] it is the drone model of
//    issue 12 (docs/identification.md, "The drone model"):
//      v' = ([k] o R([psi]) u(t - [L]) - v) / [tau] + [d],   w' = v
//      R(psi) the rotation about z by psi (the driver's frame to the arena's, as
//      the simulator applies it: drone_dynamics.hpp body_to_arena), o the
//      per-axis product, L the command latency (s), [d] = [beta_v]. L and psi
//      are the airframe's and the radio link's: one unknown value per tube; a
//      tube encloses every L in [L] and psi in [psi] (acting_command in
//      acting_commands.hpp takes the hull over them, which also covers values
//      that change within a tube).
//
// ParameterVariation says what the interval parameters mean over one tube:
//   kConstant      one unknown value of each parameter for the whole tube
//                  (an uncertain ODE; tighter),
//   kPerSample     the parameters may take another value at every logged sample
//                  (a differential inclusion with piecewise-constant parameters:
//                  exactly the authors' DynIbex semantics, one integration per
//                  sample; the `paper` preset).
// A tube computed for kPerSample contains every kConstant trajectory too.
#include <array>
#include <optional>
#include <string>
#include <variant>

#include "tubewatch/arithmetic/interval.hpp"

namespace tubewatch {

enum class ParameterVariation { kConstant, kPerSample };

/// How a measurement relates to the model's position (what c_sub compares):
///  * kPaper: the paper's scores as printed: the measurement box p +- r must lie
///    inside the tube box. A tube of the true position started from p_s +- r
///    then has to grow by the noise of p - p_s at once, so a model identified
///    with c_sub = 1 turns the sensor noise into a velocity (~2r/dt,
///    docs/identification.md);
///  * kNoisy: the measurement is the true position plus an error of at most r
///    per axis (the sensor box), p = w + n. The tube encloses the TRUE position;
///    the prediction of the measurement is the tube grown by r. A comparison is
///    an inclusion when the measurement box lies inside that prediction, i.e.
///    when the measured point lies in the tube, and an intersection when the
///    measurement box meets the tube (the measurement is consistent with the
///    model: c_cap < 1 falsifies the model or the sensor bound).
enum class Observation { kPaper, kNoisy };

/// "paper" / "noisy".
const char* to_string(Observation o) noexcept;

using IntervalVector3 = std::array<Interval, 3>;
using IntervalMatrix3 = std::array<std::array<Interval, 3>, 3>;  ///< row-major: [row][col]

struct AffineVelocityModel {
  /// [alpha] as a 3x3 matrix (row i gives w_i'); a per-axis model has zero
  /// (exact [0,0]) off-diagonal entries and `diagonal` = true.
  IntervalMatrix3 alpha{};
  bool diagonal = true;
  IntervalVector3 beta{};

  /// A per-axis model: alpha = diag(a).
  static AffineVelocityModel per_axis(const IntervalVector3& a, const IntervalVector3& b);
  /// The velocity set [alpha] * u + [beta] for a command u (an enclosure, outward-rounded:
  /// with each parameter appearing once per component the interval evaluation is the
  /// exact range, up to the outward rounding).
  IntervalVector3 velocity(const IntervalVector3& u) const noexcept;
};

struct LagVelocityModel {
  IntervalVector3 k{};       ///< steady-state gain, (m/s) per command unit
  IntervalVector3 tau{};     ///< time constant, s, every bound > 0
  IntervalVector3 beta_v{};  ///< disturbance acceleration, m/s^2
  /// A priori bound |v_i| <= v_max[i] (m/s) of the drone's velocity before a tube
  /// starts; only used to enclose the initial velocity (lag_initial_velocity).
  std::array<double, 3> v_max{2.0, 2.0, 2.0};
  /// The command latency [L], s (lb >= 0): the command sent at t acts from t + L.
  /// [0, 0]: none.
  Interval latency{0.0};
  /// The heading offset [psi], rad: the drone applies R(psi) u. [0, 0]: none.
  Interval heading{0.0};
  /// A priori bound |u_i| <= u_max of the commands the drone may have been sent
  /// before the known history (a tube's first [L] seconds may depend on them);
  /// driver units (the Tello's stick fraction is at most 1).
  double u_max = 1.0;

  /// True when latency or heading is not [0, 0] (the acting command is not the
  /// command sent at the same time).
  bool delayed() const noexcept {
    return !(latency.lb() == 0.0 && latency.ub() == 0.0 && heading.lb() == 0.0 && heading.ub() == 0.0);
  }
};

struct UncertainModel {
  std::string name;  ///< "paper", a file name, ...
  std::variant<AffineVelocityModel, LagVelocityModel> dynamics;
  ParameterVariation variation = ParameterVariation::kPerSample;
  Observation observation = Observation::kPaper;
  /// The measurement half-width the model was identified with, m (model files'
  /// `sensor_box`): monitor and mission use it when they are given none, since
  /// the model's bounds are fitted to it (a narrower box can fail where the
  /// model holds).
  std::optional<double> sensor_box_m;

  bool is_affine() const noexcept { return std::holds_alternative<AffineVelocityModel>(dynamics); }
  bool is_lag() const noexcept { return std::holds_alternative<LagVelocityModel>(dynamics); }
  const AffineVelocityModel& affine() const { return std::get<AffineVelocityModel>(dynamics); }
  const LagVelocityModel& lag() const { return std::get<LagVelocityModel>(dynamics); }

  /// Throws SettingError, naming the parameter, when one is empty, unbounded,
  /// tau/v_max/u_max not positive, the latency negative or over 5 s, the heading
  /// beyond +-pi, or a bound beyond the physical ranges: |alpha|, |k| <= 100 (m/s)
  /// per command unit, |beta| <= 100 m/s, |beta_v| <= 1000 m/s^2, tau <= 100 s,
  /// v_max <= 100 m/s, u_max <= 100.
  void validate() const;
};

/// The authors' code (../shared/data/tello-u2is/README.md): alpha = ([0,1],
/// [-0.4,0.4], [-0.4,0.4]), beta = ([-0.1,0.1], [-0.1,0.1], [0,0.1]), per sample.
UncertainModel paper_model();
/// The paper's printed eq. (8): as paper_model() but beta_z = [-0.1, 0.1].
UncertainModel paper_eq8_model();
/// The drone model of the flight simulator's default drone, identified on two
/// simulated flights (examples/models/sim-drone.yaml: the commands, the held-out
/// figures; tests check that the two agree). The default model of `mission`.
UncertainModel sim_drone_model();
/// The drone model of a lag model's parameters: constant over a tube (they are the
/// airframe's), measurements noisy (the tube encloses the position), as `identify`
/// writes it. Exact (a value).
UncertainModel lag_drone_model(std::string name, const LagVelocityModel& lag);
/// A preset by name ("paper", "paper-eq8", "sim-drone"), or nullopt.
std::optional<UncertainModel> model_preset(const std::string& name);

}  // namespace tubewatch
