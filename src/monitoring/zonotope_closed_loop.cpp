// The drone model's closed-loop zonotope (zonotope_closed_loop.hpp: the method and
// why each step is an enclosure).
#include "tubewatch/monitoring/zonotope_closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "tubewatch/arithmetic/interval_elementary.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/models/model_flow.hpp"

namespace tubewatch {
namespace {

// A bound of the rounding error of one double operation relative to the magnitudes
// involved, with slack: 2^-53 per operation, a few operations per coefficient.
constexpr double kErr = 8.0 * 0x1p-53;
constexpr double kTiny = 1e-300;  // per term: underflow
// A join's half difference of one shared generator below this (the sum of its
// |coefficients|, metres and m/s) is boxed with the roundings, not kept whole.
constexpr double kJoinBoxBelow = 1e-5;

// No generator (add_axis_terms' table of aligned generators).
constexpr std::size_t kNone = ~std::size_t{0};

// An upper bound of a sum of n non-negative doubles summed in round-to-nearest
// (each partial sum's error is at most 2^-53 of it: (1 + 2^-53)^n < 1 + 1e-12 for
// the sizes here), and of a product bound's own rounding.
inline double up(double s, std::size_t n) noexcept {
  return s * (1.0 + 2e-16 * static_cast<double>(n + 2)) + kTiny * static_cast<double>(n + 1);
}

inline Interval around(double c, double r) noexcept { return Interval(c) + Interval(-r, r); }

// Centre and radius of [lb, ub]: mid +- rad holds it (rad rounded up).
inline void centre_radius(const Interval& x, double* c, double* r) noexcept {
  *c = 0.5 * (x.lb() + x.ub());
  *r = std::max((Interval(x.ub()) - Interval(*c)).ub(), (Interval(*c) - Interval(x.lb())).ub());
  if (!(*r >= 0.0)) *r = 0.0;
}

}  // namespace

bool ZonotopeClosedLoop::applies(const UncertainModel& model, const ClosedLoopRoute& route) noexcept {
  if (!model.is_lag() || !model.lag().delayed()) return false;
  const PiSettings& pi = route.pi;
  return pi.ki == 0.0 && std::isfinite(pi.kp) && pi.kp >= 0.0 && std::isfinite(pi.saturation) && pi.saturation > 0.0;
}

ZonotopeClosedLoop::ZonotopeClosedLoop(const UncertainModel& model, const ClosedLoopRoute& route, double sensor_box_m,
                                       std::size_t max_branches, std::size_t max_generators, double hull_factor)
    : model_(&model), route_(&route), r_(sensor_box_m), max_branches_(max_branches),
      max_generators_(std::max<std::size_t>(max_generators, 64)),
      hull_factor_(hull_factor >= 1.0 && std::isfinite(hull_factor) ? hull_factor : 1.0) {
  const LagVelocityModel& l = model.lag();
  for (std::size_t i = 0; i < 3; ++i) {
    k0_[i] = 0.5 * (l.k[i].lb() + l.k[i].ub());
    centre_radius(l.beta_v[i], &dmid_[i], &drad_[i]);
    double c = 0.0;
    centre_radius(l.k[i], &c, &dk_[i]);
    // The lag's symbol is its rate theta = 1/tau, which enters v' = theta (k R u - v)
    // + d linearly (the header, step 3): its box Theta = 1/[tau] (outward), centre
    // theta0 and radius dtheta_; the nominal lag is tau0 = 1/theta0 (a double:
    // param_effect computes against 1/tau0 itself, so its rounding is no error).
    const Interval theta = Interval(1.0) / l.tau[i];
    centre_radius(theta, &theta0_[i], &dtheta_[i]);
    tau0_[i] = 1.0 / theta0_[i];
  }
  {
    double c = 0.0;
    centre_radius(l.heading, &c, &dpsi_);
  }
  psi0_ = 0.5 * (l.heading.lb() + l.heading.ub());
  // The nominal matrix is [[c0, -s0], [s0, c0]] with these doubles: whatever their
  // rounding, eta below is computed against exactly this matrix.
  c0_ = std::cos(psi0_);
  s0_ = std::sin(psi0_);
  branches_.reserve(2 * max_branches + 2);
}

void ZonotopeClosedLoop::set_tracker(Branch& b, const TrackerState& t) const {
  b.tracker = t;
  const Interval m2 = sqr(Interval(target_margin(route_->path, route_->pi, t)));
  b.possibly_below = m2.ub() * (1.0 + 1e-12);
  b.certainly_below = m2.lb() * (1.0 - 1e-12);
}

void ZonotopeClosedLoop::rebind(const ClosedLoopRoute& route) {
  route_ = &route;
  for (Branch& b : branches_) set_tracker(b, b.tracker);
}

void ZonotopeClosedLoop::add_generator(Zono& z, const std::array<double, 3>& w, const std::array<double, 3>& v,
                                       std::uint64_t id) {
  for (std::size_t i = 0; i < 3; ++i) {
    z.gw[i].push_back(w[i]);
    z.gv[i].push_back(v[i]);
  }
  z.gu.resize(z.gu.size() + kRing * 3, 0.0);
  z.id.push_back(id == kFresh ? next_id_++ : id);
}

void ZonotopeClosedLoop::add_command_generator(Zono& z, std::size_t slot, std::size_t axis, double coef,
                                               std::uint64_t id) {
  add_generator(z, {0, 0, 0}, {0, 0, 0}, id);
  z.gu[((z.size() - 1) * kRing + slot) * 3 + axis] = coef;
}

// Per axis, the sum of |coefficients| of one coordinate block (w or v), rounded up.
std::array<double, 3> ZonotopeClosedLoop::radius(const std::array<std::vector<double>, 3>& coefficients) {
  std::array<double, 3> r{};
  for (std::size_t i = 0; i < 3; ++i) {
    double s = 0.0;
    for (double c : coefficients[i]) s += std::fabs(c);
    r[i] = up(s, coefficients[i].size());
  }
  return r;
}

void ZonotopeClosedLoop::reset(const PositionBox& w0, const IntervalVector3& v0, const TrackerState& tracker,
                               double t0, std::span<const SentCommand> sent) {
  branches_.clear();
  branches_.emplace_back();
  Branch& b = branches_.back();
  set_tracker(b, tracker);
  Zono& z = b.z;
  // The constant parameters' symbols first (indices 0 .. kParams - 1 in every
  // branch: reduce() never takes them and keeps the others' order; join() keeps
  // `into`'s indices), their coefficients zero until a tick adds their effect.
  for (std::size_t j = 0; j < kParams; ++j) add_generator(z, {0, 0, 0}, {0, 0, 0}, kParamId + j);
  for (std::size_t i = 0; i < 3; ++i) {
    double c = 0.0, r = 0.0;
    centre_radius(w0[i], &c, &r);
    z.w[i] = c;
    std::array<double, 3> g{0, 0, 0};
    g[i] = r;
    if (r > 0.0) add_generator(z, g, {0, 0, 0});
    centre_radius(v0[i], &c, &r);
    z.v[i] = c;
    g[i] = r;
    if (r > 0.0) add_generator(z, {0, 0, 0}, g);
  }
  now_lo_ = now_hi_ = t0;
  e_first_ = e_next_ = 0;
  ticks_ = 0;
  const std::size_t skip = sent.size() > kRing ? sent.size() - kRing : 0;
  for (std::size_t k = skip; k < sent.size(); ++k) {
    const std::size_t slot = e_next_ % kRing;
    t_lo_[slot] = t_hi_[slot] = sent[k].t;
    for (std::size_t i = 0; i < 3; ++i) {
      double c = 0.0, r = 0.0;
      centre_radius(sent[k].u[i], &c, &r);
      z.u[slot][i] = c;
      if (r > 0.0) add_command_generator(z, slot, i, r);
    }
    ++e_next_;
  }
}

void ZonotopeClosedLoop::join(Zono& into, const Zono& from) {
  // The symbols of `from`, by id.
  std::vector<std::pair<std::uint64_t, std::size_t>> ids(from.size());
  for (std::size_t g = 0; g < from.size(); ++g) ids[g] = {from.id[g], g};
  std::sort(ids.begin(), ids.end());
  std::vector<char> used(from.size(), 0);
  // The box of half the differences, per coordinate: w, v, then the ring.
  std::array<double, 3> bw{}, bv{};
  std::vector<double> bu(kRing * 3, 0.0);
  auto half = [](double& a, double b, double* box) {
    const double m = 0.5 * (a + b);
    *box += 0.5 * std::fabs(a - b) * (1.0 + kErr) + kErr * (std::fabs(a) + std::fabs(b)) + kTiny;
    a = m;
  };
  // The mean of a and b into a, their half difference into d, both roundings'
  // errors into the box (sound with slack: each is at most 2^-53 of |a| + |b|).
  auto centre = [](double& a, double b, double* d, double* box) {
    const double m = 0.5 * (a + b);
    *d = 0.5 * (a - b);
    *box += kErr * (std::fabs(a) + std::fabs(b) + std::fabs(*d)) + kTiny;
    a = m;
  };
  // A shared symbol s_g with coefficients A1_g, A2_g: its mean (A1_g + A2_g)/2 and
  // the half difference D_g = (A1_g - A2_g)/2 on a fresh symbol sigma_g = mu s_g
  // (whole, over every coordinate: the ring's entries keep their relation to w, so
  // consecutive commands still differ by little). Where D_g is negligible it goes
  // into the box with the roundings instead of adding a generator.
  const std::size_t shared_end = into.size();
  std::vector<std::size_t> diff_of;  // into's generator g whose D_g is a new generator
  std::vector<std::array<double, 3>> dgw, dgv;
  std::vector<double> dgu;
  for (std::size_t g = 0; g < shared_end; ++g) {
    const auto it = std::lower_bound(ids.begin(), ids.end(), std::make_pair(into.id[g], std::size_t{0}));
    if (it == ids.end() || it->first != into.id[g]) continue;  // private to `into`: kept
    const std::size_t h = it->second;
    used[h] = 1;
    double norm = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      norm += std::fabs(into.gw[i][g] - from.gw[i][h]) + std::fabs(into.gv[i][g] - from.gv[i][h]);
    }
    for (std::size_t e = e_first_; e < e_next_; ++e) {
      const std::size_t slot = e % kRing;
      for (std::size_t i = 0; i < 3; ++i) {
        norm += std::fabs(into.gu[(g * kRing + slot) * 3 + i] - from.gu[(h * kRing + slot) * 3 + i]);
      }
    }
    if (norm <= kJoinBoxBelow) {
      for (std::size_t i = 0; i < 3; ++i) {
        half(into.gw[i][g], from.gw[i][h], &bw[i]);
        half(into.gv[i][g], from.gv[i][h], &bv[i]);
      }
      for (std::size_t e = e_first_; e < e_next_; ++e) {
        const std::size_t slot = e % kRing;
        for (std::size_t i = 0; i < 3; ++i) half(into.gu[(g * kRing + slot) * 3 + i], from.gu[(h * kRing + slot) * 3 + i], &bu[slot * 3 + i]);
      }
      continue;
    }
    diff_of.push_back(g);
    dgw.emplace_back();
    dgv.emplace_back();
    dgu.resize(dgu.size() + kRing * 3, 0.0);
    double* du_g = dgu.data() + (diff_of.size() - 1) * kRing * 3;
    for (std::size_t i = 0; i < 3; ++i) {
      centre(into.gw[i][g], from.gw[i][h], &dgw.back()[i], &bw[i]);
      centre(into.gv[i][g], from.gv[i][h], &dgv.back()[i], &bv[i]);
    }
    for (std::size_t e = e_first_; e < e_next_; ++e) {
      const std::size_t slot = e % kRing;
      for (std::size_t i = 0; i < 3; ++i) {
        centre(into.gu[(g * kRing + slot) * 3 + i], from.gu[(h * kRing + slot) * 3 + i], &du_g[slot * 3 + i],
              &bu[slot * 3 + i]);
      }
    }
  }
  for (std::size_t k = 0; k < diff_of.size(); ++k) {
    add_generator(into, dgw[k], dgv[k]);
    const std::size_t g = into.size() - 1;
    std::copy_n(dgu.begin() + static_cast<std::ptrdiff_t>(k * kRing * 3), kRing * 3,
                into.gu.begin() + static_cast<std::ptrdiff_t>(g * kRing * 3));
  }
  // The centres: their half difference is one generator (direction and size
  // together: the two branches are one switch apart, a correlated difference).
  std::array<double, 3> dw{}, dv{};
  std::vector<double> du(kRing * 3, 0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    centre(into.w[i], from.w[i], &dw[i], &bw[i]);
    centre(into.v[i], from.v[i], &dv[i], &bv[i]);
  }
  for (std::size_t e = e_first_; e < e_next_; ++e) {
    const std::size_t slot = e % kRing;
    for (std::size_t i = 0; i < 3; ++i) centre(into.u[slot][i], from.u[slot][i], &du[slot * 3 + i], &bu[slot * 3 + i]);
  }
  add_generator(into, dw, dv);
  {
    const std::size_t g = into.size() - 1;
    for (std::size_t k = 0; k < kRing * 3; ++k) into.gu[g * kRing * 3 + k] = du[k];
  }
  // The generators private to `from`, with their symbols.
  for (std::size_t h = 0; h < from.size(); ++h) {
    if (used[h]) continue;
    for (std::size_t i = 0; i < 3; ++i) {
      into.gw[i].push_back(from.gw[i][h]);
      into.gv[i].push_back(from.gv[i][h]);
    }
    into.gu.insert(into.gu.end(), from.gu.begin() + static_cast<std::ptrdiff_t>(h * kRing * 3),
                   from.gu.begin() + static_cast<std::ptrdiff_t>((h + 1) * kRing * 3));
    into.id.push_back(from.id[h]);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    bw[i] = up(bw[i], into.size());
    bv[i] = up(bv[i], into.size());
  }
  for (std::size_t e = e_first_; e < e_next_; ++e) {  // the live entries: the only ones read
    for (std::size_t i = 0; i < 3; ++i) bu[(e % kRing) * 3 + i] = up(bu[(e % kRing) * 3 + i], into.size());
  }
  add_axis_terms(into, bw, bv, bu);
}

