#pragma once
// Airframe subdivision: the drone model's [tau] cut into parts, one tube per part,
// and the union of those tubes as the monitor's tube (issue 12).
//
// Why: the engines evaluate the lag v' = (k a - v) / tau + d with interval tau at
// every step, which encloses a tau that may change from one step to the next; the
// drone's tau is one value for the whole tube (ParameterVariation::kConstant). With
// the intervals identified on command.txt (tau_y in [0.41, 0.88] s) that difference
// is a large part of the width. Cutting each axis' interval into N parts and running
// the N^3 sub-models shrinks it; it is the plain subdivision of validated numerics
// (the parameter box bisected, every piece enclosed on its own; e.g. Jaulin, Kieffer,
// Didrit, Walter, "Applied Interval Analysis", Springer 2001, ch. 3).
//
// Why the union is sound: under kConstant every trajectory the model allows has one
// tau_i per axis over the whole tube, inside [tau_i], so inside one part on each
// axis (the parts' union is [tau_i] exactly: consecutive parts share their end
// point, the outer ends are the original bounds); the sub-model with those parts
// allows that trajectory, with everything else (k, latency, heading, disturbance,
// noise) unchanged, and its tube encloses it. Its start set is its own: the
// velocity box comes from the velocity contractor under the sub-model's tau, which
// holds every velocity that explains the measurements before the start under that
// tau, so the flight's own velocity when its tau is in the parts. So at every time
// the union of the sub-tubes' boxes holds every position of every flight the model
// allows and the measurements before the start do not refute. (A tau of one part
// with a velocity only another part explains is no such flight: a sampled-flight
// oracle must draw each sub-model's flights from its own start set, as
// tests/monitoring/test_airframe_split.cpp does.) Under kPerSample a trajectory
// may cross parts, and the split is refused (SettingError).
//
// A sub-model refuted by the flight before the tube's start is left out: the tube's
// velocity contractor (velocity_contractor.hpp) found no velocity that explains the
// last measurements under it (MonitoredTube::model_contradicted), so the flight's
// tau is not in its parts unless the whole model is wrong, which a model failure
// reports anyway; when every sub-model is refuted, the tube is refuted and united
// over all of them (the boxes then come from the a priori velocity, as without the
// split). The test is on measurements before the start only, so this is causal.
//
// The united tube (unite_tubes):
//  - a comparison counts as an intersection / inclusion when it is one for some
//    live sub-tube (the measurement meets / lies in the union); its box, and so its
//    width, is the hull of the live sub-tubes' boxes (an enclosure of the union:
//    the width reported is never below the union's);
//  - steps: the hulls of the live sub-tubes' boxes;
//  - collision possible when some live sub-tube's is, first at the earliest of
//    theirs, depth the largest; the union meets an obstacle exactly when one of its
//    members does (the hull could meet one that no member meets: the verdict is
//    the union's, tighter and still sound);
//  - reach guaranteed when every live sub-tube's is; reach possible, arena exit
//    possible when one's is; branches the most of any.
// Cost: N^3 times the tube's. Offline only (MonitorSettings::airframe_splits); the
// online monitor keeps the whole box.
#include <cstddef>
#include <vector>

#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

/// x cut into `parts` (>= 1) consecutive intervals: the first starts at x.lb(), the
/// last ends at x.ub(), each ends where the next starts (an exact cover of x).
std::vector<Interval> split_interval(const Interval& x, std::size_t parts);

/// The sub-models of a lag model with constant parameters whose tau intervals are
/// cut into `parts` equal parts per axis (parts^3 models, x fastest): exact end
/// points (a part's bounds are doubles; consecutive parts share one, the outer ones
/// are [tau_i]'s), everything else copied. parts = 1 gives the model itself.
/// Throws SettingError for parts = 0 or > 16, an affine model, or per-sample
/// parameters.
std::vector<UncertainModel> split_airframe(const UncertainModel& model, std::size_t parts);

/// The union of the tubes of the same horizon, starts and settings under the
/// sub-models of split_airframe (per_model[m][i]: sub-model m's tube i), as the
/// file comment says. Throws ValidationError when the tubes do not match (a
/// different number of tubes, starts or compared samples).
std::vector<MonitoredTube> unite_tubes(const std::vector<std::vector<MonitoredTube>>& per_model);

}  // namespace tubewatch
