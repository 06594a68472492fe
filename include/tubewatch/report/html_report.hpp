#pragma once
// The HTML report: ONE self-contained file (inline SVG, inline CSS, the 3-D
// viewer's scripts inline when the build bundled it, no URL of any kind) with
// the 3-D viewer, the figures, the score table per horizon and mode, the model
// and the run's settings. The inputs are plain data (ReportInput), so
// that the monitor, the demo and the tests fill them without this layer knowing
// their types.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tubewatch/report/figures.hpp"
#include "tubewatch/report/viewer_data.hpp"

namespace tubewatch {

/// One line of the score table: one horizon in one mode (paper eq. 7 and the
/// monitor's verdicts). Optional paper values are printed beside the measured ones.
struct ReportScoreRow {
  double horizon_s = 0.0;
  std::string mode;                 ///< "open-loop", "closed-loop", ...
  double c_cap = 0.0;               ///< fraction of comparisons where the boxes meet
  double c_sub = 0.0;               ///< fraction where the measurement box is inside
  std::size_t comparisons = 0;
  std::size_t tubes = 0;
  bool collision = false;
  std::optional<double> first_collision_t;  ///< seconds since the log's start
  std::string collision_obstacle;           ///< name of the first obstacle met, if any
  double mean_width_m = 0.0;        ///< mean of the compared boxes' largest side
  double max_width_m = 0.0;         ///< largest side of the widest compared box
  std::optional<double> paper_c_cap, paper_c_sub;
  std::optional<bool> paper_collision;
};

/// The tube boxes of one horizon in one mode, for one pair of figures.
struct ReportTubeSet {
  double horizon_s = 0.0;
  std::string mode;
  std::vector<FigureBox> boxes;
};

/// A planner tree with the path it found (figures 2 and 3 of the paper).
struct ReportTree {
  std::string name;  ///< "RRT", "RRT*"
  std::vector<TreeEdge> edges;
  std::vector<Vec3> path;
};

struct ReportInput {
  std::string title = "tubewatch report";
  Scene scene;
  std::vector<Vec3> path;        ///< planned way points
  std::vector<Vec3> trajectory;  ///< measured positions
  std::vector<ReportTubeSet> tube_sets;
  std::vector<ReportTree> trees;
  std::vector<ReportScoreRow> scores;
  /// The model as name/value lines (e.g. "alpha_x", "[0, 1]"); units in the value.
  std::vector<std::pair<std::string, std::string>> model;
  std::string model_text;  ///< optional verbatim text (the model's YAML), shown in <pre>
  /// The run's settings as name/value lines (log file, sensor box, stride, ...).
  std::vector<std::pair<std::string, std::string>> settings;
  FigureOptions figure_options;
  /// The 3-D viewer's tubes and the trajectory's times (empty sets: the viewer
  /// shows the scene, the path, the trees and the flight).
  ViewerData viewer;
};

/// The report as one HTML5 document. All text is escaped; the figures are the
/// same as those write_report() saves as files, inlined. Throws SettingError when
/// the scene's arena is not a valid box.
std::string render_report_html(const ReportInput& input);

/// What write_report() wrote.
struct ReportFiles {
  std::filesystem::path html;               ///< DIR/report.html
  std::vector<std::filesystem::path> svgs;  ///< every figure as its own .svg file
};

/// Writes DIR/report.html and each figure as DIR/<name>.svg: flight-top.svg,
/// flight-side.svg (scene, path, trajectory), tube-<mode>-<h>s-<view>.svg per
/// tube set, tree-<name>-<view>.svg per tree. Creates DIR (and its parents) when
/// missing. Throws SettingError naming the path when a directory or file cannot be
/// written; files are written whole (to a temporary name, then renamed) so that a
/// failure never leaves a truncated report under its final name.
ReportFiles write_report(const std::filesystem::path& dir, const ReportInput& input);

}  // namespace tubewatch
