#pragma once
/// State vectors and matrices with a fixed capacity: dynamic size up to
/// kMaxStateDim, storage inline, so the per-tick code never touches the heap.
///
/// Use Vec/Mat for states, estimates, commands and gains everywhere in dwell.
/// Not for large data (time series): those are std::vector in the recorder.

#include <Eigen/Core>

namespace dwell {

/// Largest state dimension dwell handles (x, y, z, yaw and two spare).
inline constexpr int kMaxStateDim = 6;

using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStateDim, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxStateDim, kMaxStateDim>;

}  // namespace dwell
