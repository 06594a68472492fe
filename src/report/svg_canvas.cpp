#include "tubewatch/report/svg_canvas.hpp"

#include <cmath>
#include <cstdio>

#include "tubewatch/core/error.hpp"
#include "tubewatch/report/xml_escape.hpp"

namespace tubewatch {

std::string format_number(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

SvgCanvas::SvgCanvas(WorldWindow world, double px_per_m, double margin_left, double margin_right,
                     double margin_top, double margin_bottom)
    : world_(world), scale_(px_per_m), yscale_(px_per_m), left_(margin_left), top_(margin_top) {
  const bool finite = std::isfinite(world.x_min) && std::isfinite(world.x_max) &&
                      std::isfinite(world.y_min) && std::isfinite(world.y_max);
  if (!finite || !(world.x_min < world.x_max) || !(world.y_min < world.y_max)) {
    throw SettingError("SvgCanvas: the world window must be finite and non-empty");
  }
  if (!(px_per_m > 0.0) || !std::isfinite(px_per_m)) {
    throw SettingError("SvgCanvas: pixels per metre must be positive");
  }
  if (!(margin_left >= 0 && margin_right >= 0 && margin_top >= 0 && margin_bottom >= 0)) {
    throw SettingError("SvgCanvas: margins must be non-negative");
  }
  width_ = margin_left + (world.x_max - world.x_min) * px_per_m + margin_right;
  height_ = margin_top + (world.y_max - world.y_min) * px_per_m + margin_bottom;
}

SvgCanvas SvgCanvas::chart(WorldWindow world, double px_per_x, double px_per_y, double margin_left,
                           double margin_right, double margin_top, double margin_bottom) {
  SvgCanvas c(world, px_per_x, margin_left, margin_right, margin_top, margin_bottom);
  if (!(px_per_y > 0.0) || !std::isfinite(px_per_y)) throw SettingError("SvgCanvas: pixels per unit must be positive");
  c.yscale_ = px_per_y;
  c.height_ = margin_top + (world.y_max - world.y_min) * px_per_y + margin_bottom;
  return c;
}

void SvgCanvas::open_shape(std::string_view tag, const SvgStyle& s) {
  body_ += '<';
  body_ += tag;
  if (!s.css_class.empty()) body_ += " class=\"" + xml_escape(s.css_class) + '"';
  body_ += " fill=\"" + xml_escape(s.fill.empty() ? "none" : s.fill) + '"';
  if (s.fill_opacity != 1.0) body_ += " fill-opacity=\"" + format_number(s.fill_opacity, 3) + '"';
  body_ += " stroke=\"" + xml_escape(s.stroke.empty() ? "none" : s.stroke) + '"';
  if (s.stroke != "none" && !s.stroke.empty()) {
    body_ += " stroke-width=\"" + format_number(s.stroke_width, 2) + '"';
    if (s.stroke_opacity != 1.0) {
      body_ += " stroke-opacity=\"" + format_number(s.stroke_opacity, 3) + '"';
    }
    if (!s.dash.empty()) body_ += " stroke-dasharray=\"" + xml_escape(s.dash) + '"';
  }
}

void SvgCanvas::rect(double x0, double y0, double x1, double y1, const SvgStyle& style,
                     std::string_view title) {
  const double xa = std::min(x0, x1), xb = std::max(x0, x1);
  const double ya = std::min(y0, y1), yb = std::max(y0, y1);
  open_shape("rect", style);
  body_ += " x=\"" + format_number(px(xa)) + "\" y=\"" + format_number(py(yb)) + "\" width=\"" +
           format_number((xb - xa) * scale_) + "\" height=\"" + format_number((yb - ya) * yscale_) +
           '"';
  if (title.empty()) {
    body_ += "/>\n";
  } else {
    body_ += "><title>" + xml_escape(title) + "</title></rect>\n";
  }
}

void SvgCanvas::rect_px(double x, double y, double w, double h, const SvgStyle& style) {
  open_shape("rect", style);
  body_ += " x=\"" + format_number(x) + "\" y=\"" + format_number(y) + "\" width=\"" + format_number(w) +
           "\" height=\"" + format_number(h) + "\"/>\n";
}

void SvgCanvas::line(double x0, double y0, double x1, double y1, const SvgStyle& style) {
  open_shape("line", style);
  body_ += " x1=\"" + format_number(px(x0)) + "\" y1=\"" + format_number(py(y0)) + "\" x2=\"" +
           format_number(px(x1)) + "\" y2=\"" + format_number(py(y1)) + "\"/>\n";
}

void SvgCanvas::polyline(const std::vector<std::pair<double, double>>& points,
                         const SvgStyle& style) {
  if (points.size() < 2) return;
  SvgStyle s = style;
  s.fill = "none";
  open_shape("polyline", s);
  body_ += " points=\"";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i != 0) body_ += ' ';
    body_ += format_number(px(points[i].first)) + ',' + format_number(py(points[i].second));
  }
  body_ += "\"/>\n";
}

