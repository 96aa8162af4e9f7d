#pragma once
/// State vectors and matrices with a fixed capacity: dynamic size up to
/// kMaxStateDim, storage inline, so the per-tick code never touches the heap.
///
/// Use Vec/Mat for states, estimates, commands and gains everywhere in dwell.
/// Not for large data (time series): those are std::vector in the recorder.

#include <Eigen/Core>
#include <algorithm>

namespace dwell {

/// Largest state dimension dwell handles (x, y, z, yaw and two spare).
inline constexpr int kMaxStateDim = 6;

using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStateDim, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxStateDim, kMaxStateDim>;

/// dst = src, for per-tick code: the same values as Eigen's assignment, which
/// for a runtime size first sets up a vectorised loop and so costs about twice
/// as much as copying the n <= kMaxStateDim doubles (~40 instructions against
/// ~20 at n = 3). dst may be src.
inline void CopyVec(const Vec& src, Vec& dst) {
  dst.resize(src.size());
  std::copy_n(src.data(), src.size(), dst.data());
}

}  // namespace dwell