void ZonotopeClosedLoop::add_axis_terms(Zono& z, const std::array<double, 3>& bw, const std::array<double, 3>& bv,
                                        const std::vector<double>& bu) {
  // The coordinates: w_i (i), v_i (3 + i), ring entry slot's axis i (6 + 3 slot + i),
  // the live entries only (the others are overwritten before they are read). A
  // generator with exactly one non-zero coordinate j, coefficient a, is "aligned"
  // with j. Adding a term delta in [-r, r] to coordinate j alone is then done by
  // a -> sign(a) (|a| + r): for every value a e + delta (|e| <= 1) of the old
  // generator and the term, e' = (a e + delta) / (|a| + r) is in [-1, 1] and gives
  // the same point, and no other coordinate changes, so the set holds the old set
  // plus the term. Which symbol it is (shared with other branches or not) does not
  // matter: a join's enclosure holds for any symbols. Why: each join added one
  // generator per live ring entry and axis for its roundings (kTiny at least), about
  // a hundred a tick in a branch near its target (the count traced on command.txt),
  // so the order reduction ran about every other tick. Measured (2026-12-25): the
  // zonotope mode on data1.txt at 1 s and 3 s, 10.0-10.2 s before, 9.3 s after, the
  // same output. The parameters' symbols are left alone.
  constexpr std::size_t kCoords = 6 + kRing * 3;
  std::array<std::size_t, kCoords> aligned;
  aligned.fill(kNone);
  const std::size_t G = z.size();
  for (std::size_t g = kParams; g < G; ++g) {
    std::size_t found = kNone, count = 0;
    auto note = [&](double c, std::size_t coordinate) {
      if (c != 0.0) {
        found = coordinate;
        ++count;
      }
    };
    for (std::size_t i = 0; i < 3 && count < 2; ++i) {
      note(z.gw[i][g], i);
      note(z.gv[i][g], 3 + i);
    }
    for (std::size_t e = e_first_; e < e_next_ && count < 2; ++e) {
      const std::size_t slot = e % kRing;
      for (std::size_t i = 0; i < 3; ++i) note(z.gu[(g * kRing + slot) * 3 + i], 6 + slot * 3 + i);
    }
    if (count == 1) aligned[found] = g;
  }
  auto widen = [](double& a, double r) {
    const double m = (Interval(std::fabs(a)) + Interval(r)).ub();
    a = a < 0.0 ? -m : m;
  };
  // w_i (velocity = false) or v_i (true): widen its aligned generator, else a new one.
  auto add_state_term = [&](std::size_t i, bool velocity, double r) {
    if (!(r > 0.0)) return;
    const std::size_t g = aligned[(velocity ? 3 : 0) + i];
    if (g != kNone) {
      widen(velocity ? z.gv[i][g] : z.gw[i][g], r);
      return;
    }
    std::array<double, 3> c{0, 0, 0};
    c[i] = r;
    if (velocity) {
      add_generator(z, {0, 0, 0}, c);
    } else {
      add_generator(z, c, {0, 0, 0});
    }
  };
  for (std::size_t i = 0; i < 3; ++i) {
    add_state_term(i, false, bw[i]);
    add_state_term(i, true, bv[i]);
  }
  for (std::size_t e = e_first_; e < e_next_; ++e) {
    const std::size_t slot = e % kRing;
    for (std::size_t i = 0; i < 3; ++i) {
      const double r = bu[slot * 3 + i];
      if (!(r > 0.0)) continue;
      const std::size_t g = aligned[6 + slot * 3 + i];
      if (g != kNone) {
        widen(z.gu[(g * kRing + slot) * 3 + i], r);
      } else {
        add_command_generator(z, slot, i, r);
      }
    }
  }
}

