#pragma once
// SmallList<T, N>: a contiguous list of trivially copyable T that keeps up to N
// elements inside the object and only goes to the heap beyond (a small-buffer
// optimisation). The term lists of AffineForm and QuadraticForm.
//
// Why a hand-made container: the validated integrator evaluates Runge-Kutta
// formulas on affine and quadratic forms in its hot loop, and a 3-D or 6-D state
// carries a handful of symbols per component. A std::vector would allocate for
// every temporary (measured in bench/bench_affine.cpp, BM_AffineTermListCopy
// against std::vector). The elements are trivially copyable, so copies are plain
// memcpy. The list keeps no invariant on its content: the forms keep theirs.
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <new>
#include <span>
#include <type_traits>

namespace tubewatch {

/// A contiguous list of trivially copyable T with an inline buffer of N: no heap
/// while it holds at most N elements (see the file comment).
template <class T, std::size_t N>
class SmallList {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  static constexpr std::size_t kInline = N;  ///< elements held without the heap

  SmallList() noexcept = default;
  SmallList(const SmallList& o) { assign(o.data(), o.size_); }
  SmallList(SmallList&& o) noexcept { steal(o); }
  SmallList& operator=(const SmallList& o) {
    if (this != &o) assign(o.data(), o.size_);
    return *this;
  }
  SmallList& operator=(SmallList&& o) noexcept {
    if (this != &o) {
      release();
      steal(o);
    }
    return *this;
  }
  ~SmallList() { release(); }

  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  std::size_t capacity() const noexcept { return heap_ ? cap_ : N; }
  T* data() noexcept { return heap_ ? heap_ : inline_; }
  const T* data() const noexcept { return heap_ ? heap_ : inline_; }
  T* begin() noexcept { return data(); }
  T* end() noexcept { return data() + size_; }
  const T* begin() const noexcept { return data(); }
  const T* end() const noexcept { return data() + size_; }
  T& operator[](std::size_t i) noexcept { return data()[i]; }
  const T& operator[](std::size_t i) const noexcept { return data()[i]; }
  std::span<const T> span() const noexcept { return {data(), size_}; }
  void clear() noexcept { size_ = 0; }
  void reserve(std::size_t n) {
    if (n <= capacity()) return;
    std::size_t cap = std::max(capacity() * 2, n);
    auto* p = static_cast<T*>(::operator new(cap * sizeof(T)));
    if (size_ != 0) std::memcpy(static_cast<void*>(p), data(), size_ * sizeof(T));
    if (heap_) ::operator delete(heap_);
    heap_ = p;
    cap_ = cap;
  }
  void set_size(std::size_t n) noexcept { size_ = n; }
  void push_back(const T& t) {
    if (size_ == capacity()) reserve(size_ + 1);
    data()[size_++] = t;
  }

 private:
  void assign(const T* src, std::size_t n) {
    size_ = 0;
    reserve(n);
    if (n != 0) std::memcpy(static_cast<void*>(data()), src, n * sizeof(T));
    size_ = n;
  }
  void steal(SmallList& o) noexcept {
    if (o.heap_) {
      heap_ = o.heap_;
      cap_ = o.cap_;
      o.heap_ = nullptr;
      o.cap_ = 0;
    } else {
      heap_ = nullptr;
      cap_ = 0;
      if (o.size_ != 0) std::memcpy(static_cast<void*>(inline_), o.inline_, o.size_ * sizeof(T));
    }
    size_ = o.size_;
    o.size_ = 0;
  }
  void release() noexcept {
    if (heap_) ::operator delete(heap_);
    heap_ = nullptr;
    cap_ = 0;
  }
  T* heap_ = nullptr;
  std::size_t size_ = 0;
  std::size_t cap_ = 0;
  T inline_[N];
};

}  // namespace tubewatch
