#pragma once
/// State vectors and matrices with a fixed capacity: dynamic size up to
/// kMaxStateDim, storage inline, so the per-tick code never touches the heap.
///
/// Use Vec/Mat for states, estimates, commands and gains everywhere in dwell.
/// Not for large data (time series): those are std::vector in the recorder.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>

namespace dwell {

/// Largest state dimension dwell handles (x, y, z, yaw and two spare).
inline constexpr int kMaxStateDim = 6;

using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStateDim, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxStateDim, kMaxStateDim>;

/// body(i) for i = 0, ..., n − 1 (n <= kMaxStateDim), for per-tick loops over a
/// Vec's entries. The bound kMaxStateDim lets GCC unroll the loop completely
/// into straight-line code with one compare per entry; a plain `i < n` loop is
/// vectorised instead, with a scalar remainder and run-time alias checks,
/// which at n = 3 cost more than the arithmetic (~45 instructions against ~25
/// for a 3-vector blend). The same operations in the same order.
template <class Body>
inline void ForEachEntry(Eigen::Index n, Body&& body) {
  for (Eigen::Index i = 0; i < kMaxStateDim; ++i) {
    if (i >= n) break;
    body(i);
  }
}

/// dst = src for per-tick code: the same values as Eigen's assignment, which
/// for a runtime size sets up a vectorised loop or calls memmove (~25-40
/// instructions at n = 3). Both storages are kMaxStateDim doubles inline, so
/// copying all of them (the entries past n are never read as values) is a
/// few branch-free vector moves, against a compare per entry for a loop to n.
/// dst may be src.
inline void CopyVec(const Vec& src, Vec& dst) {
  static_assert(Vec::MaxSizeAtCompileTime == kMaxStateDim);
  dst.resize(src.size());
  if (&src != &dst) std::memcpy(dst.data(), src.data(), sizeof(double) * kMaxStateDim);
}

/// ‖a − b‖ (a and b of the same size), without a temporary vector.
inline double Distance(const Vec& a, const Vec& b) {
  double squared = 0.0;
  ForEachEntry(a.size(), [&](Eigen::Index i) {
    const double d = a[i] - b[i];
    squared += d * d;
  });
  return std::sqrt(squared);
}

/// v = 0 ∈ R^n, as v.setZero(n) without Eigen's run-time-size set-up.
inline void ZeroEntries(Eigen::Index n, Vec& v) {
  v.resize(n);
  double* x = v.data();
  ForEachEntry(n, [&](Eigen::Index i) { x[i] = 0.0; });
}

/// Whether every entry is finite: Vec::allFinite() without Eigen's run-time-size set-up.
inline bool AllFiniteEntries(const Vec& v) {
  bool finite = true;
  const double* x = v.data();
  ForEachEntry(v.size(), [&](Eigen::Index i) { finite = finite && std::isfinite(x[i]); });
  return finite;
}

}  // namespace dwell