// Way point switching: the switch time, not its outcome, is the uncertain
// quantity. A copy of the whole set at every tick where a switch is possible,
// joined with the copies of the ticks before, made the tubes diverge
// (docs/identification.md: the copies hold states that cannot have switched
// yet, which fly to the next target early and switch again). Instead:
//  * A pure branch (lower empty) holds exactly the flights in its state S. Until
//    it may reach its target, nothing happens. Where it may (the box test below),
//    and no branch in state next(S) exists yet, a branch B in state next(S) is
//    made as a copy of it with lower = [S]: B holds every flight of the pure
//    branch whether it has switched or not, and from then on its command's
//    target is S.target + s (next.target - S.target) with s in [0, 1] a fresh
//    symbol at each tick (advance(): one generator along the targets' step).
//    Why it is an enclosure: a flight that switches at tick j has the target
//    S.target before j and next.target from j on, so its command at every tick
//    is the law at some s in {0, 1}; B's set is propagated for every sequence of
//    values in [0, 1], so it holds that flight whatever j is. The pure branch
//    goes on with S (its flights have not switched: exactly the flights of B
//    with s = 0 so far), so the test "every flight of S has reached the target"
//    is made on the flights that have not switched, not on the whole set.
//  * Where the pure branch certainly reaches its target (every flight in S
//    switches at this tick), it is dropped and S is no longer pending in any
//    branch (its s is 1 from now on: the step's generator is no longer made).
//    Without a branch in next(S) it simply switches (the earlier rule).
//  * A pending branch B (in state T, lower non-empty) that may reach T's target
//    makes, in the same way, a branch in next(T) with lower = B.lower + [T] (its
//    flights' targets: any of the states, with one symbol per pending step; the
//    steps' s are monotone in truth, independent here: a larger set). A pending
//    branch never switches itself (its flights in lower states cannot switch
//    T yet); it becomes pure when its lower states are all left.
// Dropping branches stays sound: a pure branch in state S that certainly
// switches holds no flight in S after this tick, and every pending branch above
// it holds those flights (they are in its set for every s). Two branches with
// the same state (never made by the rules above) are joined, with the longer
// pending list (a suffix of it: a superset of the targets).
void ZonotopeClosedLoop::switch_and_merge() {
  const std::size_t n = branches_.size();
  std::vector<char> drop(n, 0);
  std::vector<TrackerState> closed;
  auto has_state = [&](const TrackerState& t) {
    for (const Branch& b : branches_) {
      if (b.tracker == t) return true;
    }
    return false;
  };
  // A branch in state t whose pending states include s.
  auto holds_pending = [&](const TrackerState& t, const TrackerState& s) {
    for (const Branch& b : branches_) {
      if (b.tracker == t && std::find(b.lower.begin(), b.lower.end(), s) != b.lower.end()) return true;
    }
    return false;
  };
  for (std::size_t bi = 0; bi < n; ++bi) {
    if (branches_[bi].tracker.finished) continue;
    const std::array<double, 3> rw = radius_w(branches_[bi].z);
    Interval lo(0.0), hi(0.0);
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval d = around(branches_[bi].z.w[i], rw[i] + r_) - Interval(branches_[bi].tracker.target[static_cast<int>(i)]);
      lo += sqr(Interval(d.mig()));
      hi += sqr(Interval(d.mag()));
    }
    if (!(lo.lb() < branches_[bi].possibly_below)) continue;
    const bool pure = branches_[bi].pure();
    const bool certainly = pure && hi.ub() < branches_[bi].certainly_below;
    const TrackerState next = tubewatch::advance(route_->path, route_->pi, branches_[bi].tracker);
    const bool next_exists = has_state(next);
    if (certainly) {
      // Every flight of this pure branch switches now: S is left for good.
      closed.push_back(branches_[bi].tracker);
      if (holds_pending(next, branches_[bi].tracker)) {
        drop[bi] = 1;  // the branch in next(S) already holds these flights
      } else {
        set_tracker(branches_[bi], next);  // joined below with a branch in next(S), if any
      }
    } else if (!next_exists) {
      Branch copy = branches_[bi];
      copy.lower.push_back(branches_[bi].tracker);
      set_tracker(copy, next);
      branches_.push_back(std::move(copy));
      drop.push_back(0);
    }
  }
  for (std::size_t bi = 0; bi < branches_.size(); ++bi) {
    for (const TrackerState& c : closed) {
      std::vector<TrackerState>& lower = branches_[bi].lower;
      if (!lower.empty() && lower.front() == c) lower.erase(lower.begin());
    }
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < branches_.size(); ++i) {
    if (drop[i]) continue;
    std::size_t j = 0;
    while (j < kept && !(branches_[j].tracker == branches_[i].tracker)) ++j;
    if (j == kept) {
      if (i != kept) branches_[kept] = std::move(branches_[i]);
      ++kept;
    } else {
      join(branches_[j].z, branches_[i].z);
      std::vector<TrackerState>& a = branches_[j].lower;
      const std::vector<TrackerState>& b = branches_[i].lower;
      const std::vector<TrackerState>& longer = a.size() >= b.size() ? a : b;
      const std::vector<TrackerState>& shorter = a.size() >= b.size() ? b : a;
      if (!std::equal(shorter.rbegin(), shorter.rend(), longer.rbegin())) {
        throw ValidationError("closed loop (zonotope): two branches of one way point state with unrelated pending switches");
      }
      if (b.size() > a.size()) a = b;
    }
  }
  branches_.resize(kept);
  if (branches_.size() > max_branches_) {
    throw ValidationError("closed loop: more than " + std::to_string(max_branches_) +
                          " way point branches in one tube; raise max_branches or shorten the horizon");
  }
}

