#pragma once
// Settings of the validated integrator: the method and the step control.
#include <cstddef>
#include <limits>
#include <string>

namespace tubewatch {

/// The formula of phase 2 (the tight enclosure at the end of a step).
enum class IntegrationMethod {
  kEuler,   ///< explicit Euler, order 1
  kHeun,    ///< Heun (explicit trapezoidal), order 2: the paper's method
  kRk4,     ///< classical Runge-Kutta, order 4
  kTaylor,  ///< Taylor series of order `taylor_order`
};

/// "euler", "heun", "rk4", "taylor".
std::string to_string(IntegrationMethod m);
/// Parses the names of to_string; throws SettingError otherwise.
IntegrationMethod parse_integration_method(const std::string& name);

/// How the symbols of an affine or quadratic state are condensed after a step
/// (the interval state has none).
enum class SymbolCondensation {
  /// Per component, when it holds max_noise_symbols or more: its smallest terms
  /// into its error term, then one fresh symbol per component (an axis-aligned
  /// box; symbol_condensation.hpp). Cheap; wraps on flows that turn the state.
  kPerComponent,
  /// Once a component holds max_noise_symbols symbols or more (0: after every
  /// step), every symbol that is not of the initial state or the parameters, and
  /// the error terms, into one symbol per component in the QR frame of those
  /// deviations (Lohner's method, qr_condensation.hpp): the condensed part is
  /// boxed along what the flow did, not along the axes. Use a large budget
  /// (128-512): between condensations the symbols are carried without wrapping.
  kQrFrame,
};

struct IntegratorSettings {
  IntegrationMethod method = IntegrationMethod::kHeun;
  int taylor_order = 4;  ///< order of the Taylor method (1..20)

  /// Adaptive step (true): each step's local truncation error enclosure must have
  /// width <= abs_tolerance + rel_tolerance * |state| in every state component.
  /// Fixed step (false): every step is `fixed_step` long (shortened only to land
  /// on a breakpoint or the final time); a step whose a priori enclosure cannot
  /// be proved throws ValidationError.
  bool adaptive = true;
  double abs_tolerance = 1e-6;
  double rel_tolerance = 0.0;
  double fixed_step = 0.01;
  double min_step = 1e-9;   ///< below this a step counts as not validated (ValidationError)
  double max_step = std::numeric_limits<double>::infinity();
  double initial_step = 0.0;  ///< 0: chosen from the tolerance

  /// Phase 1 (Picard-Lindelof with inflation): at most this many inflations
  /// before the step is shrunk.
  int picard_iterations = 12;
  double picard_inflation = 0.1;  ///< relative inflation of the candidate box per iteration

  /// Affine arithmetic only: a component holding this many noise symbols is
  /// condensed to half as many after a step (sound, affine_state.hpp). 0: no
  /// limit. 8 matches the inline buffer of AffineForm (no heap traffic); on the
  /// drone model 4..32 give the same widths (each axis only needs its own symbols).
  std::size_t max_noise_symbols = 8;
  SymbolCondensation condensation = SymbolCondensation::kPerComponent;

  std::size_t max_steps = 10'000'000;  ///< safety limit; reaching it throws ValidationError
};

/// Throws SettingError naming the field when a setting is out of range.
void check_settings(const IntegratorSettings& s);

/// The classical order of the method (p: local error O(h^{p+1})).
int method_order(const IntegratorSettings& s);

}  // namespace tubewatch
