#pragma once
/// The observer's robustifying term v_r(ẽ), ẽ = x − x̂ (3-4)/(4-3).
///
/// Two forms, both driving ẽ to zero while feedback is available:
/// - sliding mode  v_r = K ẽ + d̄ sgn(ẽ)   (3-6) with K = k2, (4-19) with K = k_ẽ;
///   exponential decay at rate k̲ − c in ‖ẽ‖ (c the model's Lipschitz constant),
///   exact in continuous time. Sampled once per tick it chatters in a band of
///   order d̄·T around zero.
/// - high gain     v_r = (K + d̄²/ε I) ẽ   (footnote 1 of ch. 3): continuous,
///   no chattering, but only ultimately bounded: ‖ẽ‖² → ε/(4(k̲ − c)).
///
/// Use it inside an observer update (update_laws.hpp, estimator.hpp). Not a
/// controller term: (3-10) subtracts the v_r the observer used, it does not
/// compute its own.
///
/// The object is immutable; Compute is allocation-free and never throws.

#include <optional>
#include <string_view>

#include "dwell/math/vector.hpp"

namespace dwell::estimation {

/// Componentwise sign, sgn(0) = 0 (and 0 for NaN). out may alias x. Used in (3-6), (4-19).
void Sgn(const Vec& x, Vec& out);

enum class RobustifyingForm {
  kSlidingMode,  ///< K ẽ + d̄ sgn(ẽ), (3-6)/(4-19); string "sliding_mode"
  kHighGain,     ///< (K + d̄²/ε I) ẽ, footnote 1 of ch. 3; string "high_gain"
};
std::string_view ToString(RobustifyingForm form);
/// Parses "sliding_mode" | "high_gain"; false (and *form untouched) otherwise.
bool ParseRobustifyingForm(std::string_view text, RobustifyingForm* form);

class RobustifyingTerm {
 public:
  /// v_r = K ẽ + d̄ sgn(ẽ); (3-6), (4-19). K symmetric positive definite (n×n,
  /// 1 <= n <= kMaxStateDim), d̄ >= 0 the norm bound of the disturbance.
  /// Throws dwell::InvalidParameter (a std::invalid_argument) otherwise.
  static RobustifyingTerm SlidingMode(const Mat& gain, double d_bar);
  /// As above with K = k I_dim, k > 0.
  static RobustifyingTerm SlidingMode(int dim, double gain, double d_bar);

  /// v_r = (K + d̄²/ε I) ẽ; footnote 1 of ch. 3. ε > 0 is the design parameter.
  static RobustifyingTerm HighGain(const Mat& gain, double d_bar, double epsilon);
  /// As above with K = k I_dim, k > 0.
  static RobustifyingTerm HighGain(int dim, double gain, double d_bar, double epsilon);

  /// v_r(ẽ), written into v_r (resized to dim()). e_tilde has dim() rows; v_r may alias it.
  void Compute(const Vec& e_tilde, Vec& v_r) const;

  RobustifyingForm form() const { return form_; }
  int dim() const { return static_cast<int>(gain_.rows()); }
  /// K (k2 of (3-6), k_ẽ of (4-19)).
  const Mat& gain() const { return gain_; }
  /// The linear part actually applied: K for sliding mode, K + d̄²/ε I for high gain.
  const Mat& effective_gain() const { return effective_gain_; }
  double d_bar() const { return d_bar_; }
  /// ε of the high-gain form; 0 for sliding mode.
  double epsilon() const { return epsilon_; }
  /// k̲, the minimum eigenvalue of K: the observer decays at λ_ẽ = k̲ − c (3-19), (4-13).
  double min_gain_eigenvalue() const { return min_gain_eigenvalue_; }
  /// Largest eigenvalue of effective_gain(). With the term held over a tick of
  /// period T (zero-order hold), the linear part is stable only for T < 2/this
  /// and non-oscillating for T < 1/this (f = 0).
  double max_effective_gain_eigenvalue() const { return max_effective_eigenvalue_; }

 private:
  RobustifyingTerm(RobustifyingForm form, const Mat& gain, double d_bar, double epsilon, double min_eigenvalue);

  RobustifyingForm form_;
  Mat gain_;
  Mat effective_gain_;
  /// k when effective_gain_ = k I (found once, at construction): Compute skips the matrix product.
  std::optional<double> scalar_effective_gain_;
  double d_bar_;
  double epsilon_;
  double min_gain_eigenvalue_;
  double max_effective_eigenvalue_;
};

}  // namespace dwell::estimation