bool ZonotopeClosedLoop::close_pending(std::size_t b, const TrackerState& left) {
  std::vector<TrackerState>& lower = branches_.at(b).lower;
  if (lower.empty() || !(lower.front() == left)) return false;
  lower.erase(lower.begin());
  return true;
}

void ZonotopeClosedLoop::reduce_all() {
  // Each pass halves the largest branch (its generators' symbols reduced in every
  // branch alike); repeated until none is over the limit, since the joins' half
  // differences are private to one branch and only that branch's pass takes them.
  while (reduce_largest()) {
  }
}

bool ZonotopeClosedLoop::reduce_largest() {
  std::size_t largest = 0;
  for (std::size_t k = 0; k < branches_.size(); ++k) {
    if (branches_[k].z.size() > branches_[largest].z.size()) largest = k;
  }
  const Zono& ref = branches_[largest].z;
  const std::size_t G = ref.size();
  if (G <= max_generators_) return false;
  // The symbols to reduce: the smaller half in the largest branch, the same ids in
  // every branch (a join then sees the boxes, and what is left, as shared).
  std::vector<double> norm(G, 0.0);
  for (std::size_t g = 0; g < G; ++g) {
    double s = 0.0;
    for (std::size_t i = 0; i < 3; ++i) s += std::fabs(ref.gw[i][g]) + std::fabs(ref.gv[i][g]);
    for (std::size_t e = e_first_; e < e_next_; ++e) {
      for (std::size_t i = 0; i < 3; ++i) s += std::fabs(ref.gu[(g * kRing + e % kRing) * 3 + i]);
    }
    norm[g] = ref.id[g] - kParamId < kParams ? std::numeric_limits<double>::infinity() : s;
  }
  std::vector<std::size_t> order(G);
  std::iota(order.begin(), order.end(), 0);
  const std::size_t drop = G / 2;
  std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(drop), order.end(),
                   [&](std::size_t a, std::size_t b) { return norm[a] < norm[b]; });
  std::vector<std::uint64_t> ids;
  for (std::size_t k = 0; k < drop; ++k) ids.push_back(ref.id[order[k]]);
  std::sort(ids.begin(), ids.end());
  const std::uint64_t base = next_id_;
  next_id_ += 6 + kRing * 3;
  for (Branch& b : branches_) reduce(b.z, ids, base);
  return true;
}

void ZonotopeClosedLoop::reduce(Zono& z, const std::vector<std::uint64_t>& ids, std::uint64_t base) {
  const std::size_t G = z.size();
  std::vector<char> reduced(G, 0);
  std::size_t count = 0;
  for (std::size_t g = 0; g < G; ++g) {
    if (std::binary_search(ids.begin(), ids.end(), z.id[g])) {
      reduced[g] = 1;
      ++count;
    }
  }
  if (count == 0) return;
  // Their box: one generator per coordinate, radius the sum of |coefficients|.
  std::array<double, 3> bw{}, bv{};
  std::vector<double> bu(kRing * 3, 0.0);
  for (std::size_t g = 0; g < G; ++g) {
    if (!reduced[g]) continue;
    for (std::size_t i = 0; i < 3; ++i) {
      bw[i] += std::fabs(z.gw[i][g]);
      bv[i] += std::fabs(z.gv[i][g]);
    }
    for (std::size_t e = e_first_; e < e_next_; ++e) {
      for (std::size_t i = 0; i < 3; ++i) {
        const std::size_t k = (e % kRing) * 3 + i;
        bu[k] += std::fabs(z.gu[g * kRing * 3 + k]);
      }
    }
  }
  std::size_t out = 0;
  for (std::size_t g = 0; g < G; ++g) {
    if (reduced[g]) continue;
    for (std::size_t i = 0; i < 3; ++i) {
      z.gw[i][out] = z.gw[i][g];
      z.gv[i][out] = z.gv[i][g];
    }
    if (out != g) {
      std::copy_n(z.gu.begin() + static_cast<std::ptrdiff_t>(g * kRing * 3), kRing * 3,
                  z.gu.begin() + static_cast<std::ptrdiff_t>(out * kRing * 3));
    }
    z.id[out] = z.id[g];
    ++out;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    z.gw[i].resize(out);
    z.gv[i].resize(out);
  }
  z.gu.resize(out * kRing * 3);
  z.id.resize(out);
  for (std::size_t i = 0; i < 3; ++i) {
    std::array<double, 3> c{0, 0, 0};
    c[i] = up(bw[i], count);
    if (bw[i] > 0.0) add_generator(z, c, {0, 0, 0}, base + i);
    c[i] = up(bv[i], count);
    if (bv[i] > 0.0) add_generator(z, {0, 0, 0}, c, base + 3 + i);
  }
  for (std::size_t e = e_first_; e < e_next_; ++e) {
    const std::size_t slot = e % kRing;
    for (std::size_t i = 0; i < 3; ++i) {
      if (bu[slot * 3 + i] > 0.0) add_command_generator(z, slot, i, up(bu[slot * 3 + i], count), base + 6 + slot * 3 + i);
    }
  }
}

