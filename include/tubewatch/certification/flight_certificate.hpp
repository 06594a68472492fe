#pragma once
// FlightCertificate: a proof that a planned flight cannot hit anything, under an
// uncertain model (issue 15). The certificate of a path is the closed-loop tube
// of the whole flight, from the start set to the goal, computed by the monitor's
// own engine (monitoring/closed_loop_stepper.hpp: the PI law on the predicted
// set, way point switching as branches, the model's latency and heading); it is
// a certificate when
//   (a) no box of the tube (the set over each control period) meets an obstacle
//       inflated by the scene's inflation (the monitor's collision test,
//       ObstacleSets: exact decisions on outward-rounded boxes),
//   (b) every box lies in the arena shrunk by half the scene's inflation (the
//       drone's half-size: its body stays in the hall), and
//   (c) every branch has reached the goal (the tracker's final margin, measured)
//       before max_flight_s.
//
// Soundness. The stepper's tube encloses every trajectory the model allows from
// the start set (closed_loop_tube.hpp and closed_loop_stepper.hpp carry the
// proofs; tests/monitoring/test_monitor_soundness.cpp the sampled oracles), for
// every way point switching sequence the measurements allow. So if (a)-(c) hold,
// every flight the model allows, from any state of the start set, reaches the
// goal without meeting an inflated obstacle or leaving the shrunk arena.
// What the proof assumes, stated where it is set (CertificateSettings):
// the drone starts in the start set (position box, velocity box, and the
// commands sent before: by default a drone hovering with zero commands), the
// measurements are within the sensor box of the truth, and the model holds
// (its parameters and disturbance inside their intervals: the out-of-sample
// question, docs/identification.md). A certificate is re-checked independently
// by `tubewatch monitor --certificate` (certificate_file.hpp), which recomputes
// the tube from the file's start set and path.
//
// The clearance is a figure of merit (rounded to nearest, box_distance.hpp): the
// least Euclidean gap between a tube box and an inflated obstacle, or a face of
// the shrunk arena; the proof is (a)-(c), not this number.
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/control/pi_settings.hpp"
#include "tubewatch/geometry/vec3.hpp"
#include "tubewatch/models/delay_line.hpp"
#include "tubewatch/models/position_box.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/scene/scene.hpp"

namespace tubewatch {

/// The start set and the limits of a certificate. Defaults: a drone hovering at
/// the path's first point, as measured by the mocap.
struct CertificateSettings {
  /// Half-width of the measurement box (m), the controller's noise; nullopt: the
  /// model's (UncertainModel::sensor_box_m), else 0.002 (the mocap's accuracy).
  std::optional<double> sensor_box_m;
  /// Half-width of the start position box around path[0] (m); nullopt: the
  /// sensor box (the start is a measurement).
  std::optional<double> start_half_width_m;
  /// Half-width of the start velocity box (m/s, every axis): a hovering drone.
  double start_speed_m_s = 0.05;
  /// An explicit start set instead (a certificate file's, a measured state):
  /// these boxes replace path[0] +- start_half_width_m and +- start_speed_m_s.
  std::optional<PositionBox> start_box;
  std::optional<IntervalVector3> start_velocity;
  /// The commands sent before the start, on the scene's clock (as start_time_s;
  /// in time order, the last at most start_time_s; one sent at exactly
  /// start_time_s is the first period's command, as the controller already sent
  /// it): a drone taken over in flight (mission --certify replans from the online
  /// monitor's state, whose times these are: no clock is shifted, so no send time
  /// is rounded). nullopt: the hovering drone's zero command, in force from
  /// start_time_s - latency.
  std::optional<std::vector<SentCommand>> sent_before;
  /// The flight's start time on the scene's clock (s): where moving obstacles are.
  double start_time_s = 0.0;
  /// The flight must be over (every branch at the goal) within this time (s).
  double max_flight_s = 60.0;
  /// Way point branches allowed in the tube (more: not certified, with the reason).
  std::size_t max_branches = 64;
  /// The closed-loop set: boxes (the monitor's default) or the zonotope engine
  /// (monitoring/zonotope_closed_loop.hpp; the drone model with ki = 0).
  bool zonotope = false;
  /// Keep every box of the tube (certificate file, figures); false keeps none.
  bool keep_boxes = true;
};

/// One control period of the certified tube.
struct CertificateStep {
  double t0 = 0.0, t1 = 0.0;  ///< the period (s from the start; outward-rounded)
  PositionBox over{};         ///< every position the model allows over it
  std::size_t branches = 0;   ///< way point branches at its end
};

struct FlightCertificate {
  bool certified = false;
  /// Why not, when certified is false: the obstacle and time, the arena face,
  /// the time limit or the branch limit.
  std::string reason;
  std::vector<Vec3> path;            ///< the way points certified (start ... goal)
  PositionBox start_box{};           ///< the start set's position box
  IntervalVector3 start_velocity{};  ///< and its velocity box
  double sensor_box_m = 0.0;
  /// The time by which every branch has reached the goal (an upper bound), s;
  /// +inf when not certified.
  double flight_time_s = std::numeric_limits<double>::infinity();
  /// Least gap from a tube box to an inflated obstacle or to the shrunk arena's
  /// faces over the certified part (figure of merit), m; 0 when a box meets one.
  double clearance_m = std::numeric_limits<double>::infinity();
  /// When not certified because of an obstacle: its index and the first time.
  std::optional<std::size_t> failed_obstacle;
  double failed_t = std::numeric_limits<double>::infinity();
  /// The planned way point being flown to (path index) when it failed.
  std::size_t failed_waypoint = 0;
  std::size_t max_branches_seen = 0;
  std::vector<CertificateStep> steps;  ///< the tube (when keep_boxes)
  double compute_s = 0.0;              ///< wall time of the certification
};

/// Certifies `path` (path[0] the start, back() the goal; at least two points) in
/// `scene` under `model`, flown by the PI law `pi` (its rate is the control
/// rate). Never throws for an uncertifiable flight (certified = false and the
/// reason); throws SettingError for invalid settings (a path with fewer than two
/// points, a non-finite point, invalid PI settings).
FlightCertificate certify_flight(const Scene& scene, const UncertainModel& model, const PiSettings& pi,
                                 const std::vector<Vec3>& path, const CertificateSettings& settings = {});

}  // namespace tubewatch
