#pragma once
// PiSettings: the parameters of the paper's PI controller (eq. 3) and of its way
// point tracking. One struct shared by the simulator, the ROS node and the
// closed-loop monitor, so that all three fly the same law.
//
// Defaults are what the authors' real flight shows
// (../shared/data/tello-u2is/command.txt, README there): u = 1.8 * (w - x) per axis,
// no integral term, saturation 0.8 (the Tello driver's cmd_vel units, a fraction of
// full stick, never reached in that log), way point reached within 0.2 m, 0.18 m for
// the landing approach, intermediate way points 0.25 m apart. The control rate default
// is the paper's 100 Hz (the log itself ran at about 95 Hz).

namespace tubewatch {

struct PiSettings {
  /// Proportional gain K_P, command units per metre (s^-1 when the command is in m/s).
  double kp = 1.8;
  /// Integral gain K_I, command units per metre. The integral term is the plain sum of
  /// the errors over the control loops since the last way point switch (paper eq. 3,
  /// no dt), so K_I is per control loop and depends on the control rate.
  double ki = 0.0;
  /// Per-axis saturation s > 0: each command component is clamped to [-s, s]
  /// (command units; the paper's model uses 1.92 m/s, the real driver 0.8).
  double saturation = 0.8;
  /// Control loop rate, Hz (> 0): one position reading and one command per period.
  double rate_hz = 100.0;
  /// A way point is reached when the Euclidean distance from the measured position to
  /// it is below this margin, metres (> 0). The authors' log switches between 0.198
  /// and 0.200 m Euclidean (the max-norm distance at a switch ranges 0.12-0.20 m, so
  /// the Euclidean norm is the one they used).
  double reach_margin = 0.2;
  /// Smaller margin for the landing approach (metres, > 0): used for the last way
  /// point before the goal and for the goal itself, whose reach ends the flight. The
  /// authors' log switches from the last-but-one way point at 0.178 m, not at 0.180 m.
  double final_margin = 0.18;
  /// Spacing of the intermediate way points, metres (>= 0; 0 disables them). A segment
  /// longer than this is flown through intermediate way points this far apart, each
  /// placed from the previous target when it is reached (so the P term does not
  /// saturate on long segments; paper section III-B).
  double intermediate_spacing = 0.25;

  /// The control period, seconds.
  double period() const { return 1.0 / rate_hz; }

  friend bool operator==(const PiSettings&, const PiSettings&) = default;
};

/// Throws SettingError naming the field when a setting is out of its range
/// (NaN, kp or ki negative or infinite, saturation <= 0, rate_hz <= 0, a margin <= 0,
/// a negative spacing).
void validate(const PiSettings& settings);

}  // namespace tubewatch
