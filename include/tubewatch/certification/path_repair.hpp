#pragma once
// Certified repair (issue 15): take an ordinary plan, certify it
// (flight_certificate.hpp), and where the certificate fails on an obstacle, move or
// add way points locally until it passes.
//
// The method is a greedy local search over path edits, each judged by a full
// certification of the edited path:
//  1. Certify the path. If it is certified, or it failed for a reason no local
//     edit addresses (the time limit, the branch limit, the arena), stop.
//  2. It failed on obstacle O at time t, flying to way point k (segment k-1 -> k).
//     The failing tube box's centre c is pushed away from O: the direction d is
//     from O's nearest point to c, with its component along the segment removed
//     (a detour, not a stall); when c is inside O, the segment's normal that
//     points away from O's centre. Candidates, for each offset s in
//     RepairSettings::offsets_m:
//       (a) a new way point at c's projection on the segment, plus s d;
//       (b) way point k (not the goal) moved by s d;
//       (c) way point k-1 (not the start) moved by s d.
//     A candidate whose segments are not free in the inflated scene
//     (CollisionChecker, exact) is skipped.
//  3. Each candidate is certified; the best is the certified one with the
//     shortest path, else the one that fails latest (progress along the flight).
//     If none fails later than the current path, stop (a local minimum);
//     otherwise keep it and go to 1, at most max_edits times.
//
// Soundness: the search only proposes paths; the result's certificate is
// certify_flight's on the returned path, with the caller's settings, and holds
// by that function's argument whatever edits led there. Nothing of the search
// enters the proof.
#include <cstddef>
#include <vector>

#include "tubewatch/certification/flight_certificate.hpp"

namespace tubewatch {

/// Named settings of the repair, with their defaults.
struct RepairSettings {
  /// Edits kept at most (each one round of candidates).
  std::size_t max_edits = 12;
  /// How far a way point is pushed from the obstacle, m (each one a candidate).
  std::vector<double> offsets_m{0.1, 0.2, 0.35, 0.5};
};

struct RepairResult {
  std::vector<Vec3> path;          ///< the final path (the input when no edit helped)
  FlightCertificate certificate;   ///< certify_flight of `path`: the proof, or why not
  std::size_t edits = 0;           ///< edits kept
  std::size_t certifications = 0;  ///< certify_flight calls made
};

/// Certifies `path` in `scene` under `model` and `pi`, repairing it as above.
/// Throws what certify_flight throws (invalid settings or path).
RepairResult repair_and_certify(const Scene& scene, const UncertainModel& model, const PiSettings& pi,
                                const std::vector<Vec3>& path, const CertificateSettings& settings = {},
                                const RepairSettings& repair = {});

}  // namespace tubewatch
