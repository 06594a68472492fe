#pragma once
// Vector fields of the validated-integration literature, written once over the
// number type (vector_field.hpp), for the oracle tests
// (tests/integration/test_nonlinear_oracles.cpp), the benchmarks
// (bench/bench_integration.cpp) and as examples of a user's own field.
// The parameter p[0] of each is the uncertain one (LotkaVolterra has none).
#include <span>

namespace tubewatch::reference_fields {

/// Van der Pol: x' = y, y' = mu (1 - x^2) y - x, mu = p[0].
struct VanDerPol {
  template <class T>
  void operator()(const T&, std::span<const T> y, std::span<const T> p, std::span<T> dy) const {
    dy[0] = y[1];
    dy[1] = p[0] * ((1.0 - y[0] * y[0]) * y[1]) - y[0];
  }
};

/// Lorenz, sigma = 10, rho = 28, beta = p[0] (8/3 as an interval constant).
struct Lorenz {
  template <class T>
  void operator()(const T&, std::span<const T> y, std::span<const T> p, std::span<T> dy) const {
    dy[0] = 10.0 * (y[1] - y[0]);
    dy[1] = y[0] * (28.0 - y[2]) - y[1];
    dy[2] = y[0] * y[1] - p[0] * y[2];
  }
};

/// Brusselator: x' = A + x^2 y - (B + 1) x, y' = B x - x^2 y, A = 1, B = p[0].
struct Brusselator {
  template <class T>
  void operator()(const T&, std::span<const T> y, std::span<const T> p, std::span<T> dy) const {
    const T x2y = (y[0] * y[0]) * y[1];
    dy[0] = 1.0 + x2y - (p[0] + 1.0) * y[0];
    dy[1] = p[0] * y[0] - x2y;
  }
};

/// Lotka-Volterra of the ARCH-COMP LOVO21 benchmark: x' = 3x - 3xy, y' = xy - y
/// (no parameter).
struct LotkaVolterra {
  template <class T>
  void operator()(const T&, std::span<const T> y, std::span<const T>, std::span<T> dy) const {
    dy[0] = 3.0 * y[0] - 3.0 * (y[0] * y[1]);
    dy[1] = y[0] * y[1] - y[1];
  }
};

/// Robertson's chemical reaction (stiff; ARCH-COMP ROBE21): x' = -0.4x + beta y z,
/// y' = 0.4x - beta y z - gamma y^2, z' = gamma y^2, beta = p[0], gamma = p[1].
struct Robertson {
  template <class T>
  void operator()(const T&, std::span<const T> x, std::span<const T> p, std::span<T> dx) const {
    const T byz = p[0] * (x[1] * x[2]);
    const T gy2 = p[1] * (x[1] * x[1]);
    dx[0] = -0.4 * x[0] + byz;
    dx[1] = 0.4 * x[0] - byz - gy2;
    dx[2] = gy2;
  }
};

/// Two coupled Van der Pol oscillators (ARCH-COMP CVDP23), state (x1, y1, x2, y2),
/// coupling b = p[0]: x_i' = y_i, y1' = (1 - x1^2) y1 + b (x2 - x1) - x1,
/// y2' = (1 - x2^2) y2 - b (x2 - x1) - x2.
struct CoupledVanDerPol {
  template <class T>
  void operator()(const T&, std::span<const T> x, std::span<const T> p, std::span<T> dx) const {
    const T coupling = p[0] * (x[2] - x[0]);
    dx[0] = x[1];
    dx[1] = (1.0 - x[0] * x[0]) * x[1] + coupling - x[0];
    dx[2] = x[3];
    dx[3] = (1.0 - x[2] * x[2]) * x[3] - coupling - x[2];
  }
};

/// Laub-Loomis (a 7-D model of enzymatic activity; ARCH-COMP LALO20), no parameter.
struct LaubLoomis {
  template <class T>
  void operator()(const T&, std::span<const T> x, std::span<const T>, std::span<T> dx) const {
    dx[0] = 1.4 * x[2] - 0.9 * x[0];
    dx[1] = 2.5 * x[4] - 1.5 * x[1];
    dx[2] = 0.6 * x[6] - 0.8 * (x[1] * x[2]);
    dx[3] = 2.0 - 1.3 * (x[2] * x[3]);
    dx[4] = 0.7 * x[0] - x[3] * x[4];
    dx[5] = 0.3 * x[0] - 3.1 * x[5];
    dx[6] = 1.8 * x[5] - 1.5 * (x[1] * x[6]);
  }
};

}  // namespace tubewatch::reference_fields
