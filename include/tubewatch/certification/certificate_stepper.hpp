#pragma once
// CertificateStepper: certify_flight (flight_certificate.hpp) one control period
// at a time. It holds the certificate's closed-loop tube so far (a
// ClosedLoopStepper from the start set), applies the tests (a)-(c) of
// flight_certificate.hpp to every period, and stops at the first verdict.
// certify_flight is a loop of step() to a verdict; this file is that loop's body
// and nothing else, so the two can never disagree.
//
// It is a value: a copy continues the same tube on its own. And extend() lets a
// copy follow a longer path than the one it started on, as long as the new path
// agrees with the old on every way point flown to yet (ClosedLoopStepper::rebind:
// the tube then is the one a stepper started on the new path would compute).
// The certifying tree (certifying_tree.hpp) keeps one per node this way: the
// tube up to the node, continued towards each child, never recomputed from the
// start.
#include <cstddef>
#include <memory>
#include <vector>

#include "tubewatch/certification/flight_certificate.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"

namespace tubewatch {

class CertificateStepper {
 public:
  enum class Status {
    kFlying,     ///< no verdict yet: step() again
    kCertified,  ///< every branch reached the goal, every period passed (a)-(b)
    kFailed,     ///< a period failed, or the time or branch limit: certificate().reason
  };

  /// The start set and the checks of certify_flight(scene, model, pi, path,
  /// settings), with the same validation (SettingError). `model` must outlive
  /// the stepper and its copies (the scene's obstacles are copied).
  CertificateStepper(const Scene& scene, const UncertainModel& model, const PiSettings& pi, std::vector<Vec3> path,
                     const CertificateSettings& settings);

  /// One control period, or nothing when a verdict is already reached. Returns
  /// the status after it.
  Status step();
  Status status() const noexcept { return status_; }
  /// The certificate so far: the path, the start set, the tube's boxes (with
  /// keep_boxes), the clearance over the periods checked, and once a verdict is
  /// reached, the verdict. compute_s is the caller's (certify_flight sets it).
  const FlightCertificate& certificate() const noexcept { return cert_; }
  FlightCertificate& certificate() noexcept { return cert_; }

  /// Time since the flight's start at the end of the periods stepped (s, the
  /// lower end of its enclosure).
  double elapsed_s() const noexcept { return t_.lb() - settings_.start_time_s; }
  /// The least and the largest planned index flown to over the branches.
  std::size_t min_planned_index() const;
  std::size_t max_planned_index() const;
  std::size_t branches() const noexcept { return stepper_.branches(); }
  /// False only when no branch can switch past way point `index` at the next
  /// step(): none flies beyond it, and every branch flying to it is farther from
  /// it than the larger of the two reach margins (plus the sensor box and 1 %).
  /// True is a guess (the stepper may still not switch); false is exact, up to
  /// the slack. The certifying tree stops an edge's tube here.
  bool may_pass(std::size_t index) const;
  /// The hull of the branches' position boxes now.
  PositionBox position() const { return stepper_.hull(); }

  /// Follows `path` from now on (ClosedLoopStepper::rebind): the new path must
  /// agree with the old one on every way point at or before max_planned_index()
  /// (SettingError otherwise). The certificate's path becomes `path`.
  void extend(std::vector<Vec3> path);

 private:
  void fail(std::string why);

  CertificateSettings settings_;
  std::shared_ptr<const ClosedLoopRoute> route_;  // shared by copies; the stepper points into it
  std::shared_ptr<const ObstacleSets> obstacles_;
  PositionBox arena_{};  // the arena shrunk by half the inflation, bounds rounded inward
  ClosedLoopStepper stepper_;
  Interval dt_, t_;
  bool first_tick_ = true;
  Status status_ = Status::kFlying;
  FlightCertificate cert_;
};

}  // namespace tubewatch
