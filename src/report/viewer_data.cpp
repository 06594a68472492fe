// The 3-D viewer's data and page section (viewer_data.hpp).
#include "tubewatch/report/viewer_data.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

#include "tubewatch/report/html_report.hpp"
#include "tubewatch/report/viewer_assets.hpp"

namespace tubewatch {
namespace {

// The viewer reads the arrays as the browser's typed arrays, which use the
// machine's byte order; every machine this builds for is little-endian, and the
// page says so (web/viewer.js assumes it).
static_assert(std::endian::native == std::endian::little, "the viewer's arrays are little-endian");

// Base64 (RFC 4648, with padding). Twenty lines: no library for it is worth a
// dependency here.
std::string base64(const unsigned char* p, std::size_t n) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const std::uint32_t v = (std::uint32_t{p[i]} << 16) | (std::uint32_t{p[i + 1]} << 8) | p[i + 2];
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (i < n) {
    const std::uint32_t v = (std::uint32_t{p[i]} << 16) | (i + 1 < n ? std::uint32_t{p[i + 1]} << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

template <class T>
std::string base64_of(const std::vector<T>& v) {
  return base64(reinterpret_cast<const unsigned char*>(v.data()), v.size() * sizeof(T));
}

int verdict_rank(BoxVerdict v) noexcept {
  switch (v) {
    case BoxVerdict::kCollision: return 2;
    case BoxVerdict::kLeavesArena: return 1;
    case BoxVerdict::kFree: return 0;
  }
  return 2;
}

std::uint8_t verdict_code(BoxVerdict v) noexcept {
  switch (v) {
    case BoxVerdict::kFree: return 0;
    case BoxVerdict::kCollision: return 1;
    case BoxVerdict::kLeavesArena: return 2;
  }
  return 1;
}

nlohmann::json vec(const Vec3& p) { return nlohmann::json::array({p.x, p.y, p.z}); }

// JSON inside <script>: '<' as \u003c, so no "</script" or "<!--" can appear.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (const char c : json) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

float float_down(double x) noexcept {
  if (std::isnan(x)) return std::numeric_limits<float>::quiet_NaN();
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

float float_up(double x) noexcept {
  if (std::isnan(x)) return std::numeric_limits<float>::quiet_NaN();
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

ViewerTube merged_tube(const ViewerTube& tube, std::size_t max_boxes) {
  const std::size_t n = tube.boxes.size();
  if (max_boxes == 0 || n <= max_boxes) return tube;
  ViewerTube out = tube;
  out.boxes.clear();
  out.box_t_end.clear();
  out.verdicts.clear();
  // Runs of ceil(n / max_boxes) consecutive boxes, each replaced by its hull.
  const std::size_t run = (n + max_boxes - 1) / max_boxes;
  for (std::size_t a = 0; a < n; a += run) {
    const std::size_t b = std::min(n, a + run);
    AlignedBox h = tube.boxes[a];
    BoxVerdict v = tube.verdicts[a];
    for (std::size_t k = a + 1; k < b; ++k) {
      for (int i = 0; i < 3; ++i) {
        h.min[i] = std::min(h.min[i], tube.boxes[k].min[i]);
        h.max[i] = std::max(h.max[i], tube.boxes[k].max[i]);
      }
      if (verdict_rank(tube.verdicts[k]) > verdict_rank(v)) v = tube.verdicts[k];
    }
    out.boxes.push_back(h);
    out.box_t_end.push_back(tube.box_t_end[b - 1]);
    out.verdicts.push_back(v);
  }
  return out;
}

std::string viewer_json(const ReportInput& in, const ViewerData& data) {
  nlohmann::json j;
  j["version"] = 1;
  j["title"] = in.title;
  j["arena"] = nlohmann::json::array({vec(in.scene.arena.min), vec(in.scene.arena.max)});
  j["inflation"] = in.scene.inflation;
  nlohmann::json obstacles = nlohmann::json::array();
  for (const Obstacle& o : in.scene.obstacles) {
    obstacles.push_back({{"name", o.name}, {"lo", vec(o.box.min)}, {"hi", vec(o.box.max)}});
  }
  j["obstacles"] = obstacles;
  nlohmann::json path = nlohmann::json::array();
  for (const Vec3& p : in.path) path.push_back(vec(p));
  j["path"] = path;
  nlohmann::json trees = nlohmann::json::array();
  for (const ReportTree& t : in.trees) {
    std::vector<float> e;
    e.reserve(t.edges.size() * 6);
    for (const TreeEdge& ed : t.edges) {
      for (const Vec3& p : {ed.from, ed.to}) {
        e.push_back(static_cast<float>(p.x));
        e.push_back(static_cast<float>(p.y));
        e.push_back(static_cast<float>(p.z));
      }
    }
    trees.push_back({{"name", t.name}, {"edges", base64_of(e)}});
  }
  j["trees"] = trees;
  std::vector<float> ft, fp;
  for (std::size_t k = 0; k < in.trajectory.size(); ++k) {
    ft.push_back(static_cast<float>(k < data.t.size() ? data.t[k] : 0.0));
    fp.push_back(static_cast<float>(in.trajectory[k].x));
    fp.push_back(static_cast<float>(in.trajectory[k].y));
    fp.push_back(static_cast<float>(in.trajectory[k].z));
  }
  j["flight"] = {{"t", base64_of(ft)}, {"p", base64_of(fp)}};
  // Boxes as millimetres from `origin` in Uint16 (12 bytes a box, not 24), which
  // spans 65.5 m from 30 m before the arena's lower corner: lower bounds floored,
  // upper bounds ceiled, and one more millimetre outward each (the quotient's own
  // rounding is far below it), so a drawn box contains its hull; beyond the span
  // the box is cut to it, as the figures cut theirs to their window.
  const std::array<double, 3> origin{in.scene.arena.min.x - 30.0, in.scene.arena.min.y - 30.0,
                                     in.scene.arena.min.z - 30.0};
  auto quantize = [](double x, double o, bool up) -> std::uint16_t {
    if (std::isnan(x)) return up ? 65535 : 0;
    const double q = (x - o) * 1000.0;
    const double r = up ? std::ceil(q) + 1.0 : std::floor(q) - 1.0;
    return static_cast<std::uint16_t>(std::clamp(r, 0.0, 65535.0));
  };
  j["box_origin"] = nlohmann::json::array({origin[0], origin[1], origin[2]});
  j["box_unit"] = 0.001;
  nlohmann::json sets = nlohmann::json::array();
  for (const ViewerTubeSet& s : data.sets) {
    std::vector<float> start, bt, clearance;
    std::vector<std::uint16_t> boxes;
    std::vector<std::uint32_t> offset{0};
    std::vector<std::uint8_t> verdict, status;
    for (const ViewerTube& raw : s.tubes) {
      const ViewerTube t = merged_tube(raw, data.max_boxes_per_tube);
      start.push_back(static_cast<float>(t.t_start));
      for (std::size_t k = 0; k < t.boxes.size(); ++k) {
        const AlignedBox& b = t.boxes[k];
        for (int i = 0; i < 3; ++i) boxes.push_back(quantize(b.min[i], origin[i], false));
        for (int i = 0; i < 3; ++i) boxes.push_back(quantize(b.max[i], origin[i], true));
        bt.push_back(static_cast<float>(t.box_t_end[k]));
        verdict.push_back(verdict_code(t.verdicts[k]));
      }
      offset.push_back(static_cast<std::uint32_t>(bt.size()));
      clearance.push_back(float_down(t.clearance_m));
      status.push_back(static_cast<std::uint8_t>((t.alarm ? 1 : 0) | (t.model_failure ? 2 : 0)));
    }
    sets.push_back({{"horizon", s.horizon_s},
                    {"mode", s.mode},
                    {"start", base64_of(start)},
                    {"offset", base64_of(offset)},
                    {"boxes", base64_of(boxes)},
                    {"bt", base64_of(bt)},
                    {"verdict", base64_of(verdict)},
                    {"clearance", base64_of(clearance)},
                    {"status", base64_of(status)}});
  }
  j["sets"] = sets;
  nlohmann::json plans = nlohmann::json::array();
  for (const std::vector<Vec3>& p : data.plans) {
    nlohmann::json pj = nlohmann::json::array();
    for (const Vec3& v : p) pj.push_back(vec(v));
    plans.push_back(pj);
  }
  j["plans"] = plans;
  nlohmann::json events = nlohmann::json::array();
  for (const ViewerEvent& e : data.events) events.push_back({{"t", e.t}, {"kind", e.kind}, {"detail", e.detail}});
  j["events"] = events;
  return script_safe(j.dump());
}

std::string viewer_section_html(const ReportInput& in, const ViewerData& data) {
  if (!viewer_bundled()) return {};
  std::string h;
  h += "<section id=\"viewer\">\n<h2>3-D viewer</h2>\n";
  h += "<p class=\"note\">Drag to orbit, right-drag or shift-drag to pan, wheel to zoom. The slider picks the "
       "measurement; the tube drawn is the one the monitor started last before it, box by box over its "
       "horizon (yellow: safe, orange: may collide, violet: may leave the arena; black edges: the flight left "
       "the tube, the model failed). Click the timeline to move. "
       "three.js " + std::string(viewer_three_version()) + " (MIT), bundled.</p>\n";
  h += "<div id=\"tw-viewer-root\" class=\"tw-viewer\"><p>The viewer needs JavaScript and WebGL.</p></div>\n";
  h += "<script type=\"application/json\" id=\"tw-data\">" + viewer_json(in, data) + "</script>\n";
  h += "<script type=\"text/plain\" id=\"tw-three\">";
  h += viewer_three_js();
  h += "</script>\n<script type=\"text/plain\" id=\"tw-app\">";
  h += viewer_app_js();
  h += "</script>\n";
  // Blob URLs make the inline texts importable modules, from file:// too.
  // Errors anywhere in the page are counted on the root (data-errors), for the
  // browser test, before anything else runs.
  h += "<script type=\"module\">\n"
       "const root = document.getElementById('tw-viewer-root');\n"
       "let errors = 0;\n"
       "const count = (what) => { root.dataset.errors = String(++errors); root.dataset.lastError = String(what); };\n"
       "const consoleError = console.error.bind(console);\n"
       "console.error = (...a) => { count(a.join(' ')); consoleError(...a); };\n"
       "window.addEventListener('error', (e) => count(e.message));\n"
       "window.addEventListener('unhandledrejection', (e) => count(e.reason));\n"
       "const url = (id) => URL.createObjectURL(new Blob([document.getElementById(id).textContent], "
       "{type: 'text/javascript'}));\n"
       "try {\n"
       "  const THREE = await import(url('tw-three'));\n"
       "  const app = await import(url('tw-app'));\n"
       "  await app.startViewer(THREE, root, app.decode(document.getElementById('tw-data').textContent));\n"
       "} catch (e) {\n"
       "  root.dataset.error = String(e);\n"
       "  count(e);\n"
       "  root.textContent = 'The 3-D viewer could not start: ' + e;\n"
       "}\n"
       "</script>\n</section>\n";
  return h;
}

}  // namespace tubewatch
