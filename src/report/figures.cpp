#include "tubewatch/report/figures.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "tubewatch/core/error.hpp"
#include "tubewatch/report/svg_canvas.hpp"

namespace tubewatch {
namespace {

// Horizontal and vertical coordinates of a point in a view.
std::pair<double, double> project(Vec3 p, PlaneView view) {
  return view == PlaneView::kTopXY ? std::pair{p.x, p.y} : std::pair{p.x, p.z};
}

struct Rect2 {
  double h0, v0, h1, v1;
};
Rect2 project(const AlignedBox& b, PlaneView view) {
  const auto lo = project(b.min, view), hi = project(b.max, view);
  return {lo.first, lo.second, hi.first, hi.second};
}

SvgStyle style(std::string fill, double fill_opacity, std::string stroke, double width,
               std::string css, std::string dash = {}, double stroke_opacity = 1.0) {
  SvgStyle s;
  s.fill = std::move(fill);
  s.fill_opacity = fill_opacity;
  s.stroke = std::move(stroke);
  s.stroke_width = width;
  s.css_class = std::move(css);
  s.dash = std::move(dash);
  s.stroke_opacity = stroke_opacity;
  return s;
}

const SvgStyle& arena_style() {
  static const SvgStyle s = style("#f6f6f6", 1.0, "#000", 1.5, "arena");
  return s;
}
const SvgStyle& obstacle_style() {
  static const SvgStyle s = style("#4d4d4d", 0.85, "#222", 1.0, "obstacle");
  return s;
}
const SvgStyle& inflated_style() {
  static const SvgStyle s = style("#9a9a9a", 0.25, "#555", 1.0, "obstacle-inflated", "5,3");
  return s;
}
SvgStyle tube_style(BoxVerdict v) {
  switch (v) {
    case BoxVerdict::kCollision:
      return style("#ff8c00", 0.04, "#d06000", 0.9, "tube-box verdict-collision", {}, 0.9);
    case BoxVerdict::kLeavesArena:
      return style("#b070ff", 0.04, "#7030c0", 0.9, "tube-box verdict-leaves-arena", {}, 0.9);
    case BoxVerdict::kFree:
      break;
  }
  // Outlines with a faint fill: a figure shows a few tubes (monitor_report.hpp,
  // tube_figure_outlines) over the trajectory, which stays readable beneath.
  return style("#ffd400", 0.04, "#b89a00", 0.9, "tube-box verdict-free", {}, 0.9);
}
const SvgStyle& trajectory_style() {
  static const SvgStyle s = style("none", 1.0, "#d00000", 1.6, "trajectory");
  return s;
}
const SvgStyle& path_style() {
  static const SvgStyle s = style("none", 1.0, "#1f5fd0", 1.4, "path", "6,3");
  return s;
}
const SvgStyle& waypoint_style() {
  static const SvgStyle s = style("#1f5fd0", 1.0, "white", 0.8, "waypoint");
  return s;
}
const SvgStyle& tree_style() {
  static const SvgStyle s = style("none", 1.0, "#2a9d2a", 0.6, "tree", {}, 0.75);
  return s;
}

// A rectangle cut to the window; false when nothing of it is inside (or NaN).
bool clip(Rect2& r, const PlaneWindow& w) {
  r.h0 = std::max(r.h0, w.h_min);
  r.v0 = std::max(r.v0, w.v_min);
  r.h1 = std::min(r.h1, w.h_max);
  r.v1 = std::min(r.v1, w.v_max);
  return r.h0 <= r.h1 && r.v0 <= r.v1;
}

void grow(PlaneWindow& w, std::pair<double, double> p) {
  if (!std::isfinite(p.first) || !std::isfinite(p.second)) return;
  w.h_min = std::min(w.h_min, p.first);
  w.h_max = std::max(w.h_max, p.first);
  w.v_min = std::min(w.v_min, p.second);
  w.v_max = std::max(w.v_max, p.second);
}

}  // namespace

const char* view_name(PlaneView view) noexcept {
  return view == PlaneView::kTopXY ? "top" : "side";
}

PlaneWindow figure_window(const FlightFigureData& data, PlaneView view,
                          const FigureOptions& options) {
  const AlignedBox& a = data.scene.arena;
  const bool finite = std::isfinite(a.min.x) && std::isfinite(a.min.y) && std::isfinite(a.min.z) &&
                      std::isfinite(a.max.x) && std::isfinite(a.max.y) && std::isfinite(a.max.z);
  if (!a.is_valid() || !finite || a.min.x == a.max.x ||
      (view == PlaneView::kTopXY ? a.min.y == a.max.y : a.min.z == a.max.z)) {
    throw SettingError("figure: the scene's arena is not a valid box with a non-empty projection");
  }
  const Rect2 r = project(a, view);
  PlaneWindow w{r.h0, r.h1, r.v0, r.v1};
  for (const Vec3& p : data.path) grow(w, project(p, view));
  for (const Vec3& p : data.trajectory) grow(w, project(p, view));
  const double pad = std::max(0.0, options.padding_m);
  w.h_min -= pad;
  w.h_max += pad;
  w.v_min -= pad;
  w.v_max += pad;
  return w;
}

std::string flight_figure_svg(const FlightFigureData& data, PlaneView view,
                              const FigureOptions& options, bool inline_svg) {
  const PlaneWindow w = figure_window(data, view, options);
  if (!(options.plot_width_px > 0.0)) throw SettingError("figure: plot width must be positive");
  SvgCanvas c({w.h_min, w.h_max, w.v_min, w.v_max}, options.plot_width_px / (w.h_max - w.h_min));
  const char* vlabel = view == PlaneView::kTopXY ? "y (m)" : "z (m)";

  c.begin_group("scene");
  Rect2 ar = project(data.scene.arena, view);
  if (clip(ar, w)) c.rect(ar.h0, ar.v0, ar.h1, ar.v1, arena_style(), "arena");
  for (std::size_t i = 0; i < data.scene.obstacles.size(); ++i) {
    const Obstacle& o = data.scene.obstacles[i];
    if (data.scene.inflation > 0.0) {
      Rect2 r = project(data.scene.inflated(i), view);
      if (clip(r, w)) c.rect(r.h0, r.v0, r.h1, r.v1, inflated_style(), o.name + " inflated");
    }
  }
  for (const Obstacle& o : data.scene.obstacles) {
    Rect2 r = project(o.box, view);
    if (clip(r, w)) c.rect(r.h0, r.v0, r.h1, r.v1, obstacle_style(), o.name);
  }
  c.end_group();

  if (!data.tree.empty()) {
    std::vector<std::pair<std::pair<double, double>, std::pair<double, double>>> segs;
    segs.reserve(data.tree.size());
    for (const TreeEdge& e : data.tree) segs.push_back({project(e.from, view), project(e.to, view)});
    c.begin_group("tree-edges");
    c.segments(segs, tree_style());
    c.end_group();
  }

  std::size_t free_boxes = 0, collision_boxes = 0, leaving_boxes = 0;
  if (!data.tubes.empty()) {
    c.begin_group("tubes");
    for (const FigureBox& b : data.tubes) {
      Rect2 r = project(b.box, view);
      // Clipped to the window (a diverged 15 s tube can cover many metres).
      if (!clip(r, w)) continue;  // outside the window, or NaN
      c.rect(r.h0, r.v0, r.h1, r.v1, tube_style(b.verdict));
      (b.verdict == BoxVerdict::kFree ? free_boxes
       : b.verdict == BoxVerdict::kCollision ? collision_boxes
                                              : leaving_boxes)++;
    }
    c.end_group();
  }

  // Obstacle outlines again above the tubes: a diverged tube must not hide what it hits.
  if (!data.tubes.empty()) {
    c.begin_group("obstacle-outlines");
    for (const Obstacle& o : data.scene.obstacles) {
      Rect2 r = project(o.box, view);
      if (clip(r, w)) c.rect(r.h0, r.v0, r.h1, r.v1, style("none", 1.0, "#111", 1.2, "obstacle-outline"));
    }
    c.end_group();
  }

  if (!data.path.empty()) {
    c.begin_group("planned-path");
    std::vector<std::pair<double, double>> pts;
    for (const Vec3& p : data.path) pts.push_back(project(p, view));
    c.polyline(pts, path_style());
    for (std::size_t i = 0; i < data.path.size(); ++i) {
      const auto p = pts[i];
      c.circle(p.first, p.second, 3.0, waypoint_style(), "way point " + std::to_string(i));
    }
    c.end_group();
  }

  if (!data.trajectory.empty()) {
    std::vector<std::pair<double, double>> pts;
    pts.reserve(data.trajectory.size());
    // Points closer than a pixel to the last one drawn are left out (a 95 Hz
    // log has many per pixel); the first and the last are always drawn.
    const double min_px = 1.0;
    for (std::size_t k = 0; k < data.trajectory.size(); ++k) {
      const auto p = project(data.trajectory[k], view);
      if (!pts.empty() && k + 1 < data.trajectory.size() &&
          std::hypot(c.px(p.first) - c.px(pts.back().first), c.py(p.second) - c.py(pts.back().second)) < min_px) {
        continue;
      }
      pts.push_back(p);
    }
    c.polyline(pts, trajectory_style());
  }

  c.begin_group("mission");
  const auto s = project(data.scene.start, view), g = project(data.scene.goal, view);
  c.circle(s.first, s.second, 5.0, style("#00a000", 1.0, "black", 1.0, "start"), "start");
  c.circle(g.first, g.second, 5.0, style("#ffffff", 1.0, "black", 2.0, "goal"), "goal");
  c.end_group();

  c.axes("x (m)", vlabel);
  if (!data.title.empty()) c.title(data.title);
  if (options.legend) {
    std::vector<LegendEntry> legend;
    legend.push_back({"obstacle", obstacle_style(), false});
    if (data.scene.inflation > 0.0 && !data.scene.obstacles.empty()) {
      legend.push_back({"inflated by " + format_number(data.scene.inflation, 3) + " m",
                        inflated_style(), false});
    }
    if (!data.tree.empty()) legend.push_back({"tree", tree_style(), true});
    if (!data.path.empty()) legend.push_back({"planned path", path_style(), true});
    // Swatches with a visible fill (the boxes themselves are outlines).
    auto swatch = [](BoxVerdict v) {
      SvgStyle s = tube_style(v);
      s.fill_opacity = 0.35;
      return s;
    };
    if (free_boxes > 0) legend.push_back({"tube box", swatch(BoxVerdict::kFree), false});
    if (collision_boxes > 0) legend.push_back({"tube box, may collide", swatch(BoxVerdict::kCollision), false});
    if (leaving_boxes > 0) {
      legend.push_back({"tube box, may leave arena", swatch(BoxVerdict::kLeavesArena), false});
    }
    if (!data.trajectory.empty()) legend.push_back({"measured trajectory", trajectory_style(), true});
    c.legend(legend);
  }
  return inline_svg ? c.svg_element(false) : c.document();
}

std::string clearance_figure_svg(const ClearanceFigureData& data, const FigureOptions& options, bool inline_svg) {
  double cmax = 0.0;
  for (const ClearanceSeries& s : data.series) {
    for (const auto& [t, c] : s.points) {
      if (std::isfinite(c)) cmax = std::max(cmax, c);
    }
  }
  cmax = cmax > 0.0 ? 1.1 * cmax : 0.1;
  const double t_end = data.t_end > 0.0 && std::isfinite(data.t_end) ? data.t_end : 1.0;
  const double height_px = 220.0;
  // Room under the axis for the tick rows of alarms and failures, one per series.
  const double ticks_px = 8.0 * static_cast<double>(data.series.size());
  SvgCanvas c = SvgCanvas::chart({0.0, t_end, 0.0, cmax}, options.plot_width_px / t_end, height_px / cmax, 60.0, 20.0,
                                 40.0, 50.0 + ticks_px);
  static const char* kColours[] = {"#1f6fd1", "#2e9e5b", "#d18a1f", "#8a4fd1", "#555555"};
  std::vector<LegendEntry> legend;
  const double below = c.py(0.0) + 44.0;
  for (std::size_t k = 0; k < data.series.size(); ++k) {
    const ClearanceSeries& s = data.series[k];
    const SvgStyle line = style("none", 1.0, kColours[k % 5], 1.4, "clearance");
    std::vector<std::pair<double, double>> pts;
    for (const auto& [t, cl] : s.points) {
      if (!std::isfinite(t)) continue;
      pts.push_back({std::clamp(t, 0.0, t_end), std::isfinite(cl) ? std::clamp(cl, 0.0, cmax) : cmax});
    }
    c.begin_group("clearance-series");
    c.polyline(pts, line);
    // Ticks less than 5 px apart are drawn as one run (a long alarm is one bar).
    auto ticks = [&](std::vector<double> times, const char* colour, const char* cls) {
      std::sort(times.begin(), times.end());
      const double y = below + 8.0 * static_cast<double>(k);
      double run_lo = 0.0, run_hi = -1.0;
      auto flush = [&] {
        if (run_hi >= run_lo) c.rect_px(run_lo - 0.75, y, run_hi - run_lo + 1.5, 6.0, style(colour, 1.0, "none", 0.0, cls));
      };
      for (const double t : times) {
        if (!(t >= 0.0 && t <= t_end)) continue;
        const double x = c.px(t);
        if (run_hi >= run_lo && x - run_hi < 5.0) {
          run_hi = x;
          continue;
        }
        flush();
        run_lo = run_hi = x;
      }
      flush();
    };
    ticks(s.alarms, "#d00000", "alarm");
    ticks(s.failures, "#000000", "model-failure");
    c.end_group();
    legend.push_back({s.label, line, true});
  }
  c.axes("tube start (s); ticks below: alarms (red), model failures (black), a row per horizon",
         "clearance (m)");
  if (!data.title.empty()) c.title(data.title);
  if (options.legend && !legend.empty()) c.legend(legend);
  return inline_svg ? c.svg_element(false) : c.document();
}

std::string tree_figure_svg(const Scene& scene, const std::vector<TreeEdge>& edges,
                            const std::vector<Vec3>& path, const std::string& title,
                            PlaneView view, const FigureOptions& options, bool inline_svg) {
  FlightFigureData d;
  d.scene = scene;
  d.tree = edges;
  d.path = path;
  d.title = title;
  return flight_figure_svg(d, view, options, inline_svg);
}

}  // namespace tubewatch