void SvgCanvas::segments(
    const std::vector<std::pair<std::pair<double, double>, std::pair<double, double>>>& segs,
    const SvgStyle& style) {
  if (segs.empty()) return;
  SvgStyle s = style;
  s.fill = "none";
  open_shape("path", s);
  body_ += " d=\"";
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (i != 0) body_ += ' ';
    body_ += 'M' + format_number(px(segs[i].first.first)) + ',' +
             format_number(py(segs[i].first.second)) + 'L' +
             format_number(px(segs[i].second.first)) + ',' +
             format_number(py(segs[i].second.second));
  }
  body_ += "\"/>\n";
}

void SvgCanvas::circle(double x, double y, double r_px, const SvgStyle& style,
                       std::string_view title) {
  open_shape("circle", style);
  body_ += " cx=\"" + format_number(px(x)) + "\" cy=\"" + format_number(py(y)) + "\" r=\"" +
           format_number(r_px) + '"';
  if (title.empty()) {
    body_ += "/>\n";
  } else {
    body_ += "><title>" + xml_escape(title) + "</title></circle>\n";
  }
}

void SvgCanvas::text(double x, double y, std::string_view s, double size_px,
                     std::string_view anchor, std::string_view css_class) {
  text_px(px(x), py(y), s, size_px, anchor, css_class);
}

void SvgCanvas::text_px(double x, double y, std::string_view s, double size_px,
                        std::string_view anchor, std::string_view css_class) {
  body_ += "<text";
  if (!css_class.empty()) body_ += " class=\"" + xml_escape(css_class) + '"';
  body_ += " x=\"" + format_number(x) + "\" y=\"" + format_number(y) + "\" font-size=\"" +
           format_number(size_px) + "\" text-anchor=\"" + xml_escape(anchor) +
           "\" font-family=\"sans-serif\">" + xml_escape(s) + "</text>\n";
}

double SvgCanvas::nice_step(double span, int max_ticks) {
  if (!(span > 0.0) || !std::isfinite(span) || max_ticks < 1) return 1.0;
  const double raw = span / max_ticks;
  double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (int guard = 0; guard < 4; ++guard) {
    for (const double m : {1.0, 2.0, 5.0}) {
      if (m * p >= raw * (1.0 - 1e-12)) return m * p;
    }
    p *= 10.0;
  }
  return 10.0 * p;
}

