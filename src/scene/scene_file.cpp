// Scene files (YAML) -> Scene, with errors that name file, line and field.
#include "tubewatch/scene/scene_file.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "tubewatch/core/error.hpp"
#include "tubewatch/core/yaml_reader.hpp"
#include "tubewatch/core/atomic_file.hpp"

namespace tubewatch {
namespace {

class Reader : public YamlReader {
 public:
  using YamlReader::YamlReader;

  void require_map(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) fail(n, field, "expected a mapping");
  }

  Vec3 vec3(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, field, "expected a list of 3 numbers [x, y, z]");
    return {metres(n[0], field + "[0]"), metres(n[1], field + "[1]"), metres(n[2], field + "[2]")};
  }

  // A position, size or margin within the physical range (issue 13, item 4): 10 km
  // (an arena of 1e300 m was planned in as if it were a room; the logs' rule too).
  double metres(const YAML::Node& n, const std::string& field) const {
    const double v = number(n, field);
    if (!(std::fabs(v) <= kMaxMetres)) fail(n, field, "beyond the physical range of +-10 km");
    return v;
  }
  static constexpr double kMaxMetres = 1e4;

  AlignedBox box_min_max(const YAML::Node& map, const std::string& prefix) const {
    const Vec3 lo = vec3(get(map, "min", prefix + "min"), prefix + "min");
    const Vec3 hi = vec3(get(map, "max", prefix + "max"), prefix + "max");
    for (int i = 0; i < 3; ++i) {
      if (lo[i] > hi[i]) {
        fail(map["max"], prefix + "max", "min > max on axis " + std::string(1, "xyz"[i]) + " (" +
                                             std::to_string(lo[i]) + " > " + std::to_string(hi[i]) + ")");
      }
    }
    return {lo, hi};
  }

  Obstacle obstacle(const YAML::Node& n, std::size_t index) const {
    const std::string prefix = "obstacles[" + std::to_string(index) + "].";
    require_map(n, "obstacles[" + std::to_string(index) + "]");
    check_keys(n, prefix, {"name", "min", "max", "origin", "size", "velocity"});
    Obstacle o;
    const YAML::Node name = get(n, "name", prefix + "name");
    if (!name.IsScalar() || name.Scalar().empty()) fail(name, prefix + "name", "expected a non-empty name");
    o.name = name.Scalar();
    const bool has_mm = n["min"] || n["max"];
    const bool has_os = n["origin"] || n["size"];
    if (has_mm && has_os) fail(n, prefix + "min", "give either min/max or origin/size, not both");
    if (!has_mm && !has_os) fail(n, prefix + "min", "missing key 'min' (or 'origin'): the box is not given");
    if (has_mm) {
      o.box = box_min_max(n, prefix);
    } else {
      const Vec3 origin = vec3(get(n, "origin", prefix + "origin"), prefix + "origin");
      const YAML::Node sn = get(n, "size", prefix + "size");
      const Vec3 size = vec3(sn, prefix + "size");
      for (int i = 0; i < 3; ++i) {
        if (size[i] < 0) fail(sn, prefix + "size", "negative size on axis " + std::string(1, "xyz"[i]));
      }
      // The paper's x,y,z,dx,dy,dz form; origin + size is rounded to nearest,
      // which is fine for a geometric input (it is the input, not a bound).
      o.box = {origin, origin + size};
    }
    if (const YAML::Node v = n["velocity"]) {
      const std::string f = prefix + "velocity";
      if (!v.IsSequence() || v.size() != 3) fail(v, f, "expected [[vx_lo, vx_hi], [vy_lo, vy_hi], [vz_lo, vz_hi]]");
      std::array<std::array<double, 2>, 3> vel{};
      for (std::size_t i = 0; i < 3; ++i) {
        const std::string fi = f + "[" + std::to_string(i) + "]";
        if (!v[i].IsSequence() || v[i].size() != 2) fail(v[i], fi, "expected [lo, hi]");
        vel[i][0] = number(v[i][0], fi + "[0]");
        vel[i][1] = number(v[i][1], fi + "[1]");
        if (!(std::fabs(vel[i][0]) <= 100.0 && std::fabs(vel[i][1]) <= 100.0)) {
          fail(v[i], fi, "beyond the physical range of +-100 m/s");
        }
        if (vel[i][0] > vel[i][1]) fail(v[i], fi, "lo > hi");
      }
      o.velocity = vel;
    }
    return o;
  }