PositionBox ZonotopeClosedLoop::advance(const Interval& dt, bool allow_switch) {
  if (allow_switch) switch_and_merge();
  const LagVelocityModel& l = model_->lag();
  const PiSettings& pi = route_->pi;
  const double kp = pi.kp, s = pi.saturation;

  // 1. The commands sent now (unless the caller gave this tick's), per branch.
  const bool given = e_next_ > e_first_ && t_lo_[(e_next_ - 1) % kRing] >= now_lo_;
  if (!given) {
    const std::size_t slot = e_next_ % kRing;
    if (e_next_ - e_first_ == kRing) ++e_first_;
    t_lo_[slot] = now_lo_;
    t_hi_[slot] = now_hi_;
    ++e_next_;
    for (Branch& b : branches_) {
      Zono& z = b.z;
      const std::size_t G0 = z.size();
      const std::array<double, 3> rw = radius_w(z);
      std::array<double, 3> err{};
      for (std::size_t g = 0; g < G0; ++g) {
        for (std::size_t i = 0; i < 3; ++i) {
          const double c = -kp * z.gw[i][g];
          z.gu[(g * kRing + slot) * 3 + i] = c;  // the slot's old coefficient is forgotten
          err[i] += std::fabs(c);
        }
      }
      // A pending branch (switch_and_merge): its flights' target is
      // tracker.target - sum_k (1 - s_k) d_k, d_k the step from lower[k] to the
      // next state, s_k in [0, 1] each tick; with s_k = (1 + sigma_k)/2 that is
      // tc + sum_k sigma_k h_k, tc = tracker.target - sum_k h_k and h_k = d_k / 2,
      // one fresh symbol sigma_k per step (its generator: kp h_k on the command).
      // tc and h_k are doubles: their distance to the exact values is at most
      // kErr (|target| + sum_k |h_k|) (m + 1) per axis (m + 1 roundings of
      // terms of at most that size each), added to the rounding term below.
      const std::size_t m = b.tracker.finished ? 0 : b.lower.size();
      std::array<double, 3> tc{}, hsum{}, terr{};
      for (std::size_t i = 0; i < 3; ++i) tc[i] = b.tracker.target[static_cast<int>(i)];
      std::vector<std::array<double, 3>> h(m);
      for (std::size_t k = 0; k < m; ++k) {
        const TrackerState& to = k + 1 < m ? b.lower[k + 1] : b.tracker;
        for (std::size_t i = 0; i < 3; ++i) {
          const int ii = static_cast<int>(i);
          h[k][i] = 0.5 * (to.target[ii] - b.lower[k].target[ii]);
          hsum[i] += std::fabs(h[k][i]);
        }
      }
      for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t k = 0; k < m; ++k) tc[i] -= h[k][i];
        terr[i] = m == 0 ? 0.0 : kErr * (std::fabs(b.tracker.target[static_cast<int>(i)]) + hsum[i]) *
                                     static_cast<double>(m + 1);
      }
      const std::size_t pending_first = z.size();
      for (std::size_t k = 0; k < m; ++k) add_generator(z, {0, 0, 0}, {0, 0, 0});
      for (std::size_t i = 0; i < 3; ++i) {
        const double target = tc[i];
        const double xc = kp * (target - z.w[i]);
        const double rounding = kErr * (std::fabs(xc) + kp * std::fabs(target) + kp * std::fabs(z.w[i])) +
                                up(err[i], G0) * kErr + kTiny + (Interval(kp) * Interval(terr[i])).ub();
        // The law's range over the set (noise, pending steps and rounding
        // included), outward.
        const double rx = (Interval(kp) * (Interval(rw[i] + r_) + Interval(hsum[i]))).ub() * (1.0 + 1e-12) +
                          rounding;
        const Interval x = around(xc, rx);
        double centre = xc, rad = rounding, lambda = 1.0;
        if (b.tracker.finished) {
          // After the goal: any command within +-s, one fresh term and nothing of
          // the law (a command written as -kp w + sigma with |sigma| <= s + kp |w|
          // has a range that grows with the set, which then grows exponentially).
          for (std::size_t g = 0; g < G0; ++g) z.gu[(g * kRing + slot) * 3 + i] = 0.0;
          centre = 0.0;
          rad = s;
        } else if (!(x.lb() >= -s && x.ub() <= s)) {
          // Saturation: clamp(x) = lambda x + rho(x) over x in [a, b], lambda the
          // chord's slope (a double; any value is sound), rho piecewise linear, so
          // its extremes are at a, b and the kinks -s, s inside: an enclosure that
          // keeps (a fraction lambda of) the feedback instead of a residual
          // independent of x, which would grow with the set.
          const double lo = x.lb(), hi = x.ub();
          const double flo = std::clamp(lo, -s, s), fhi = std::clamp(hi, -s, s);
          lambda = hi > lo ? (fhi - flo) / (hi - lo) : 0.0;
          lambda = std::clamp(lambda, 0.0, 1.0);
          Interval rho = Interval::empty();
          for (double p : {lo, hi, -s, s}) {
            if (p < lo || p > hi) continue;
            rho |= Interval(std::clamp(p, -s, s)) - Interval(lambda) * Interval(p);
          }
          // rho holds clamp(x) - lambda x; with x = xc + (generators), the centre is
          // lambda xc + mid(rho) (its rounding added).
          double rc = 0.0, rr = 0.0;
          centre_radius(rho, &rc, &rr);
          centre = lambda * xc + rc;
          rad = rr + lambda * rounding + kErr * (std::fabs(centre) + std::fabs(lambda * xc)) + kTiny;
          for (std::size_t g = 0; g < G0; ++g) z.gu[(g * kRing + slot) * 3 + i] *= lambda;
          rad += kErr * lambda * up(err[i], G0);
        }
        // The pending steps' generators, scaled like the law's (finished: no
        // law, m = 0); each coefficient's rounding is added to the bounded term.
        for (std::size_t k = 0; k < m; ++k) {
          const double c = kp * h[k][i] * lambda;
          z.gu[((pending_first + k) * kRing + slot) * 3 + i] = c;
          rad += kErr * std::fabs(c) + kTiny;
        }
        z.u[slot][i] = centre;
        if (r_ > 0.0 && !b.tracker.finished) {
          add_command_generator(z, slot, i, (Interval(kp) * Interval(r_)).ub() * lambda * (1.0 + kErr), tick_id(i));
        }
        if (rad > 0.0) add_command_generator(z, slot, i, rad, tick_id(3 + i));
      }
    }
  }

  // 2. The commands in force over [t - L_hi, t + dt - L_lo] (the same slots for every branch).
  const double a = (Interval(now_lo_) - Interval(l.latency.ub())).lb();
  const double bnd = ((Interval(now_hi_) + Interval(dt.ub())) - Interval(l.latency.lb())).ub();
  // Entries whose successor was certainly sent before the window's start are never
  // in force again (the window's start only moves forward): dropped, so that the
  // loops over the ring (joins, reductions) see only the live ones.
  while (e_first_ + 1 < e_next_ && t_hi_[(e_first_ + 1) % kRing] <= a) ++e_first_;
  std::vector<std::size_t> window;
  for (std::size_t e = e_first_; e < e_next_; ++e) {
    const std::size_t slot = e % kRing;
    if (t_lo_[slot] > bnd) break;
    if (e + 1 < e_next_ && t_hi_[(e + 1) % kRing] <= a) continue;
    window.push_back(slot);
  }
  const bool unknown = e_next_ == e_first_ || a < t_hi_[e_first_ % kRing];
  PositionBox over{};
  bool first = true;
  for (Branch& b : branches_) {
    const PositionBox o = tick(b, dt, window, unknown);
    for (std::size_t i = 0; i < 3; ++i) over[i] = first ? o[i] : (over[i] | o[i]);
    first = false;
  }
  reduce_all();
  now_lo_ = (Interval(now_lo_) + Interval(dt.lb())).lb();
  now_hi_ = (Interval(now_hi_) + Interval(dt.ub())).ub();
  ++ticks_;
  const PositionBox end = hull();
  for (std::size_t i = 0; i < 3; ++i) over[i] |= end[i];
  return over;
}

