#pragma once
// The paper's figures as SVG: a top view (x-y) or a side view (x-z) of the arena
// with the obstacles (raw, filled, and inflated, dashed), the planned path and
// its way points, tube boxes (yellow, semi-transparent, coloured by verdict),
// the measured trajectory (red), and planner trees (the paper's figures 2 and 3);
// and the clearance of the tubes against time. Everything is clipped to the
// axes' window.
//
// Built on SvgCanvas only: nothing here depends on the monitor's or the
// planner's types, so the CLI, the demo and the tests all feed it plain data
// (a Scene, points, boxes, edges). Projections drop the third coordinate; a box
// is drawn as the rectangle it projects to, which contains the projection of
// every point of the box (exactly: projection of a box is the box of the
// projections).
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "tubewatch/geometry/aligned_box.hpp"
#include "tubewatch/geometry/vec3.hpp"
#include "tubewatch/scene/scene.hpp"

namespace tubewatch {

/// Which plane a figure shows.
enum class PlaneView {
  kTopXY,   ///< x to the right, y up (the paper's figures 2 to 6 left)
  kSideXZ,  ///< x to the right, z up
};

/// What the monitor said about a tube box; it picks the box's colour.
enum class BoxVerdict {
  kFree,         ///< meets no inflated obstacle and stays in the arena (yellow)
  kCollision,    ///< may meet an inflated obstacle (orange)
  kLeavesArena,  ///< may leave the arena (violet)
};

/// One box of a tube, metres, with its verdict.
struct FigureBox {
  AlignedBox box;
  BoxVerdict verdict = BoxVerdict::kFree;
};

/// An edge of a planner's tree.
struct TreeEdge {
  Vec3 from, to;
};

/// Everything a flight figure can show; empty parts are left out (with their
/// legend line).
struct FlightFigureData {
  Scene scene;                    ///< arena, obstacles and inflation, start and goal
  std::vector<Vec3> path;         ///< planned way points, in order
  std::vector<FigureBox> tubes;   ///< tube boxes, drawn in order (later on top)
  std::vector<Vec3> trajectory;   ///< measured positions, in time order
  std::vector<TreeEdge> tree;     ///< planner tree edges
  std::string title;
};

struct FigureOptions {
  double plot_width_px = 640.0;  ///< width of the plot area; height follows the aspect ratio
  bool legend = true;
  /// Margin (metres) added around the arena. The window is the arena grown by
  /// this margin, and grown further to hold the path and the trajectory; tube
  /// boxes reaching beyond it are clipped to it (long horizons diverge far out).
  double padding_m = 0.2;
};

/// The figure as a standalone SVG document (with the XML declaration and the SVG
/// namespace) or, with `inline_svg`, as a bare <svg> element for an HTML page.
/// MonitoredTube boxes are <rect class="tube-box verdict-...">, one per box that meets
/// the window; the trajectory is one <polyline class="trajectory">.
/// Throws SettingError when the scene's arena is not a valid box.
std::string flight_figure_svg(const FlightFigureData& data, PlaneView view,
                              const FigureOptions& options = {}, bool inline_svg = false);

/// A planner tree figure (the paper's figures 2 and 3): the scene, the tree's
/// edges and the path found. Same conventions as flight_figure_svg.
std::string tree_figure_svg(const Scene& scene, const std::vector<TreeEdge>& edges,
                            const std::vector<Vec3>& path, const std::string& title,
                            PlaneView view, const FigureOptions& options = {},
                            bool inline_svg = false);

/// The world window a figure of `data` uses in `view` (see FigureOptions::padding_m),
/// as {horizontal min, horizontal max, vertical min, vertical max}.
struct PlaneWindow {
  double h_min, h_max, v_min, v_max;
};
PlaneWindow figure_window(const FlightFigureData& data, PlaneView view,
                          const FigureOptions& options = {});

/// One line of a clearance plot: a horizon's tubes, by start time.
struct ClearanceSeries {
  std::string label;                               ///< "1 s", ...
  std::vector<std::pair<double, double>> points;   ///< (tube start s, least distance to an inflated obstacle m)
  std::vector<double> alarms;                      ///< start times of the tubes flagged "collision possible"
  std::vector<double> failures;                    ///< start times of the tubes the flight left (model failure)
};

struct ClearanceFigureData {
  std::vector<ClearanceSeries> series;
  double t_end = 0.0;  ///< the time axis' end, s
  std::string title;
};

/// Clearance against time, a line per horizon, alarms (red) and model failures
/// (black) ticked under the axis. The vertical axis is clipped at the largest
/// finite clearance (infinite ones, no obstacle in the scene, drawn at the top).
std::string clearance_figure_svg(const ClearanceFigureData& data, const FigureOptions& options = {},
                                 bool inline_svg = false);

/// "top" or "side", for file names.
const char* view_name(PlaneView view) noexcept;

}  // namespace tubewatch
