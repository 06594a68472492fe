#pragma once
// Model files: an UncertainModel (monitoring/uncertain_model.hpp) as YAML.
//
//   kind: affine              # w' = [alpha] u + [beta]
//   name: paper               # optional, default: the file's stem
//   parameters: per-sample    # per-sample (may change at every sample) | constant (one value per tube)
//   alpha: [[0, 1], [-0.4, 0.4], [-0.4, 0.4]]   # per axis, (m/s) per command unit
//   # or, with cross-axis coupling (rows: x', y', z'; columns: u_x, u_y, u_z):
//   # alpha_matrix: [[[a, b], [a, b], [a, b]], [...], [...]]
//   beta: [[-0.1, 0.1], [-0.1, 0.1], [0, 0.1]]  # m/s
//
//   kind: lag                 # v' = ([k] u - v) / [tau] + [beta_v],  w' = v
//   parameters: constant
//   k: [[0.4, 0.55], [0.4, 0.55], [0.15, 0.25]]      # (m/s) per command unit
//   tau: [[0.3, 0.8], [0.3, 0.8], [0.3, 0.8]]        # s, > 0
//   beta_v: [[-0.2, 0.2], [-0.2, 0.2], [-0.2, 0.2]]  # m/s^2
//   v_max: [2, 2, 2]                                 # m/s, a priori |v| bound
//   latency: [0.27, 0.31]     # optional, s: the command acts this long after it is sent
//   heading: [0.27, 0.32]     # optional, rad: the drone applies R(heading) u (about z)
//   u_max: 1                  # optional: |u| bound of commands sent before the known ones
//   observation: noisy        # optional, any kind: paper (default) | noisy (uncertain_model.hpp)
//
// An interval is [lo, hi] (or a single number for a point); the bounds are
// the doubles nearest to the written decimals, and a written model is read
// back exactly (shortest round-trip numbers). Every problem throws InputError
// with the file, the 1-based line and the field: unknown or missing keys, a
// wrong type, lo > hi, a non-finite number, tau or v_max not positive.
#include <filesystem>
#include <string>
#include <string_view>

#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

/// Reads and validates a model file (name defaults to the file's stem).
UncertainModel load_model(const std::filesystem::path& path);

/// A preset by its name (model_preset: paper, paper-eq8, sim-drone), else the model
/// file of that path (load_model): what every command's --model takes.
UncertainModel model_by_name(const std::string& name);

/// Parses model YAML; `source_name` is used in messages.
UncertainModel parse_model(std::string_view yaml, const std::string& source_name);

/// The model as YAML in the schema above (per-axis alpha when diagonal).
std::string model_to_yaml(const UncertainModel& model);

/// Writes model_to_yaml(model) to path; throws InputError when it cannot be written.
void save_model(const UncertainModel& model, const std::filesystem::path& path);

}  // namespace tubewatch
