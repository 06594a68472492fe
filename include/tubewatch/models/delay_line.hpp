#pragma once
// DelayLine: the commands sent to the drone over the recent past, for a model
// whose command acts [L] seconds after it is sent (uncertain_model.hpp, the
// drone model). A closed-loop tube keeps one per way point branch: the
// commands sent before the tube started (known: the log's, or the online
// monitor's), then the PI law's command boxes of the tube's own ticks.
//
// Each entry i is a command box u_i sent at a time known to lie in
// [t_lo_i, t_hi_i]; it is the command in force from its send time until the
// next entry's send time (the newest entry: until further notice). acting(a, b)
// encloses every command in force at some time of [a, b]: the hull of the
// entries whose period of force [t_lo_i, t_hi_{i+1}) (widened to the
// uncertainty of both send times) meets [a, b], and, when a precedes the oldest
// entry's send time, any command with |u_j| <= u_max (nothing is known before).
// Widening a period or the window only adds commands to the hull: sound.
//
// Storage is fixed (kCapacity entries, no allocation): push() forgets the
// oldest entry once the next one is in force for every time >= `keep_after`
// (the caller's earliest window start from then on), and when full it forgets
// the oldest anyway; a window before the (new) oldest entry then gets the
// a priori box: still sound, only wider.
#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <span>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

/// A command box and the time it was sent (s).
struct SentCommand {
  double t = 0.0;
  IntervalVector3 u{};
};

class DelayLine {
 public:
  static constexpr std::size_t kCapacity = 48;

  DelayLine() = default;
  // Copies carry the live entries only (a closed-loop tube copies its branches'
  // lines at every way point switch and merge; the array is 3 KB, the live part
  // a fraction of it), re-based at slot 0: the same logical entries in the same
  // order, so every query answers as on the original.
  DelayLine(const DelayLine& o) noexcept { assign(o); }
  DelayLine& operator=(const DelayLine& o) noexcept {
    if (this != &o) assign(o);
    return *this;
  }

  void clear() noexcept { head_ = size_ = 0; }
  std::size_t size() const noexcept { return size_; }
  /// The send time's upper bound of the newest entry (-inf when empty).
  double newest_t_hi() const noexcept {
    return size_ == 0 ? -std::numeric_limits<double>::infinity() : at(size_ - 1).t_hi;
  }

  /// Appends a command sent at a time in [t_lo, t_hi] (not before the newest
  /// entry's), forgetting entries no window from keep_after on can need.
  void push(double t_lo, double t_hi, const IntervalVector3& u, double keep_after) noexcept {
    // Entry 0 is needed while entry 1 may not yet be in force at keep_after.
    std::size_t drop = 0;
    while (drop + 1 < size_ && at(drop + 1).t_hi <= keep_after) ++drop;
    if (size_ - drop == kCapacity) ++drop;
    // A ring: forgetting the oldest entries moves the head, not the entries
    // (a shift of the array at every tick was a tenth of the drone model's tick).
    head_ = wrap(head_ + drop);
    size_ -= drop;
    slot(size_) = {t_lo, t_hi, u};
    ++size_;
  }

  /// The hull of the commands in force at some time of [a, b] (a <= b), with
  /// [-u_max, u_max] on every axis when a may precede the oldest entry.
  IntervalVector3 acting(double a, double b, double u_max) const noexcept {
    IntervalVector3 h{Interval::empty(), Interval::empty(), Interval::empty()};
    if (size_ == 0 || a < at(0).t_hi) {
      const Interval any(-u_max, u_max);
      h = {any, any, any};
      if (size_ == 0) return h;
    }
    for (std::size_t i = 0; i < size_; ++i) {
      const Entry& e = at(i);
      if (e.t_lo > b) break;
      const bool ended_before = i + 1 < size_ && at(i + 1).t_lo <= a && at(i + 1).t_hi <= a;
      if (ended_before) continue;
      for (std::size_t k = 0; k < 3; ++k) h[k] |= e.u[k];
    }
    return h;
  }

  /// Copies the entries, oldest first, as commands sent at their lower time bound
  /// (exact for lines filled from exact times), into `out`; returns how many (at
  /// most out.size()).
  std::size_t export_to(std::span<SentCommand> out) const noexcept {
    const std::size_t n = std::min(out.size(), size_);
    for (std::size_t i = 0; i < n; ++i) out[i] = {at(size_ - n + i).t_lo, at(size_ - n + i).u};
    return n;
  }

  /// Slot-by-slot hull with a line of the same send times (two branches of one
  /// tube push at the same ticks). Returns false, changing nothing, when the
  /// times differ.
  bool hull_with(const DelayLine& o) noexcept {
    if (o.size_ != size_) return false;
    for (std::size_t i = 0; i < size_; ++i) {
      if (!(at(i).t_lo == o.at(i).t_lo && at(i).t_hi == o.at(i).t_hi)) return false;
    }
    for (std::size_t i = 0; i < size_; ++i) {
      for (std::size_t k = 0; k < 3; ++k) slot(i).u[k] |= o.at(i).u[k];
    }
    return true;
  }

 private:
  struct Entry {
    double t_lo = 0.0, t_hi = 0.0;
    IntervalVector3 u{};
  };
  static constexpr std::size_t wrap(std::size_t i) noexcept { return i >= kCapacity ? i - kCapacity : i; }
  // Logical entry i (0: the oldest), i < kCapacity.
  const Entry& at(std::size_t i) const noexcept { return e_[wrap(head_ + i)]; }
  Entry& slot(std::size_t i) noexcept { return e_[wrap(head_ + i)]; }
  void assign(const DelayLine& o) noexcept {
    for (std::size_t i = 0; i < o.size_; ++i) e_[i] = o.at(i);
    head_ = 0;
    size_ = o.size_;
  }
  std::array<Entry, kCapacity> e_{};
  std::size_t head_ = 0;  // slot of the oldest entry
  std::size_t size_ = 0;
};

}  // namespace tubewatch
