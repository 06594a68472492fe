#include "tubewatch/report/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <system_error>

#include "tubewatch/core/error.hpp"
#include "tubewatch/report/score_table.hpp"
#include "tubewatch/report/svg_canvas.hpp"
#include "tubewatch/report/xml_escape.hpp"
#include "tubewatch/version.hpp"
#include "tubewatch/core/atomic_file.hpp"

namespace tubewatch {
namespace {

// One figure of the report: its file stem, caption, data and view (a flight
// figure), or a clearance plot.
struct FigureSpec {
  std::string stem;
  std::string caption;
  FlightFigureData data;
  PlaneView view = PlaneView::kTopXY;
  std::optional<ClearanceFigureData> clearance;

  std::string svg(const FigureOptions& o, bool inline_svg) const {
    return clearance ? clearance_figure_svg(*clearance, o, inline_svg) : flight_figure_svg(data, view, o, inline_svg);
  }
};

std::string horizon_text(double h) { return format_number(h, 3) + " s"; }

// The figures in report order. Shared by the HTML page and the .svg files so the
// two always show the same thing.
std::vector<FigureSpec> figure_specs(const ReportInput& in) {
  std::vector<FigureSpec> out;
  FlightFigureData base;
  base.scene = in.scene;
  base.path = in.path;
  base.trajectory = in.trajectory;
  for (const PlaneView v : {PlaneView::kTopXY, PlaneView::kSideXZ}) {
    FlightFigureData d = base;
    d.title = std::string("Flight, ") + (v == PlaneView::kTopXY ? "top view (x-y)" : "side view (x-z)");
    out.push_back({std::string("flight-") + view_name(v),
                   "Planned path (blue), measured trajectory (red), obstacles raw and inflated.",
                   std::move(d), v, std::nullopt});
  }
  for (const ReportTubeSet& t : in.tube_sets) {
    for (const PlaneView v : {PlaneView::kTopXY, PlaneView::kSideXZ}) {
      FlightFigureData d = base;
      d.tubes = t.boxes;
      d.title = t.mode + ", horizon " + horizon_text(t.horizon_s) + ", " +
                (v == PlaneView::kTopXY ? "top view" : "side view");
      out.push_back({"tube-" + slug(t.mode) + '-' + slug(format_number(t.horizon_s, 3)) + "s-" +
                         view_name(v),
                     std::to_string(t.boxes.size()) + " tube boxes (" + t.mode + ", horizon " +
                         horizon_text(t.horizon_s) + "), measured trajectory in red.",
                     std::move(d), v, std::nullopt});
    }
  }
  // A clearance plot per mode: every tube of every horizon (the viewer's sets).
  std::vector<std::string> modes;
  for (const ViewerTubeSet& s : in.viewer.sets) {
    if (std::find(modes.begin(), modes.end(), s.mode) == modes.end()) modes.push_back(s.mode);
  }
  for (const std::string& mode : modes) {
    ClearanceFigureData cd;
    cd.title = "Clearance of the tubes, " + mode;
    cd.t_end = in.viewer.t.empty() ? 0.0 : in.viewer.t.back();
    for (const ViewerTubeSet& s : in.viewer.sets) {
      if (s.mode != mode) continue;
      ClearanceSeries cs;
      cs.label = horizon_text(s.horizon_s);
      for (const ViewerTube& t : s.tubes) {
        cs.points.push_back({t.t_start, t.clearance_m});
        if (t.alarm) cs.alarms.push_back(t.t_start);
        if (t.model_failure) cs.failures.push_back(t.t_start);
      }
      cd.series.push_back(std::move(cs));
    }
    FigureSpec f;
    f.stem = "clearance-" + slug(mode);
    f.caption = "Least distance of each tube (" + mode +
                ") to an inflated obstacle, against its start time; 0 where the monitor flags a possible collision.";
    f.clearance = std::move(cd);
    out.push_back(std::move(f));
  }
  for (const ReportTree& tr : in.trees) {
    for (const PlaneView v : {PlaneView::kTopXY, PlaneView::kSideXZ}) {
      FlightFigureData d;
      d.scene = in.scene;
      d.tree = tr.edges;
      d.path = tr.path;
      d.title = tr.name + " tree, " + (v == PlaneView::kTopXY ? "top view" : "side view");
      out.push_back({"tree-" + slug(tr.name == "RRT*" ? std::string("rrtstar") : tr.name) + '-' +
                         view_name(v),
                     tr.name + ": " + std::to_string(tr.edges.size()) + " edges and the path found.",
                     std::move(d), v, std::nullopt});
    }
  }
  return out;
}

const char* kCss = R"(body{font-family:sans-serif;margin:2em;color:#222;max-width:1400px}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0}th,td{border:1px solid #bbb;padding:.25em .6em;text-align:right}
th{background:#eee}td.text,th.text{text-align:left}td.yes{color:#b00000;font-weight:bold}td.no{color:#006000}
td.paper{color:#666;font-style:italic}pre{background:#f4f4f4;padding:.8em;overflow-x:auto}
.figures{display:flex;flex-wrap:wrap;gap:1em}figure{margin:0}figcaption{font-size:.85em;color:#555;max-width:700px}
footer{margin-top:2em;font-size:.8em;color:#777}
.tw-viewer{max-width:1100px}.tw-view{width:100%;border:1px solid #ccc}.tw-bar{margin:.4em 0}
.tw-bar>*{margin-right:.6em}.tw-layers{font-size:.85em}.tw-info{font-size:.9em;margin:.3em 0}
.tw-timeline{width:100%;border:1px solid #ccc;cursor:pointer}.note{font-size:.85em;color:#555})";

std::string td(const std::string& text, const char* cls = nullptr) {
  std::string s = "<td";
  if (cls != nullptr) s += std::string(" class=\"") + cls + '"';
  return s + '>' + xml_escape(text) + "</td>";
}
// A score cell: "-" when undefined (no comparison), "unbounded" for a width
// without a finite bound; never "nan" or "inf" in the report.
std::string score_cell(double v, int decimals) {
  if (const char* missing = missing_score_text(v)) return missing;
  return format_number(v, decimals);
}
std::string fraction(double v) { return score_cell(v, 3); }

std::string score_table(const ReportInput& in) {
  bool paper = false;
  for (const auto& r : in.scores) {
    paper = paper || r.paper_c_cap || r.paper_c_sub || r.paper_collision;
  }
  std::string s = "<table class=\"scores\">\n<tr><th>horizon</th><th class=\"text\">mode</th>"
                  "<th>tubes</th><th>comparisons</th><th>c_cap</th><th>c_sub</th>"
                  "<th>collision?</th><th>first possible collision (s)</th><th class=\"text\">obstacle</th>"
                  "<th>mean width (m)</th><th>max width (m)</th>";
  if (paper) s += "<th>paper c_cap</th><th>paper c_sub</th><th>paper collision?</th>";
  s += "</tr>\n";
  for (const auto& r : in.scores) {
    s += "<tr class=\"score-row\">" + td(horizon_text(r.horizon_s)) + td(r.mode, "text") +
         td(std::to_string(r.tubes)) + td(std::to_string(r.comparisons)) + td(fraction(r.c_cap)) +
         td(fraction(r.c_sub)) + td(r.collision ? "Yes" : "No", r.collision ? "yes" : "no") +
         td(r.first_collision_t ? score_cell(*r.first_collision_t, 3) : "-") +
         td(r.collision_obstacle.empty() ? "-" : r.collision_obstacle, "text") +
         td(score_cell(r.mean_width_m, 4)) + td(score_cell(r.max_width_m, 4));
    if (paper) {
      s += td(r.paper_c_cap ? fraction(*r.paper_c_cap) : "-", "paper") +
           td(r.paper_c_sub ? fraction(*r.paper_c_sub) : "-", "paper") +
           td(r.paper_collision ? (*r.paper_collision ? "Yes" : "No") : "-", "paper");
    }
    s += "</tr>\n";
  }
  s += "</table>\n";
  if (in.scores.empty()) s = "<p>No scores in this run.</p>\n";
  return s;
}

std::string kv_table(const std::vector<std::pair<std::string, std::string>>& rows,
                     const char* cls) {
  if (rows.empty()) return "<p>None given.</p>\n";
  std::string s = std::string("<table class=\"") + cls + "\">\n";
  for (const auto& [k, v] : rows) {
    s += "<tr><th class=\"text\">" + xml_escape(k) + "</th>" + td(v, "text") + "</tr>\n";
  }
  return s + "</table>\n";
}


}  // namespace

std::string render_report_html(const ReportInput& in) {
  const std::vector<FigureSpec> figs = figure_specs(in);
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>" +
       xml_escape(in.title) + "</title>\n<style>\n" + kCss + "\n</style>\n</head>\n<body>\n";
  h += "<h1>" + xml_escape(in.title) + "</h1>\n";
  h += "<section id=\"scores\">\n<h2>Scores per horizon and mode</h2>\n";
  h += "<p>c_cap: fraction of comparisons where the measurement box meets the tube box; "
       "c_sub: fraction where it lies inside (paper, eq. 7). Width: largest side of a "
       "compared tube box.</p>\n";
  h += score_table(in) + "</section>\n";
  h += viewer_section_html(in, in.viewer);
  h += "<section id=\"model\">\n<h2>Model</h2>\n" + kv_table(in.model, "model");
  if (!in.model_text.empty()) h += "<pre class=\"model-text\">" + xml_escape(in.model_text) + "</pre>\n";
  h += "</section>\n";
  h += "<section id=\"settings\">\n<h2>Settings</h2>\n" + kv_table(in.settings, "settings") +
       "</section>\n";
  h += "<section id=\"figures\">\n<h2>Figures</h2>\n<div class=\"figures\">\n";
  for (const FigureSpec& f : figs) {
    h += "<figure id=\"fig-" + xml_escape(f.stem) + "\">\n" +
         f.svg(in.figure_options, true) + "<figcaption>" +
         xml_escape(f.caption) + " (" + xml_escape(f.stem) + ".svg)</figcaption>\n</figure>\n";
  }
  h += "</div>\n</section>\n";
  h += std::string("<footer>Written by tubewatch ") + xml_escape(kVersion) + ".</footer>\n";
  h += "</body>\n</html>\n";
  return h;
}

ReportFiles write_report(const std::filesystem::path& dir, const ReportInput& in) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw SettingError("report: cannot create the directory " + dir.string() +
                       (ec ? ": " + ec.message() : std::string()));
  }
  // Render everything first: a failure then writes nothing.
  const std::string html = render_report_html(in);
  std::vector<std::pair<std::filesystem::path, std::string>> svgs;
  for (const FigureSpec& f : figure_specs(in)) {
    svgs.emplace_back(dir / (f.stem + ".svg"), f.svg(in.figure_options, false));
  }
  ReportFiles out;
  for (const auto& [p, text] : svgs) {
    write_file_atomically(p, text);
    out.svgs.push_back(p);
  }
  out.html = dir / "report.html";
  write_file_atomically(out.html, html);
  return out;
}

}  // namespace tubewatch
