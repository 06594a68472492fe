#pragma once
// A PX4 flight (a ULog file, ulog.hpp) as tubewatch's FlightLog:
//  * measurements: vehicle_local_position (instance 0), x, y, z; a row whose
//    position is not finite, or flagged invalid (xy_valid, z_valid), is left out;
//  * commands: the velocity setpoint vx, vy, vz of vehicle_local_position_setpoint
//    (the position controller's output, what the velocity loop tracks), else of
//    trajectory_setpoint (vx, vy, vz or velocity[0..2]), held from each setpoint to
//    the next (the logger writes setpoints when they change). PX4 writes NaN for a
//    component that is "not set": that component keeps its last set value, and the
//    measurements before every component was set once are left out (no command is
//    known there);
//  * way points: the same setpoint's position (x, y, z or position[0..2]) where it
//    is set, else the measured position; wp_index counts the changes of way point;
//  * only the airborne part: a measurement counts when the last vehicle_land_detected
//    row before it says landed = false (without that topic: every row, and the
//    conversion says so);
//  * frames: PX4's local frame is NED (x north, y east, z down); tubewatch's is z up.
//    Positions, commands and way points are turned into ENU, (x, y, z) = (east,
//    north, up) = (y_ned, x_ned, -z_ned), a proper rotation (determinant 1), so
//    obstacles and arenas are written as for any z-up arena;
//  * time: seconds since the first measurement of the file (ULog stamps are
//    microseconds since boot); a measurement stamped at or before the previous one
//    is left out.
// The result passes the same checks as a CSV log (finite values, the physical
// ranges of core/bad_input.hpp, strictly increasing times).
#include <cstddef>
#include <filesystem>
#include <string>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/io/ulog.hpp"

namespace tubewatch {

/// What the conversion did, for the user to check.
struct Px4Conversion {
  std::size_t position_rows = 0;    ///< vehicle_local_position rows in the file
  std::size_t kept = 0;             ///< measurements in the flight log
  std::size_t invalid = 0;          ///< left out: not finite or flagged invalid
  std::size_t on_ground = 0;        ///< left out: landed
  std::size_t before_command = 0;   ///< left out: before every command component was set
  std::size_t not_increasing = 0;   ///< left out: stamped at or before the previous one
  std::size_t held_components = 0;  ///< command components that kept their last value (NaN)
  std::string command_topic;        ///< the setpoint topic the commands come from
  bool land_detector = false;       ///< vehicle_land_detected was logged
  std::size_t dropouts = 0;         ///< the logger's dropouts ('O' messages)
  double dropout_s = 0.0;           ///< their total length
};

/// The flight of a ULog file (the rules of the file comment). Throws InputError
/// naming the file when a needed topic or field is missing or no measurement is
/// left, and for the ULog reader's own errors (byte offsets).
FlightLog px4_flight_log(const UlogFile& ulog, Px4Conversion* report = nullptr);

/// read_ulog then px4_flight_log.
FlightLog read_px4_flight_log(const std::filesystem::path& file, Px4Conversion* report = nullptr);

}  // namespace tubewatch
