#pragma once
// From the monitor's results (monitoring/monitor.hpp) to the report's plain data
// (html_report.hpp): the tube boxes of each horizon with their verdict colour,
// the score rows (with the paper's values beside them when asked), the model
// and the settings. The only place where the report layer reads monitor types.
#include <string>
#include <vector>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/report/html_report.hpp"

namespace tubewatch {

/// The boxes of every tube of `h` as figure boxes: per step the box over the
/// step (PositionStep::over_step, which encloses the positions during the step),
/// coloured kCollision when it meets an inflated obstacle of `scene` (inflation
/// `inflation_m`), else kLeavesArena when it is not inside the arena, else kFree.
/// Needs tubes computed with MonitorSettings::keep_steps (else only the start
/// boxes are drawn). `max_boxes` > 0 keeps every n-th step so that at most about
/// that many boxes are drawn (each kept box is still a true enclosure of its step).
std::vector<FigureBox> tube_figure_boxes(const HorizonResult& h, const Scene& scene,
                                         double inflation_m, std::size_t max_boxes = 0);

/// The 3-D viewer's tubes of `h`: per tube its boxes over each step (coloured as
/// tube_figure_boxes does), their end times, the tube's least distance to an
/// inflated obstacle (0 when the monitor flagged it), its alarm and whether it
/// failed (a comparison outside, or the model contradicted at its start). Times in
/// s since `t0` (the log's first sample).
ViewerTubeSet viewer_tube_set(const HorizonResult& h, const Scene& scene, double inflation_m, double t0);

/// A few tubes of `set` for a static figure: the first and the last tube the
/// monitor flagged, and instants spread evenly over the flight, `max_tubes` in
/// all; each tube's steps merged into at most max_boxes / (tubes chosen) hulls
/// (merged_tube: each hull encloses the steps it stands for).
std::vector<FigureBox> tube_figure_outlines(const ViewerTubeSet& set, std::size_t max_tubes, std::size_t max_boxes);

/// The model as name/value lines with units (affine: alpha and beta per axis or
/// the matrix; lag: k, tau, beta_v, v_max), and its variation.
std::vector<std::pair<std::string, std::string>> model_lines(const UncertainModel& model);

/// A complete report input from a monitor run: the scene, the log's measured
/// trajectory and way points (the distinct way points in flight order, or
/// `path` when given), one tube set and one score row per horizon, the model
/// (and its YAML text when `model_yaml` is not empty), and the settings. With
/// `paper_values`, the rows of the paper's horizons (1, 3, 12, 15 s, open loop)
/// carry the paper's table (monitoring/paper_reference.hpp). The figures' tubes:
/// with `max_boxes_per_set` > 0, four tubes (tube_figure_outlines) in at most that
/// many boxes; 0, every step of every tube. The viewer gets every tube.
ReportInput report_from_monitor(const MonitorResult& result, const FlightLog& log, const Scene& scene,
                                const std::vector<Vec3>& path = {}, bool paper_values = false,
                                const std::string& model_yaml = {}, std::size_t max_boxes_per_set = 100);

}  // namespace tubewatch