PositionBox ZonotopeClosedLoop::tick(Branch& b, const Interval& dt, const std::vector<std::size_t>& window,
                                     bool unknown) {
  const LagVelocityModel& l = model_->lag();
  Zono& z = b.z;
  const std::size_t G = z.size();
  const std::array<double, 3> rw = radius_w(z), rv = radius_v(z);
  // The nominal coefficients, and their enclosures over [dt].
  const Interval dt_pos(std::max(0.0, dt.lb()), dt.ub());
  const double dtm = 0.5 * (dt_pos.lb() + dt_pos.ub());
  std::array<double, 3> e0{}, g0{}, rest0{};
  std::array<Interval, 3> E{}, GG{}, REST{};
  for (std::size_t i = 0; i < 3; ++i) {
    e0[i] = std::exp(-dtm / tau0_[i]);
    g0[i] = tau0_[i] * (1.0 - e0[i]);
    rest0[i] = dtm - g0[i];
    E[i] = exp_enclosure(-(dt_pos / Interval(tau0_[i])));
    GG[i] = Interval(tau0_[i]) * (1.0 - E[i]);
    REST[i] = dt_pos - GG[i];
  }
  // The acting command over the tick, for the velocity's kernel and the position's:
  // u_0 + sum_m Lambda(theta_m) (u_m - u_{m-1}) over the window's commands, theta_m
  // the time after the tick's start at which command m takes over (its send time
  // plus [L]), Lambda the share of the kernel's mass after theta (decreasing in
  // theta: its range from theta's ends). The midpoint of Lambda is kept exactly
  // (linear in the generators), its radius times |u_m - u_{m-1}| is a bounded term.
  std::array<std::vector<double>, 3> agv, agw;
  for (std::size_t i = 0; i < 3; ++i) {
    agv[i].assign(G, 0.0);
    agw[i].assign(G, 0.0);
  }
  std::array<double, 3> acv{}, acw{}, dv{}, dw{};
  std::array<Interval, 3> A{};
  const std::size_t first = window.empty() ? kRing : window.front();
  auto entry_range = [&](std::size_t slot, std::size_t i) {
    double r = 0.0;
    for (std::size_t g = 0; g < G; ++g) r += std::fabs(z.gu[(g * kRing + slot) * 3 + i]);
    return around(z.u[slot][i], up(r, G));
  };
  // A command's private terms: generators that are zero in w and v and, on axis i,
  // non-zero in one window command only (its measurement noise, its saturation
  // residual, a reduction's box of one command). With a window of several
  // commands the acting command is a mean sum_m w_m u_m (w_m >= 0, unit mass), so
  // its private part sum_m w_m p_m lies in [-max_m rho_m, max_m rho_m], rho_m the
  // sum of |coefficients| of command m's private terms: one bounded term, instead
  // of counting each command's private terms in every difference u_m - u_{m-1}
  // (twice each, whatever the state), which grew with the window and made the
  // decomposition lose to the uncorrelated hull below. Sound: the private part is
  // replaced by a bound of it; the rest keeps its symbols.
  std::array<std::vector<char>, 3> priv;
  std::array<double, 3> private_bound{};
  if (window.size() > 1) {
    std::vector<char> in_state(G, 0);
    for (std::size_t g = 0; g < G; ++g) {
      for (std::size_t j = 0; j < 3; ++j) in_state[g] |= (z.gw[j][g] != 0.0 || z.gv[j][g] != 0.0);
    }
    for (std::size_t i = 0; i < 3; ++i) {
      priv[i].assign(G, 0);
      std::vector<double> rho(window.size(), 0.0);
      for (std::size_t g = 0; g < G; ++g) {
        if (in_state[g] || g < kParams) continue;
        std::size_t owner = window.size(), count = 0;
        for (std::size_t m = 0; m < window.size(); ++m) {
          if (z.gu[(g * kRing + window[m]) * 3 + i] != 0.0) {
            owner = m;
            ++count;
          }
        }
        if (count != 1) continue;
        priv[i][g] = 1;
        rho[owner] += std::fabs(z.gu[(g * kRing + window[owner]) * 3 + i]);
      }
      double mx = 0.0;
      for (double x : rho) mx = std::max(mx, x);
      private_bound[i] = up(mx, G);
    }
  }
  auto is_private = [&](std::size_t i, std::size_t g) { return !priv[i].empty() && priv[i][g] != 0; };
  for (std::size_t i = 0; i < 3; ++i) {
    A[i] = first != kRing ? entry_range(first, i) : Interval(0.0);
    if (first != kRing) {
      acv[i] = acw[i] = z.u[first][i];
      for (std::size_t g = 0; g < G; ++g) {
        agv[i][g] = agw[i][g] = is_private(i, g) ? 0.0 : z.gu[(g * kRing + first) * 3 + i];
      }
    }
    dv[i] = dw[i] = private_bound[i];
  }
  for (std::size_t m = 1; m < window.size(); ++m) {
    const std::size_t sm = window[m], sp = window[m - 1];
    const double th_lo = std::max(0.0, ((Interval(t_lo_[sm]) + Interval(l.latency.lb())) - Interval(now_hi_)).lb());
    const double th_hi = std::min(dt_pos.ub(), ((Interval(t_hi_[sm]) + Interval(l.latency.ub())) - Interval(now_lo_)).ub());
    for (std::size_t i = 0; i < 3; ++i) {
      // Command axis i is averaged by the kernels of every axis it drives: x and y
      // both take u_x and u_y through R(psi), each with its own lag, so for i < 2
      // Lambda is the hull over the kernels of x and y (one decomposition then
      // holds for both; with axis i's kernel alone, the x kernel's u_y was
      // averaged with tau_y's weights: an error of (Lambda_x - Lambda_y) times
      // the command's step, found by a sampled flight 3e-13 m outside a point
      // airframe's face after one tick).
      auto lam_v = [&](double th, std::size_t k) {
        if (th >= dt_pos.ub()) return Interval(0.0);
        const Interval rem = dt_pos - Interval(std::max(0.0, th));
        return ((1.0 - exp_enclosure(-(rem / Interval(tau0_[k])))) / (1.0 - E[k])) & Interval(0.0, 1.0);
      };
      auto lam_w = [&](double th, std::size_t k) {
        if (th >= dt_pos.ub()) return Interval(0.0);
        const Interval rem = dt_pos - Interval(std::max(0.0, th));
        const Interval tau(tau0_[k]);
        return ((rem - tau * (1.0 - exp_enclosure(-(rem / tau)))) / REST[k]) & Interval(0.0, 1.0);
      };
      Interval Lv = Interval::empty(), Lw = Interval::empty();
      for (std::size_t k = i < 2 ? 0 : 2; k < (i < 2 ? 2 : 3); ++k) {
        Lv |= th_lo > th_hi ? Interval(0.0, 1.0) : (lam_v(th_hi, k) | lam_v(th_lo, k));
        Lw |= th_lo > th_hi ? Interval(0.0, 1.0) : (lam_w(th_hi, k) | lam_w(th_lo, k));
      }
      if (Lv.is_empty()) Lv = Interval(0.0, 1.0);
      if (Lw.is_empty()) Lw = Interval(0.0, 1.0);
      const double mv = 0.5 * (Lv.lb() + Lv.ub()), mw = 0.5 * (Lw.lb() + Lw.ub());
      const double rvl = std::max(Lv.ub() - mv, mv - Lv.lb()) * (1.0 + kErr);
      const double rwl = std::max(Lw.ub() - mw, mw - Lw.lb()) * (1.0 + kErr);
      double dmag = 0.0, errv = 0.0, errw = 0.0;
      for (std::size_t g = 0; g < G; ++g) {
        const double dgi =
            is_private(i, g) ? 0.0 : z.gu[(g * kRing + sm) * 3 + i] - z.gu[(g * kRing + sp) * 3 + i];
        agv[i][g] += mv * dgi;
        agw[i][g] += mw * dgi;
        dmag += std::fabs(dgi);
        errv += std::fabs(agv[i][g]);
        errw += std::fabs(agw[i][g]);
      }
      const double dc = z.u[sm][i] - z.u[sp][i];
      acv[i] += mv * dc;
      acw[i] += mw * dc;
      const double dm = (up(dmag, G) + std::fabs(dc)) * (1.0 + 4 * kErr);
      // The bounded parts, and every rounding of the accumulations above.
      dv[i] += rvl * dm + kErr * (4.0 * up(errv, G) + std::fabs(acv[i]) + dm) + kTiny;
      dw[i] += rwl * dm + kErr * (4.0 * up(errw, G) + std::fabs(acw[i]) + dm) + kTiny;
      A[i] |= entry_range(sm, i);
    }
  }
  if (unknown) {
    for (std::size_t i = 0; i < 3; ++i) {
      // Before the known commands, any command within +-u_max may be in force.
      const double extra = (Interval(-l.u_max, l.u_max) - A[i]).mag();
      dv[i] += extra;
      dw[i] += extra;
      A[i] |= Interval(-l.u_max, l.u_max);
    }
  }

  // Each kernel's acting command is a mean of the window's commands (positive
  // weights, unit mass), so it is in the hull A of their ranges as well: where that
  // hull is narrower than the decomposition's whole range (after the goal, where
  // each command carries a fresh +-s term, or when the window's commands differ by
  // more than the set's width), the kernel's command is taken as mid(A) +- rad(A),
  // uncorrelated but tighter. Either is an enclosure; hull_factor_ (>= 1) asks
  // for the hull to be that many times narrower before the correlation is given
  // up, since the correlation is what lets the next ticks contract (2 for the
  // monitor and the certificates: kDefaultHullFactor in the header says why).
  for (std::size_t i = 0; i < 3; ++i) {
    double ac = 0.0, ar = 0.0;
    centre_radius(A[i], &ac, &ar);
    auto use_hull_if_tighter = [&](std::vector<double>& ag, double* centre, double* bounded) {
      double sg = 0.0;
      for (std::size_t g = 0; g < G; ++g) sg += std::fabs(ag[g]);
      if (!((Interval(up(sg, G)) + Interval(*bounded)).ub() > hull_factor_ * ar)) return;
      std::fill(ag.begin(), ag.end(), 0.0);
      *centre = ac;
      *bounded = ar;
    };
    use_hull_if_tighter(agv[i], &acv[i], &dv[i]);
    use_hull_if_tighter(agw[i], &acw[i], &dw[i]);
  }
  const Interval cp = cos(l.heading), sp = sin(l.heading);
  // The velocity over the tick and eta, by interval arithmetic over the parameter box.
  std::array<Interval, 3> Vj{}, RA{}, Vinf{};
  RA[0] = cp * A[0] - sp * A[1];
  RA[1] = sp * A[0] + cp * A[1];
  RA[2] = A[2];
  for (std::size_t i = 0; i < 3; ++i) {
    Vj[i] = around(z.v[i], rv[i]);
    Vinf[i] = l.k[i] * RA[i] + l.tau[i] * l.beta_v[i];
  }
  // |R0| times the bounded command parts (the rotation mixes x and y).
  const std::array<double, 3> Rdv{(Interval(std::fabs(c0_)) * Interval(dv[0]) + Interval(std::fabs(s0_)) * Interval(dv[1])).ub(),
                                  (Interval(std::fabs(s0_)) * Interval(dv[0]) + Interval(std::fabs(c0_)) * Interval(dv[1])).ub(),
                                  dv[2]};
  const std::array<double, 3> Rdw{(Interval(std::fabs(c0_)) * Interval(dw[0]) + Interval(std::fabs(s0_)) * Interval(dw[1])).ub(),
                                  (Interval(std::fabs(s0_)) * Interval(dw[0]) + Interval(std::fabs(c0_)) * Interval(dw[1])).ub(),
                                  dw[2]};
  // The spread of each kernel's acting command around acv / acw: its generators
  // and its bounded part.
  std::array<double, 3> spread_v{}, spread_w{};
  for (std::size_t j = 0; j < 3; ++j) {
    double sv = 0.0, sw = 0.0;
    for (std::size_t g = 0; g < G; ++g) {
      sv += std::fabs(agv[j][g]);
      sw += std::fabs(agw[j][g]);
    }
    spread_v[j] = (Interval(up(sv, G)) + Interval(dv[j])).ub();
    spread_w[j] = (Interval(up(sw, G)) + Interval(dw[j])).ub();
  }
  const Interval Psi = around(psi0_, dpsi_);
  const Interval cP = cos(Psi), sP = sin(Psi);
  const Interval cE = cos(Interval(psi0_)), sE = sin(Interval(psi0_));
  // tau0_i eta_i averaged with a kernel whose acting command is ac + (spread) and
  // whose velocity is in V: its part linear in the parameters' symbols (coef,
  // evaluated at a = ac, v = mid V) and a bound of the rest (returned). With
  // h(p) = (k_i / tau_i) (R(psi) ac)_i - v_c / tau_i and p = p0 + D eta (D the
  // radii), the mean value theorem gives tau0_i (h(p) - h(p0)) = sum_j tau0_i
  // dh/dp_j(xi) D_j eta_j for some xi in the parameter box P, so with any
  // double coefficients c_j the rest is at most sum_j |tau0_i J_j(P) D_j - c_j|
  // (J_j(P) an interval enclosure of the partial derivative over P). The other
  // parts are bounded whole: h(p0) against the nominal matrix R0 of doubles,
  // the parameters' whole effect (an interval over P) on the command's spread,
  // and (1/tau - 1/tau0) on the velocity's distance to its centre.
  auto param_effect = [&](std::size_t i, const std::array<double, 3>& ac, const std::array<double, 3>& spread,
                          const Interval& V, std::array<double, kParams>* coef) -> double {
    coef->fill(0.0);
    // The lag enters through its rate theta = 1/tau (constructor): Th is theta's box
    // (theta0 +- dtheta), so h is bilinear in theta and the rest below has no
    // linearisation error in the lag (with tau as the symbol, 1/tau^2 over a +-37 %
    // [tau] made that rest larger than the first-order term itself).
    const Interval K = around(k0_[i], dk_[i]), Th = around(theta0_[i], dtheta_[i]);
    const Interval t0(tau0_[i]), k0(k0_[i]);
    const Interval a0(ac[0]), a1(ac[1]), a2(ac[2]);
    Interval rP, rdP(0.0), rE, rR0;  // r_i(psi) = (R(psi) ac)_i over Psi, its derivative, at psi0, with R0
    Interval m0(0.0), m1(0.0), m2(0.0);  // the row of theta k R(psi) - (k0/tau0) R0 over P
    const Interval KT = K * Th, K0T = k0 / t0;
    double r0 = 0.0, rd0 = 0.0;
    if (i == 0) {
      rP = cP * a0 - sP * a1;
      rdP = -(sP * a0) - cP * a1;
      rE = cE * a0 - sE * a1;
      rR0 = Interval(c0_) * a0 - Interval(s0_) * a1;
      r0 = c0_ * ac[0] - s0_ * ac[1];
      rd0 = -s0_ * ac[0] - c0_ * ac[1];
      m0 = KT * cP - K0T * Interval(c0_);
      m1 = K0T * Interval(s0_) - KT * sP;
    } else if (i == 1) {
      rP = sP * a0 + cP * a1;
      rdP = cP * a0 - sP * a1;
      rE = sE * a0 + cE * a1;
      rR0 = Interval(s0_) * a0 + Interval(c0_) * a1;
      r0 = s0_ * ac[0] + c0_ * ac[1];
      rd0 = c0_ * ac[0] - s0_ * ac[1];
      m0 = KT * sP - K0T * Interval(s0_);
      m1 = KT * cP - K0T * Interval(c0_);
    } else {
      rP = rE = rR0 = a2;
      r0 = ac[2];
      m2 = KT - K0T;
    }
    double vc = 0.0, vr = 0.0;
    centre_radius(V, &vc, &vr);
    // h(p) = theta k r(psi) - theta vc, p = (k, theta, psi) = p0 + D eta with p0 =
    // (k0, theta0, psi0): tau0 dh/dk = tau0 theta r, tau0 dh/dtheta = tau0 (k r - vc),
    // tau0 dh/dpsi = tau0 theta k r'. The coefficients c_j are those at p0 with
    // tau0 theta0 taken as 1 (any doubles would do: the rest bounds the difference).
    const double ck = dk_[i] * r0;
    const double ctau = tau0_[i] * dtheta_[i] * (k0_[i] * r0 - vc);
    const double cpsi = dpsi_ * k0_[i] * rd0;
    const Interval Ak = t0 * Interval(dk_[i]) * Th * rP;
    const Interval Atau = t0 * Interval(dtheta_[i]) * (K * rP - Interval(vc));
    const Interval Apsi = t0 * Interval(dpsi_) * KT * rdP;
    Interval rest = Interval((Ak - Interval(ck)).mag()) + Interval((Atau - Interval(ctau)).mag());
    if (i < 2) rest += Interval((Apsi - Interval(cpsi)).mag());
    // h(p0) against the nominal (k0/tau0) R0 ac - vc/tau0: the matrix of doubles, and
    // theta0 against 1/tau0 (a rounding apart).
    rest += Interval((k0 * (rE - rR0)).mag());
    rest += Interval((t0 * (Interval(theta0_[i]) - Interval(1.0) / t0) * (k0 * rE - Interval(vc))).mag());
    rest += t0 * (Interval(m0.mag()) * Interval(spread[0]) + Interval(m1.mag()) * Interval(spread[1]) +
                  Interval(m2.mag()) * Interval(spread[2]));
    rest += Interval((t0 * (Th - Interval(1.0) / t0)).mag()) * Interval(vr);
    (*coef)[i] = ck;
    (*coef)[3 + i] = ctau;
    if (i < 2) (*coef)[6] = cpsi;
    return rest.ub();
  };
  std::array<std::array<double, kParams>, 3> first_v{}, first_w{};
  PositionBox over{};
  std::array<double, 3> beta_v{}, beta_w{}, cerr_v{}, cerr_w{};
  for (std::size_t i = 0; i < 3; ++i) {
    const Interval vdot = (Vinf[i] - Vj[i]) / l.tau[i];
    const Interval Vt = Vj[i] | (Vj[i] + Interval(0.0, dt_pos.ub()) * vdot);
    // Over the tick: w + [0, dt] hull(v range, v_inf range).
    over[i] = around(z.w[i], rw[i]) + Interval(0.0, dt_pos.ub()) * (Vt | Vinf[i]);
    // tau0 d: its centre into the forcing; its radius, k0 |R0| times the commands'
    // bounded parts and the rest of tau0 eta (param_effect) as generators, through
    // each kernel; eta's first-order part on the parameters' symbols.
    const Interval B = Interval(tau0_[i]) * l.beta_v[i];
    double bc = 0.0, br = 0.0;
    centre_radius(B, &bc, &br);
    const double rest_v = param_effect(i, acv, spread_v, Vt, &first_v[i]);
    const double rest_w = param_effect(i, acw, spread_w, Vt, &first_w[i]);
    beta_v[i] = (Interval(br) + Interval(k0_[i]) * Interval(Rdv[i]) + Interval(rest_v)).ub();
    beta_w[i] = (Interval(br) + Interval(k0_[i]) * Interval(Rdw[i]) + Interval(rest_w)).ub();
    const double rotv = i == 0 ? c0_ * acv[0] - s0_ * acv[1] : (i == 1 ? s0_ * acv[0] + c0_ * acv[1] : acv[2]);
    const double rotw = i == 0 ? c0_ * acw[0] - s0_ * acw[1] : (i == 1 ? s0_ * acw[0] + c0_ * acw[1] : acw[2]);
    const double Fv = k0_[i] * rotv + bc, Fw = k0_[i] * rotw + bc;
    const double ferr_v = kErr * (k0_[i] * (std::fabs(c0_ * acv[0]) + std::fabs(s0_ * acv[1]) + std::fabs(acv[2])) +
                                  std::fabs(bc) + std::fabs(Fv)) + kTiny;
    const double ferr_w = kErr * (k0_[i] * (std::fabs(c0_ * acw[0]) + std::fabs(s0_ * acw[1]) + std::fabs(acw[2])) +
                                  std::fabs(bc) + std::fabs(Fw)) + kTiny;
    const double v1 = e0[i] * z.v[i] + (1.0 - e0[i]) * Fv;
    const double w1 = z.w[i] + g0[i] * z.v[i] + rest0[i] * Fw;
    cerr_v[i] = kErr * (std::fabs(e0[i] * z.v[i]) + std::fabs((1.0 - e0[i]) * Fv) + std::fabs(v1)) +
                (E[i] - e0[i]).mag() * (std::fabs(z.v[i]) + std::fabs(Fv)) + ferr_v + kTiny;
    cerr_w[i] = kErr * (std::fabs(z.w[i]) + std::fabs(g0[i] * z.v[i]) + std::fabs(rest0[i] * Fw) + std::fabs(w1)) +
                (GG[i] - g0[i]).mag() * std::fabs(z.v[i]) + (REST[i] - rest0[i]).mag() * std::fabs(Fw) +
                rest0[i] * ferr_w + kTiny;
    z.v[i] = v1;
    z.w[i] = w1;
  }
  // The generators: v+ = e v + (1 - e) F_v, w+ = w + g v + (dt - g) F_w, F = k0 R0 a
  // with each kernel's acting command.
  std::array<double, 3> err_v{}, err_w{};
  for (std::size_t g = 0; g < G; ++g) {
    const std::array<double, 3> rv3{c0_ * agv[0][g] - s0_ * agv[1][g], s0_ * agv[0][g] + c0_ * agv[1][g], agv[2][g]};
    const std::array<double, 3> rw3{c0_ * agw[0][g] - s0_ * agw[1][g], s0_ * agw[0][g] + c0_ * agw[1][g], agw[2][g]};
    const std::array<double, 3> mv3{std::fabs(c0_ * agv[0][g]) + std::fabs(s0_ * agv[1][g]),
                                    std::fabs(s0_ * agv[0][g]) + std::fabs(c0_ * agv[1][g]), std::fabs(agv[2][g])};
    const std::array<double, 3> mw3{std::fabs(c0_ * agw[0][g]) + std::fabs(s0_ * agw[1][g]),
                                    std::fabs(s0_ * agw[0][g]) + std::fabs(c0_ * agw[1][g]), std::fabs(agw[2][g])};
    for (std::size_t i = 0; i < 3; ++i) {
      const double Fv = k0_[i] * rv3[i], Fw = k0_[i] * rw3[i];
      const double v = z.gv[i][g], w = z.gw[i][g];
      const double v1 = e0[i] * v + (1.0 - e0[i]) * Fv;
      const double w1 = w + g0[i] * v + rest0[i] * Fw;
      err_v[i] += kErr * (std::fabs(e0[i] * v) + std::fabs((1.0 - e0[i]) * Fv) + std::fabs(v1) + k0_[i] * mv3[i] +
                          std::fabs(Fv)) +
                  (E[i] - e0[i]).mag() * (std::fabs(v) + std::fabs(Fv));
      err_w[i] += kErr * (std::fabs(w) + std::fabs(g0[i] * v) + std::fabs(rest0[i] * Fw) + std::fabs(w1) +
                          rest0[i] * (k0_[i] * mw3[i] + std::fabs(Fw))) +
                  (GG[i] - g0[i]).mag() * std::fabs(v) + (REST[i] - rest0[i]).mag() * std::fabs(Fw);
      z.gv[i][g] = v1;
      z.gw[i][g] = w1;
    }
  }
  // The parameters' symbols (generators 0 .. kParams - 1): eta's first-order part
  // through the two kernels, with its rounding and the kernels' enclosure errors.
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < kParams; ++j) {
      const double cv = first_v[i][j], cw = first_w[i][j];
      if (cv == 0.0 && cw == 0.0) continue;
      const double dv1 = (1.0 - e0[i]) * cv, dw1 = rest0[i] * cw;
      z.gv[i][j] += dv1;
      z.gw[i][j] += dw1;
      err_v[i] += kErr * (std::fabs(dv1) + std::fabs(cv) + std::fabs(z.gv[i][j])) + (E[i] - e0[i]).mag() * std::fabs(cv);
      err_w[i] += kErr * (std::fabs(dw1) + std::fabs(cw) + std::fabs(z.gw[i][j])) +
                  (REST[i] - rest0[i]).mag() * std::fabs(cw);
    }
  }
  // The fresh generators: beta through its two kernels, plus every error bound
  // (same coordinate: one radius, the sum).
  for (std::size_t i = 0; i < 3; ++i) {
    std::array<double, 3> c{0, 0, 0};
    c[i] = ((1.0 - E[i]) * Interval(beta_v[i])).ub() + up(err_v[i], G) + cerr_v[i];
    if (c[i] > 0.0) add_generator(z, {0, 0, 0}, c, tick_id(6 + i));
    c[i] = (REST[i] * Interval(beta_w[i])).ub() + up(err_w[i], G) + cerr_w[i];
    if (c[i] > 0.0) add_generator(z, c, {0, 0, 0}, tick_id(9 + i));
  }
  return over;
}

namespace {
// The box c +- r, outward (r is already rounded up).
std::array<Interval, 3> box_of(const std::array<double, 3>& c, const std::array<double, 3>& r) noexcept {
  return {around(c[0], r[0]), around(c[1], r[1]), around(c[2], r[2])};
}
}  // namespace

PositionBox ZonotopeClosedLoop::position_range(std::size_t b) const {
  const Zono& z = branches_.at(b).z;
  return box_of(z.w, radius_w(z));
}

IntervalVector3 ZonotopeClosedLoop::velocity_range(std::size_t b) const {
  const Zono& z = branches_.at(b).z;
  return box_of(z.v, radius_v(z));
}

PositionBox ZonotopeClosedLoop::hull() const {
  PositionBox h{};
  bool first = true;
  for (const Branch& b : branches_) {
    const std::array<double, 3> rw = radius_w(b.z);
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval x = around(b.z.w[i], rw[i]);
      h[i] = first ? x : (h[i] | x);
    }
    first = false;
  }
  return h;
}

}  // namespace tubewatch