  Scene scene(const YAML::Node& root) const {
    if (!root || root.IsNull()) throw InputError({source(), 1, "arena"}, "empty scene file");
    require_map(root, "(top level)");
    check_keys(root, "", {"arena", "arena_margin", "obstacles", "inflation", "start", "goal"});
    Scene s;
    s.source = source();
    const YAML::Node arena = get(root, "arena", "arena");
    require_map(arena, "arena");
    check_keys(arena, "arena.", {"min", "max"});
    s.arena = box_min_max(arena, "arena.");
    if (const YAML::Node obs = root["obstacles"]) {
      if (!obs.IsNull()) {
        if (!obs.IsSequence()) fail(obs, "obstacles", "expected a list of obstacles");
        std::set<std::string> names;
        for (std::size_t i = 0; i < obs.size(); ++i) {
          Obstacle o = obstacle(obs[i], i);
          if (!names.insert(o.name).second) {
            fail(obs[i]["name"], "obstacles[" + std::to_string(i) + "].name", "duplicate obstacle name '" + o.name + "'");
          }
          s.obstacles.push_back(std::move(o));
        }
      }
    }
    if (const YAML::Node inf = root["inflation"]) {
      s.inflation = metres(inf, "inflation");
      if (s.inflation < 0) fail(inf, "inflation", "negative inflation");
    }
    // The planning arena: the arena shrunk by the margin (default: the inflation),
    // so that the drone's centre keeps it from every face as from every obstacle.
    const YAML::Node margin = root["arena_margin"];
    if (margin) {
      s.arena_margin = metres(margin, "arena_margin");
      if (*s.arena_margin < 0) fail(margin, "arena_margin", "negative arena margin");
    }
    const AlignedBox shrunk = s.planning_arena();
    for (int i = 0; i < 3; ++i) {
      if (shrunk.min[i] > shrunk.max[i]) {
        const std::string why = "the arena vanishes on axis " + std::string(1, "xyz"[i]) + " once shrunk by " +
                                std::to_string(s.effective_arena_margin()) + " m on every side";
        if (margin) fail(margin, "arena_margin", why);
        fail(arena, "arena", why + " (the inflation; set arena_margin to override)");
      }
    }
    const YAML::Node start = get(root, "start", "start");
    const YAML::Node goal = get(root, "goal", "goal");
    s.start = vec3(start, "start");
    s.goal = vec3(goal, "goal");
    check_point(s, s.start, start, "start");
    check_point(s, s.goal, goal, "goal");
    return s;
  }

  void check_point(const Scene& s, Vec3 p, const YAML::Node& at, const std::string& field) const {
    if (!s.arena.contains(p)) fail(at, field, "outside the arena");
    if (!s.planning_arena().contains(p)) {
      fail(at, field, "closer than the arena margin " + std::to_string(s.effective_arena_margin()) +
                          " m to an arena face (the drone's centre must keep it; arena_margin, default the inflation)");
    }
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
      if (s.inflated(i).contains(p)) {
        fail(at, field, "inside obstacle '" + s.obstacles[i].name + "' inflated by " + std::to_string(s.inflation) + " m");
      }
    }
  }

 private:
};

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  return std::string(buf, r.ptr);
}

std::string vec(Vec3 v) {
  // Built by append: GCC 12 gives a false -Wrestrict on long operator+ chains.
  std::string s = "[";
  s.append(num(v.x)).append(", ").append(num(v.y)).append(", ").append(num(v.z)).append("]");
  return s;
}

}  // namespace

Scene parse_scene(std::string_view yaml, std::string source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::ParserException& e) {
    throw InputError({source_name, e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line) + 1 : 0, "(syntax)"}, e.msg);
  }
  Reader r(source_name);
  try {
    return r.scene(root);
  } catch (const YAML::Exception& e) {  // e.g. a non-scalar key
    throw InputError({source_name, e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line) + 1 : 0, "(structure)"}, e.msg);
  }
}

Scene load_scene(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string(), 0, ""}, "cannot open scene file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path.string());
}

std::string to_yaml(const Scene& s) {
  std::string out;
  out += "arena: {min: " + vec(s.arena.min) + ", max: " + vec(s.arena.max) + "}\n";
  if (s.obstacles.empty()) {
    out += "obstacles: []\n";
  } else {
    out += "obstacles:\n";
    for (const Obstacle& o : s.obstacles) {
      // Names are written quoted (YAML double-quoted style) so any text round-trips.
      std::string name = "\"";
      for (char c : o.name) {
        if (c == '"' || c == '\\') name += '\\';
        name += c;
      }
      name += "\"";
      out += "  - {name: " + name + ", min: " + vec(o.box.min) + ", max: " + vec(o.box.max);
      if (o.velocity) {
        const auto& v = *o.velocity;
        out += ", velocity: [";
        for (int i = 0; i < 3; ++i) {
          out += std::string(i ? ", " : "") + "[" + num(v[i][0]) + ", " + num(v[i][1]) + "]";
        }
        out += "]";
      }
      out += "}\n";
    }
  }
  out += "inflation: " + num(s.inflation) + "\n";
  if (s.arena_margin) out += "arena_margin: " + num(*s.arena_margin) + "\n";
  out += "start: " + vec(s.start) + "\n";
  out += "goal: " + vec(s.goal) + "\n";
  return out;
}

void save_scene(const Scene& scene, const std::filesystem::path& path) {
  write_file_atomically(path, to_yaml(scene));
}

void validate_scene(const Scene& scene) {
  // Round trip through the reader: one set of rules for files and code.
  (void)parse_scene(to_yaml(scene), scene.source.empty() ? std::string("(scene)") : scene.source);
}

}  // namespace tubewatch
