#pragma once
// The 3-D viewer's data (issue 14): what report.html's viewer shows, as plain
// values (no monitor types), and its encoding into the page.
//
// Size: boxes go into the page as base64 typed arrays (Float32), at most
// `max_boxes_per_tube` per tube: consecutive monitor steps are merged into their
// hull (an enclosure of the steps it replaces), and each float bound is rounded
// outward (lower bounds down, upper bounds up), so every drawn box contains the
// monitor's boxes it stands for. Times are Float32 seconds since the log's start
// (to 2 microseconds over an hour), for display only.
#include <cstddef>
#include <string>
#include <vector>

#include "tubewatch/geometry/aligned_box.hpp"
#include "tubewatch/geometry/box_distance.hpp"  // box_gap, for the tubes' clearance
#include "tubewatch/geometry/vec3.hpp"
#include "tubewatch/report/figures.hpp"

namespace tubewatch {

/// One tube as the viewer draws it.
struct ViewerTube {
  double t_start = 0.0;               ///< s since the log's start
  std::vector<AlignedBox> boxes;      ///< in time order, hulls of the monitor's steps
  std::vector<double> box_t_end;      ///< the end time of each box, s since the log's start
  std::vector<BoxVerdict> verdicts;   ///< per box
  double clearance_m = 0.0;           ///< least distance of the tube to an inflated obstacle (0: they meet)
  bool alarm = false;                 ///< the monitor flagged a possible collision
  bool model_failure = false;         ///< a comparison outside the tube, or the model contradicted at the start
};

struct ViewerTubeSet {
  double horizon_s = 0.0;
  std::string mode;  ///< "open-loop", "closed-loop"
  std::vector<ViewerTube> tubes;  ///< by start time
};

/// Something that happened at a time, for the timeline (a mission's plan,
/// replan, alarm, model failure, ...).
struct ViewerEvent {
  double t = 0.0;      ///< s since the log's start
  std::string kind;    ///< "plan", "replan", "alarm", "model-failure", ...
  std::string detail;
};

/// The flight's measured times (s since the log's start), one per trajectory point.
struct ViewerData {
  std::vector<double> t;
  std::vector<ViewerTubeSet> sets;
  /// Every path planned, in order (a mission's plans and replans); the report's
  /// path is drawn besides.
  std::vector<std::vector<Vec3>> plans;
  std::vector<ViewerEvent> events;
  std::size_t max_boxes_per_tube = 12;
};

/// Merges `boxes` (with their end times) into at most `max_boxes` hulls of
/// consecutive runs; the verdict of a hull is the worst of its boxes (collision
/// over leaving the arena over free). max_boxes 0: no merge. Exact (hulls of
/// doubles are exact).
ViewerTube merged_tube(const ViewerTube& tube, std::size_t max_boxes);

/// Float32 outward: the largest float <= x (down) or the smallest float >= x (up).
float float_down(double x) noexcept;
float float_up(double x) noexcept;

struct ReportInput;

/// The page's data as one JSON object (see web/viewer.js, decode()): the scene,
/// the path, the trees, the flight and every tube set, arrays as base64. Every '<'
/// is written as \u003c, so the text can sit inside a <script> element.
std::string viewer_json(const ReportInput& input, const ViewerData& data);

/// The viewer's HTML: a root element, the data, three.js and the viewer as inline
/// scripts, and the module that starts it. Empty when the build bundled no viewer
/// (viewer_assets.hpp).
std::string viewer_section_html(const ReportInput& input, const ViewerData& data);

}  // namespace tubewatch
