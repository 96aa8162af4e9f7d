#pragma once
/// Tracking controller of chapter 3 for a holonomic agent ẋ = f(x, t) + v + d (3-1),
/// driving the estimate x̂ onto the switching trajectory x̄_d:
///
///   v = ẋ̄_d − f(x̂, t) − k1 e1 − v_r,   p = a,
///   v = ẋ̄_d − f(x̂, t) − k1 e1,         p = u,          (3-10)
///
/// with e1 = x̂ − x̄_d (3-3) and v_r the observer's robustifying term (3-6) over
/// the same tick. Combined with the observer (3-5) / predictor (3-7) it gives
/// ė1 = −k1 e1 for all p (3-11): the controller cancels exactly the v_r the
/// observer adds, so the v_r passed here must be the one the estimator applies
/// (EstimatorState::v_r).
///
/// Use for chapter 3's design, where the controller only ever sees x̂. For the
/// chapter 4 design, which feeds x itself back while it is measured, use
/// GeneralizedTrackingController (generalized_tracking.hpp).
///
/// Immutable; Compute is allocation-free and never throws (unless the model's
/// Evaluate does).

#include <memory>
#include <optional>

#include "dwell/math/vector.hpp"
#include "dwell/models/drift.hpp"

namespace dwell::control {

/// e1 = x̂ − x̄_d, the estimate tracking error; (3-3).
void EstimateTrackingError(const Vec& x_hat, const Vec& x_bar_d, Vec& e1);

class HolonomicTrackingController {
 public:
  /// `model` is the drift f the agent assumes; k1 (n×n, n = model dim)
  /// symmetric positive definite. Throws dwell::InvalidParameter otherwise.
  HolonomicTrackingController(std::shared_ptr<const models::Drift> model, const Mat& k1);
  /// k1 = k I_n, k > 0.
  HolonomicTrackingController(std::shared_ptr<const models::Drift> model, double k1);

  /// v by (3-10) at time t_s. x_hat, x_bar_d, x_bar_d_dot (ẋ̄_d): dim n.
  /// v_r: the observer's robustifying term when p = a, nullptr when p = u.
  /// v (dim n) is written after all inputs are read, so it may alias any of them.
  void Compute(double t_s, const Vec& x_hat, const Vec& x_bar_d, const Vec& x_bar_d_dot, const Vec* v_r,
               Vec& v) const;
  /// As Compute, with f_x_hat = f(x̂, t_s) (dim n) evaluated by the caller, who
  /// can reuse it (the estimator's next RK4 step starts from the same f(x̂, t)).
  void ComputeWithDrift(const Vec& f_x_hat, const Vec& x_hat, const Vec& x_bar_d, const Vec& x_bar_d_dot,
                        const Vec* v_r, Vec& v) const;

  int dim() const { return static_cast<int>(k1_.rows()); }
  const Mat& k1() const { return k1_; }
  /// k̲1, the minimum eigenvalue of k1: the rate of (3-18).
  double k1_min_eigenvalue() const { return k1_min_eigenvalue_; }
  const models::Drift& model() const { return *model_; }

 private:
  std::shared_ptr<const models::Drift> model_;
  Mat k1_;
  double k1_min_eigenvalue_;
  std::optional<double> scalar_k1_;  ///< k when k1 = k I (found at construction): no matrix product per tick
};

}  // namespace dwell::control
