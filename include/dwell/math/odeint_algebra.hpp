#pragma once
/// A Boost.Odeint algebra for the fixed-capacity Vec (vector.hpp).
///
/// odeint's steppers express every stage as an element-wise operation
/// (scale_sum of the stages) applied through an "algebra". With
/// vector_space_algebra each operation becomes an Eigen expression on a
/// runtime-sized vector, whose set-up (size checks, vectorised loop with
/// alignment peeling) dominates at n <= 6. VecLoopAlgebra applies the same
/// operations entry by entry in a plain loop: the same arithmetic in the same
/// order (bit-identical results), at a fraction of the instructions. Used by
/// the estimator's RK4 (estimation) and the simulator's plant (sim).

#include <algorithm>
#include <cmath>

#include "dwell/math/vector.hpp"

namespace dwell::math {

struct VecLoopAlgebra {
  template <class S1, class Op>
  static void for_each1(S1& s1, Op op) {
    ForEachEntry(s1.size(), [&](Eigen::Index i) { op(s1[i]); });
  }
  template <class S1, class S2, class Op>
  static void for_each2(S1& s1, S2& s2, Op op) {
    ForEachEntry(s1.size(), [&](Eigen::Index i) { op(s1[i], s2[i]); });
  }
  template <class S1, class S2, class S3, class Op>
  static void for_each3(S1& s1, S2& s2, S3& s3, Op op) {
    ForEachEntry(s1.size(), [&](Eigen::Index i) { op(s1[i], s2[i], s3[i]); });
  }
  template <class S1, class S2, class S3, class S4, class Op>
  static void for_each4(S1& s1, S2& s2, S3& s3, S4& s4, Op op) {
    ForEachEntry(s1.size(), [&](Eigen::Index i) { op(s1[i], s2[i], s3[i], s4[i]); });
  }
  template <class S1, class S2, class S3, class S4, class S5, class Op>
  static void for_each5(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, Op op) {
    ForEachEntry(s1.size(), [&](Eigen::Index i) { op(s1[i], s2[i], s3[i], s4[i], s5[i]); });
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class Op>
  static void for_each6(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, Op op) {
    ForEachEntry(s1.size(), [&](Eigen::Index i) { op(s1[i], s2[i], s3[i], s4[i], s5[i], s6[i]); });
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class Op>
  static void for_each7(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, Op op) {
    ForEachEntry(s1.size(), [&](Eigen::Index i) { op(s1[i], s2[i], s3[i], s4[i], s5[i], s6[i], s7[i]); });
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class S8, class Op>
  static void for_each8(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, S8& s8, Op op) {
    ForEachEntry(s1.size(), [&](Eigen::Index i) { op(s1[i], s2[i], s3[i], s4[i], s5[i], s6[i], s7[i], s8[i]); });
  }
  /// max_i |s_i|: the error norm of odeint's controlled steppers.
  template <class S>
  static double norm_inf(const S& s) {
    double m = 0.0;
    ForEachEntry(s.size(), [&](Eigen::Index i) { m = std::max(m, std::abs(s[i])); });
    return m;
  }
};

}  // namespace dwell::math
