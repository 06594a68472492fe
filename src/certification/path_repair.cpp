// Certified repair (path_repair.hpp: the method; the proof is certify_flight's).
#include "tubewatch/certification/path_repair.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tubewatch/geometry/collision_checker.hpp"
#include "tubewatch/planning/path_postprocess.hpp"
#include "tubewatch/scene/scene_checker.hpp"

namespace tubewatch {
namespace {

Vec3 centre_of(const PositionBox& b) { return {b[0].mid(), b[1].mid(), b[2].mid()}; }

Vec3 nearest_in(const AlignedBox& box, Vec3 p) {
  return {std::clamp(p.x, box.min.x, box.max.x), std::clamp(p.y, box.min.y, box.max.y),
          std::clamp(p.z, box.min.z, box.max.z)};
}

// The component of v across the unit direction u (v with its part along u removed).
Vec3 across(Vec3 v, Vec3 u) { return v - dot(v, u) * u; }

bool all_free(const CollisionChecker& free, const std::vector<Vec3>& path) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (!free.is_free(path[i], path[i + 1])) return false;
  }
  return true;
}

// Better: certified (then shorter), else failing later.
bool better(const FlightCertificate& a, double len_a, const FlightCertificate& b, double len_b) {
  if (a.certified != b.certified) return a.certified;
  if (a.certified) return len_a < len_b;
  return a.failed_t > b.failed_t;
}

}  // namespace

RepairResult repair_and_certify(const Scene& scene, const UncertainModel& model, const PiSettings& pi,
                                const std::vector<Vec3>& path, const CertificateSettings& settings,
                                const RepairSettings& repair) {
  // The search needs the failing box: every box kept while searching (the
  // verdicts do not depend on it), the caller's choice applied at the end.
  CertificateSettings search = settings;
  search.keep_boxes = true;
  RepairResult out;
  out.path = path;
  out.certificate = certify_flight(scene, model, pi, out.path, search);
  ++out.certifications;
  const CollisionChecker free = make_collision_checker(scene);

  while (out.edits < repair.max_edits && !out.certificate.certified && out.certificate.failed_obstacle &&
         !out.certificate.steps.empty()) {
    const FlightCertificate& cur = out.certificate;
    const std::size_t k = std::clamp<std::size_t>(cur.failed_waypoint, 1, out.path.size() - 1);
    const Vec3 a = out.path[k - 1], b = out.path[k];
    const Vec3 seg = b - a;
    const double len = norm(seg);
    const Vec3 u = len > 0.0 ? seg / len : Vec3{1, 0, 0};
    const Vec3 c = centre_of(cur.steps.back().over);
    const AlignedBox obstacle = scene.obstacles.at(*cur.failed_obstacle).box;
    Vec3 away = across(c - nearest_in(obstacle, c), u);
    if (!(norm(away) > 1e-9)) {
      // The centre is inside the obstacle (or level with it along the segment):
      // away from the obstacle's centre, across the segment.
      away = across(c - 0.5 * (obstacle.min + obstacle.max), u);
    }
    if (!(norm(away) > 1e-9)) away = across(Vec3{0, 0, 1}, u);  // straight at it: over
    if (!(norm(away) > 1e-9)) away = across(Vec3{0, 1, 0}, u);
    away = away / norm(away);
    // c's projection on the segment, kept strictly inside it.
    const double s = len > 0.0 ? std::clamp(dot(c - a, u), 0.05 * len, 0.95 * len) : 0.0;
    const Vec3 on_segment = a + s * u;

    std::vector<std::vector<Vec3>> candidates;
    for (const double off : repair.offsets_m) {
      const Vec3 push = off * away;
      std::vector<Vec3> inserted = out.path;
      inserted.insert(inserted.begin() + static_cast<std::ptrdiff_t>(k), on_segment + push);
      candidates.push_back(std::move(inserted));
      if (k + 1 < out.path.size()) {
        std::vector<Vec3> moved = out.path;
        moved[k] = moved[k] + push;
        candidates.push_back(std::move(moved));
      }
      if (k >= 2) {
        std::vector<Vec3> moved = out.path;
        moved[k - 1] = moved[k - 1] + push;
        candidates.push_back(std::move(moved));
      }
    }
    bool found = false;
    std::vector<Vec3> best_path;
    FlightCertificate best;
    double best_len = std::numeric_limits<double>::infinity();
    for (std::vector<Vec3>& p : candidates) {
      if (!all_free(free, p)) continue;
      FlightCertificate cand = certify_flight(scene, model, pi, p, search);
      ++out.certifications;
      const double l = path_length(p);
      if (!found || better(cand, l, best, best_len)) {
        found = true;
        best = std::move(cand);
        best_path = std::move(p);
        best_len = l;
      }
    }
    if (!found || !better(best, best_len, cur, path_length(out.path))) break;  // a local minimum
    out.path = std::move(best_path);
    out.certificate = std::move(best);
    ++out.edits;
  }
  if (!settings.keep_boxes) out.certificate.steps.clear();
  return out;
}

}  // namespace tubewatch