void SvgCanvas::axes(std::string_view x_label, std::string_view y_label) {
  begin_group("axes");
  SvgStyle frame;
  frame.stroke = "#444";
  frame.stroke_width = 1.0;
  frame.css_class = "frame";
  rect(world_.x_min, world_.y_min, world_.x_max, world_.y_max, frame);
  const double sx = nice_step(world_.x_max - world_.x_min);
  const double sy = nice_step(world_.y_max - world_.y_min);
  const double bottom = py(world_.y_min);
  for (double v = std::ceil(world_.x_min / sx - 1e-9) * sx; v <= world_.x_max + 1e-9 * sx; v += sx) {
    const double x = px(v);
    body_ += "<line class=\"tick\" stroke=\"#444\" stroke-width=\"1\" x1=\"" + format_number(x) +
             "\" y1=\"" + format_number(bottom) + "\" x2=\"" + format_number(x) + "\" y2=\"" +
             format_number(bottom + 5) + "\"/>\n";
    text_px(x, bottom + 18, format_number(std::fabs(v) < 1e-12 ? 0.0 : v, 3), 11, "middle",
            "tick-label-x");
  }
  const double left = px(world_.x_min);
  for (double v = std::ceil(world_.y_min / sy - 1e-9) * sy; v <= world_.y_max + 1e-9 * sy; v += sy) {
    const double y = py(v);
    body_ += "<line class=\"tick\" stroke=\"#444\" stroke-width=\"1\" x1=\"" + format_number(left - 5) +
             "\" y1=\"" + format_number(y) + "\" x2=\"" + format_number(left) + "\" y2=\"" +
             format_number(y) + "\"/>\n";
    text_px(left - 8, y + 4, format_number(std::fabs(v) < 1e-12 ? 0.0 : v, 3), 11, "end",
            "tick-label-y");
  }
  text_px((px(world_.x_min) + px(world_.x_max)) / 2, bottom + 38, x_label, 12, "middle",
          "axis-label");
  const double ymid = (py(world_.y_min) + py(world_.y_max)) / 2;
  body_ += "<text class=\"axis-label\" x=\"0\" y=\"0\" font-size=\"12\" text-anchor=\"middle\" "
           "font-family=\"sans-serif\" transform=\"translate(" +
           format_number(left - 42) + ',' + format_number(ymid) + ") rotate(-90)\">" +
           xml_escape(y_label) + "</text>\n";
  end_group();
}

void SvgCanvas::legend(const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  begin_group("legend");
  std::size_t longest = 0;
  for (const auto& e : entries) longest = std::max(longest, e.label.size());
  const double row = 16.0, box_w = 30.0 + 6.5 * static_cast<double>(longest);
  const double x0 = px(world_.x_max) - box_w - 6, y0 = py(world_.y_max) + 6;
  body_ += "<rect class=\"legend-frame\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#888\" "
           "stroke-width=\"0.5\" x=\"" +
           format_number(x0) + "\" y=\"" + format_number(y0) + "\" width=\"" + format_number(box_w) +
           "\" height=\"" + format_number(row * static_cast<double>(entries.size()) + 6) + "\"/>\n";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const double cy = y0 + 3 + row * (static_cast<double>(i) + 0.5);
    SvgStyle s = e.style;
    s.css_class = "legend-swatch";
    if (e.as_line) {
      open_shape("line", s);
      body_ += " x1=\"" + format_number(x0 + 5) + "\" y1=\"" + format_number(cy) + "\" x2=\"" +
               format_number(x0 + 19) + "\" y2=\"" + format_number(cy) + "\"/>\n";
    } else {
      open_shape("rect", s);
      body_ += " x=\"" + format_number(x0 + 6) + "\" y=\"" + format_number(cy - 5) +
               "\" width=\"12\" height=\"10\"/>\n";
    }
    text_px(x0 + 24, cy + 4, e.label, 11, "start", "legend-label");
  }
  end_group();
}

void SvgCanvas::title(std::string_view s) {
  text_px((px(world_.x_min) + px(world_.x_max)) / 2, top_ / 2 + 6, s, 14, "middle", "title");
}

void SvgCanvas::begin_group(std::string_view css_class) {
  body_ += "<g class=\"" + xml_escape(css_class) + "\">\n";
  ++open_groups_;
}

void SvgCanvas::end_group() {
  if (open_groups_ == 0) throw SettingError("SvgCanvas::end_group without begin_group");
  body_ += "</g>\n";
  --open_groups_;
}

std::string SvgCanvas::svg_element(bool with_namespace) const {
  std::string s = std::string("<svg") +
                  (with_namespace ? " xmlns=\"http://www.w3.org/2000/svg\"" : "") +
                  " version=\"1.1\" width=\"" +
                  format_number(width_) + "\" height=\"" + format_number(height_) +
                  "\" viewBox=\"0 0 " + format_number(width_) + ' ' + format_number(height_) + "\">\n";
  s += "<rect class=\"background\" fill=\"white\" x=\"0\" y=\"0\" width=\"" + format_number(width_) +
       "\" height=\"" + format_number(height_) + "\"/>\n";
  s += body_;
  for (int i = 0; i < open_groups_; ++i) s += "</g>\n";  // close what the caller left open
  s += "</svg>\n";
  return s;
}

std::string SvgCanvas::document() const {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + svg_element();
}

}  // namespace tubewatch
