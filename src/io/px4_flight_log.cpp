// A PX4 ULog flight as a FlightLog (px4_flight_log.hpp: the rules).
#include "tubewatch/io/px4_flight_log.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <string_view>
#include <vector>

#include "tubewatch/core/bad_input.hpp"
#include "tubewatch/core/error.hpp"

namespace tubewatch {
namespace {

// A setpoint topic's columns: time, velocity and position, each x, y, z (NED).
struct Setpoints {
  std::string topic;
  std::vector<double> t;
  std::array<std::vector<double>, 3> v, p;
};

// The three components of a vector field: "vx", "vy", "vz" or "velocity[0..2]".
std::optional<std::array<std::string, 3>> vector_fields(const UlogFile& u, const UlogTopic& t,
                                                        const char* scalar_prefix, const char* array_name) {
  const std::array<std::string, 3> scalars{std::string(scalar_prefix) + "x", std::string(scalar_prefix) + "y",
                                           std::string(scalar_prefix) + "z"};
  if (u.has_field(t, scalars[0]) && u.has_field(t, scalars[1]) && u.has_field(t, scalars[2])) return scalars;
  const std::string a(array_name);
  const std::array<std::string, 3> arr{a + "[0]", a + "[1]", a + "[2]"};
  if (u.has_field(t, arr[0]) && u.has_field(t, arr[1]) && u.has_field(t, arr[2])) return arr;
  return std::nullopt;
}

std::optional<Setpoints> setpoints_of(const UlogFile& u, const char* name) {
  const UlogTopic* t = u.topic(name);
  if (t == nullptr || t->rows.empty() || u.formats.count(t->name) == 0) return std::nullopt;
  const auto vel = vector_fields(u, *t, "v", "velocity");
  if (!vel) return std::nullopt;
  Setpoints s;
  s.topic = name;
  s.t = u.series(*t, "timestamp");
  for (std::size_t i = 0; i < 3; ++i) s.v[i] = u.series(*t, (*vel)[i]);
  if (const auto pos = vector_fields(u, *t, "", "position")) {
    for (std::size_t i = 0; i < 3; ++i) s.p[i] = u.series(*t, (*pos)[i]);
  } else {
    for (std::size_t i = 0; i < 3; ++i) s.p[i].assign(s.t.size(), std::numeric_limits<double>::quiet_NaN());
  }
  return s;
}

// NED (north, east, down) to ENU (east, north, up).
Vec3 enu(double n, double e, double d) noexcept { return {e, n, -d}; }

}  // namespace

FlightLog px4_flight_log(const UlogFile& u, Px4Conversion* report) {
  Px4Conversion rep;
  auto fail = [&](const std::string& field, const std::string& message) -> void {
    throw InputError({u.source, 0, field}, message);
  };
  const UlogTopic* lp = u.topic("vehicle_local_position");
  if (lp == nullptr || lp->rows.empty()) fail("vehicle_local_position", "no local position logged: nothing to monitor");
  for (const char* f : {"timestamp", "x", "y", "z"}) {
    if (!u.has_field(*lp, f)) fail("vehicle_local_position", std::string("the topic has no field '") + f + "'");
  }
  const std::vector<double> ts = u.series(*lp, "timestamp");
  const std::array<std::vector<double>, 3> xyz{u.series(*lp, "x"), u.series(*lp, "y"), u.series(*lp, "z")};
  std::vector<double> xy_valid, z_valid;
  if (u.has_field(*lp, "xy_valid")) xy_valid = u.series(*lp, "xy_valid");
  if (u.has_field(*lp, "z_valid")) z_valid = u.series(*lp, "z_valid");
  rep.position_rows = ts.size();

  std::optional<Setpoints> sp = setpoints_of(u, "vehicle_local_position_setpoint");
  if (!sp) sp = setpoints_of(u, "trajectory_setpoint");
  if (!sp) {
    fail("vehicle_local_position_setpoint",
         "no velocity setpoint logged (neither vehicle_local_position_setpoint nor trajectory_setpoint has rows "
         "with vx, vy, vz or velocity[3]): the commands are unknown, so the flight cannot be monitored");
  }
  rep.command_topic = sp->topic;

  std::vector<double> land_t, landed;
  if (const UlogTopic* ld = u.topic("vehicle_land_detected"); ld != nullptr && !ld->rows.empty() && u.has_field(*ld, "landed")) {
    rep.land_detector = true;
    land_t = u.series(*ld, "timestamp");
    landed = u.series(*ld, "landed");
  }
  for (const UlogDropout& d : u.dropouts) {
    ++rep.dropouts;
    rep.dropout_s += d.duration_ms * 1e-3;
  }

  FlightLog log;
  log.format = LogFormat::kTubewatchCsv;
  log.source = u.source;
  // The last setpoint and land rows stamped at or before the measurement (valid
  // once next_sp, next_land > 0); the rows are in time order as logged.
  std::size_t next_sp = 0, next_land = 0, is = 0, il = 0;
  std::array<std::optional<double>, 3> held{};  // each command component's last set value (NED)
  std::optional<Vec3> last_wp;
  int wp_index = 0;
  const double t0 = ts.front();
  double last_t = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const double tk = ts[k];
    while (next_sp < sp->t.size() && sp->t[next_sp] <= tk) {
      is = next_sp++;
      for (std::size_t i = 0; i < 3; ++i) {
        if (std::isfinite(sp->v[i][is])) held[i] = sp->v[i][is];
      }
    }
    while (next_land < land_t.size() && land_t[next_land] <= tk) il = next_land++;
    const bool have_land = next_land > 0;
    const bool finite = std::isfinite(tk) && std::isfinite(xyz[0][k]) && std::isfinite(xyz[1][k]) && std::isfinite(xyz[2][k]);
    const bool valid = (xy_valid.empty() || xy_valid[k] != 0.0) && (z_valid.empty() || z_valid[k] != 0.0);
    if (!finite || !valid) {
      ++rep.invalid;
      continue;
    }
    if (rep.land_detector && (!have_land || landed[il] != 0.0)) {
      ++rep.on_ground;
      continue;
    }
    if (!held[0] || !held[1] || !held[2]) {
      ++rep.before_command;
      continue;
    }
    const double t = (tk - t0) * 1e-6;
    if (!(t > last_t)) {
      ++rep.not_increasing;
      continue;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (!std::isfinite(sp->v[i][is])) ++rep.held_components;
    }
    FlightSample s;
    s.t = t;
    s.position = enu(xyz[0][k], xyz[1][k], xyz[2][k]);
    s.command = enu(*held[0], *held[1], *held[2]);
    const bool wp_set = std::isfinite(sp->p[0][is]) && std::isfinite(sp->p[1][is]) && std::isfinite(sp->p[2][is]);
    const Vec3 wp = wp_set ? enu(sp->p[0][is], sp->p[1][is], sp->p[2][is]) : s.position;
    if (last_wp && (std::fabs(wp.x - last_wp->x) > 1e-3 || std::fabs(wp.y - last_wp->y) > 1e-3 ||
                    std::fabs(wp.z - last_wp->z) > 1e-3)) {
      ++wp_index;
    }
    last_wp = wp;
    s.waypoint = wp;
    s.waypoint_index = wp_index;
    // The same physical ranges as a CSV log (core/bad_input.hpp).
    const auto beyond = [](const Vec3& v, double limit) {
      return !(std::fabs(v.x) <= limit && std::fabs(v.y) <= limit && std::fabs(v.z) <= limit);
    };
    if (beyond(s.position, kMaxAbsPosition)) fail("vehicle_local_position", "a position beyond +/-10 km (1e4 m) at t = " + std::to_string(t) + " s");
    if (beyond(s.waypoint, kMaxAbsPosition)) fail(sp->topic, "a way point beyond +/-10 km (1e4 m) at t = " + std::to_string(t) + " s");
    if (beyond(s.command, kMaxAbsCommand)) fail(sp->topic, "a velocity setpoint beyond +/-100 m/s at t = " + std::to_string(t) + " s");
    if (!(std::fabs(t) <= kMaxAbsTime)) fail("vehicle_local_position", "a time beyond 1e7 s after the first measurement");
    last_t = t;
    log.samples.push_back(s);
  }
  rep.kept = log.samples.size();
  if (log.samples.empty()) {
    fail("vehicle_local_position", "no measurement left: " + std::to_string(rep.invalid) + " invalid, " +
                                       std::to_string(rep.on_ground) + " on the ground, " +
                                       std::to_string(rep.before_command) + " before the first velocity setpoint (" +
                                       rep.command_topic + ")");
  }
  if (report != nullptr) *report = rep;
  return log;
}

FlightLog read_px4_flight_log(const std::filesystem::path& file, Px4Conversion* report) {
  return px4_flight_log(read_ulog(file), report);
}

}  // namespace tubewatch
