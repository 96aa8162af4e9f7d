#pragma once
/// Chapter 4's example controller (§4.5) for ẋ = f(x, t) + v + d (3-1), driving
/// the agent onto the auxiliary trajectory x_σ:
///
///   v(x_p, t) = ẋ_σ − (k + (d̄²/ε) I)(x_p − x_σ) − f(x_p, t),      (4-17)
///
/// where only the input switches: x_p = x while x is measured (p = a) and
/// x_p = x̂ while it is not (p = u). With the true state it gives
/// ė = −(k + d̄²/ε I) e + d, so ‖e‖ decays at λ_s = k̲ (4-7) down to the
/// ultimate bound √(ε/(4λ_s)) (§4.5); with the predictor (4-18) p = u it gives
/// ê̇ = −(k + d̄²/ε I) ê (4-8).
///
/// Use for the chapter 4 framework (observer or reset map). For chapter 3's
/// estimate-only design see HolonomicTrackingController.
///
/// Immutable; Compute is allocation-free and never throws (unless the model's
/// Evaluate does).

#include <memory>
#include <optional>

#include "dwell/math/vector.hpp"
#include "dwell/models/drift.hpp"

namespace dwell::control {

/// x_p of (4-17): the measured state when there is one (p = a), else x̂ (p = u).
inline const Vec& SelectControllerInput(const std::optional<Vec>& measured_state, const Vec& x_hat) {
  return measured_state ? *measured_state : x_hat;
}

class GeneralizedTrackingController {
 public:
  /// `model` is the drift f the agent assumes; k (n×n, n = model dim) symmetric
  /// positive definite; d̄ >= 0 the disturbance bound; ε > 0 the design
  /// parameter. Throws dwell::InvalidParameter otherwise.
  GeneralizedTrackingController(std::shared_ptr<const models::Drift> model, const Mat& k, double d_bar,
                                double epsilon);
  /// k = k I_n, k > 0.
  GeneralizedTrackingController(std::shared_ptr<const models::Drift> model, double k, double d_bar, double epsilon);

  /// v(x_p, t_s) by (4-17). x_p, x_sigma, x_sigma_dot (ẋ_σ): dim n; v (dim n)
  /// is written after all inputs are read, so it may alias any of them.
  void Compute(double t_s, const Vec& x_p, const Vec& x_sigma, const Vec& x_sigma_dot, Vec& v) const;
  /// As Compute, with f_x_p = f(x_p, t_s) (dim n) evaluated by the caller, who can reuse it.
  void ComputeWithDrift(const Vec& f_x_p, const Vec& x_p, const Vec& x_sigma, const Vec& x_sigma_dot, Vec& v) const;

  int dim() const { return static_cast<int>(k_.rows()); }
  const Mat& k() const { return k_; }
  /// k + (d̄²/ε) I, the gain (4-17) applies to x_p − x_σ.
  const Mat& effective_gain() const { return effective_gain_; }
  double d_bar() const { return d_bar_; }
  double epsilon() const { return epsilon_; }
  /// λ_s = k̲, the minimum eigenvalue of k (§4.5, (4-7)-(4-8)).
  double lambda_s() const { return lambda_s_; }
  /// √(ε/(4λ_s)): ‖e‖ decays exponentially while above it (§4.5); ê_T must exceed it.
  double ultimate_bound() const;
  const models::Drift& model() const { return *model_; }

 private:
  std::shared_ptr<const models::Drift> model_;
  Mat k_;
  Mat effective_gain_;
  double d_bar_;
  double epsilon_;
  double lambda_s_;
  std::optional<double> scalar_gain_;  ///< g when effective_gain_ = g I (found at construction)
};

}  // namespace dwell::control
