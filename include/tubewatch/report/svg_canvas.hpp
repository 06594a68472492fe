#pragma once
// SvgCanvas: a 2-D drawing in world coordinates (metres) written as SVG 1.1.
//
// It knows nothing of scenes, tubes or monitors: figures.hpp builds the paper's
// figures from these primitives. The world-to-pixel map keeps the aspect ratio
// (one metre is the same number of pixels on both axes, so boxes look like the
// boxes they are) and puts the world's y axis upwards:
//   px = left + (x - x_min) * scale,   py = top + (y_max - y) * scale.
// Every text and attribute value is escaped (xml_escape.hpp).
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tubewatch {

/// The world rectangle a canvas shows, metres (x_min < x_max, y_min < y_max).
struct WorldWindow {
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
};

/// How a shape is painted. Empty strings leave the SVG default out.
struct SvgStyle {
  std::string fill = "none";      ///< CSS colour or "none"
  double fill_opacity = 1.0;      ///< 0..1
  std::string stroke = "none";    ///< CSS colour or "none"
  double stroke_width = 1.0;      ///< pixels
  double stroke_opacity = 1.0;    ///< 0..1
  std::string dash;               ///< stroke-dasharray in pixels, "" = solid
  std::string css_class;          ///< class attribute (tests and the report's CSS use it)
};

/// One line of a legend: a swatch painted with `style` and a label.
struct LegendEntry {
  std::string label;
  SvgStyle style;
  bool as_line = false;  ///< draw the swatch as a line (trajectories) rather than a square
};

class SvgCanvas {
 public:
  /// A canvas showing `world` at `px_per_m` pixels per metre, with margins (pixels)
  /// around the plot area for axes, labels and a title. Throws SettingError when
  /// the window is empty, not finite, or the scale is not positive.
  SvgCanvas(WorldWindow world, double px_per_m, double margin_left = 60.0,
            double margin_right = 20.0, double margin_top = 40.0, double margin_bottom = 50.0);

  double width_px() const noexcept { return width_; }
  double height_px() const noexcept { return height_; }
  const WorldWindow& world() const noexcept { return world_; }
  /// World to pixel (the formulas at the top of this file; plain doubles, not guaranteed:
  /// a drawing needs no enclosure).
  double px(double x) const noexcept { return left_ + (x - world_.x_min) * scale_; }
  double py(double y) const noexcept { return top_ + (world_.y_max - y) * yscale_; }
  /// A chart, not a map: `px_per_y` pixels per unit of the vertical axis (a
  /// clearance in metres against a time in seconds), the rest as above.
  static SvgCanvas chart(WorldWindow world, double px_per_x, double px_per_y, double margin_left = 60.0,
                         double margin_right = 20.0, double margin_top = 40.0, double margin_bottom = 50.0);

  /// Axis-aligned rectangle with corners (x0, y0), (x1, y1) in world coordinates
  /// (in any order). `title` (optional) becomes an SVG <title> tooltip.
  void rect(double x0, double y0, double x1, double y1, const SvgStyle& style,
            std::string_view title = {});
  /// Rectangle in pixels (top-left corner, width, height): marks outside the plot area.
  void rect_px(double x, double y, double w, double h, const SvgStyle& style);
  /// Segment between two world points.
  void line(double x0, double y0, double x1, double y1, const SvgStyle& style);
  /// Open polyline through world points (nothing for fewer than 2 points).
  void polyline(const std::vector<std::pair<double, double>>& points, const SvgStyle& style);
  /// Many segments in one <path> (trees with thousands of edges stay small).
  void segments(const std::vector<std::pair<std::pair<double, double>, std::pair<double, double>>>& segs,
                const SvgStyle& style);
  /// Disc of radius `r_px` pixels centred on a world point.
  void circle(double x, double y, double r_px, const SvgStyle& style, std::string_view title = {});
  /// Text at a world point; `anchor` is start, middle or end.
  void text(double x, double y, std::string_view s, double size_px = 12.0,
            std::string_view anchor = "start", std::string_view css_class = {});
  /// Text at a pixel position (titles, legends).
  void text_px(double px, double py, std::string_view s, double size_px = 12.0,
               std::string_view anchor = "start", std::string_view css_class = {});
  /// A frame around the plot area with ticks and labels every `nice_step` metres
  /// (1, 2 or 5 times a power of ten, about 6 ticks per axis) and axis titles.
  void axes(std::string_view x_label, std::string_view y_label);
  /// A legend box in the top right corner of the plot area.
  void legend(const std::vector<LegendEntry>& entries);
  /// A title centred above the plot area.
  void title(std::string_view s);
  /// Start / end an SVG group <g class="...">.
  void begin_group(std::string_view css_class);
  void end_group();

  /// The <svg> element (no XML declaration). `with_namespace` adds the SVG
  /// namespace attribute a standalone file needs; HTML5 inlines <svg> without it
  /// (the HTML parser puts it in the SVG namespace), which keeps a report free of
  /// any URL.
  std::string svg_element(bool with_namespace = true) const;
  /// A standalone SVG file: the XML declaration followed by svg_element().
  std::string document() const;

  /// The tick step used by axes() for a span of `span` metres: the smallest of
  /// 1, 2, 5 times a power of ten giving at most `max_ticks` intervals.
  static double nice_step(double span, int max_ticks = 8);

 private:
  void open_shape(std::string_view tag, const SvgStyle& style);
  WorldWindow world_;
  double scale_, yscale_, left_, top_, width_, height_;
  int open_groups_ = 0;
  std::string body_;
};

/// A number as SVG/HTML text with at most `decimals` decimals, trailing zeros
/// dropped ("12.5", "3", "-0.25"); "nan"/"inf" are written out as such.
std::string format_number(double v, int decimals = 2);

}  // namespace tubewatch
