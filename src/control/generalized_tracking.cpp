#include "dwell/control/generalized_tracking.hpp"

#include <cmath>
#include <utility>

#include "dwell/math/validate.hpp"

namespace dwell::control {
namespace {

constexpr std::string_view kWhere = "generalized tracking controller (4-17)";

std::shared_ptr<const models::Drift> RequireModel(std::shared_ptr<const models::Drift> model) {
  if (!model) detail::Fail(kWhere, "model", "null", "a drift model");
  detail::RequireDimension(kWhere, "model.dim", model->dim());
  return model;
}

}  // namespace

GeneralizedTrackingController::GeneralizedTrackingController(std::shared_ptr<const models::Drift> model,
                                                             const Mat& k, double d_bar, double epsilon)
    : model_(RequireModel(std::move(model))), k_(k), effective_gain_(k), d_bar_(d_bar), epsilon_(epsilon),
      lambda_s_(0.0) {
  lambda_s_ = detail::RequireSymmetricPositiveDefinite(kWhere, "k", k_, model_->dim()).min;  // λ_s = k̲ (§4.5)
  detail::RequireNonNegative(kWhere, "d_bar", d_bar_);
  detail::RequirePositive(kWhere, "epsilon", epsilon_);
  effective_gain_.diagonal().array() += d_bar_ * d_bar_ / epsilon_;  // (4-17): k + (d̄²/ε) I_n
  scalar_gain_ = detail::ScalarOf(effective_gain_);
}

GeneralizedTrackingController::GeneralizedTrackingController(std::shared_ptr<const models::Drift> model, double k,
                                                             double d_bar, double epsilon)
    : GeneralizedTrackingController(model, detail::ScalarGain(kWhere, "k", RequireModel(model)->dim(), k), d_bar,
                                    epsilon) {}

double GeneralizedTrackingController::ultimate_bound() const {
  return std::sqrt(epsilon_ / (4.0 * lambda_s_));  // §4.5: ‖e‖ decays while > √(ε/(4λ_s))
}

void GeneralizedTrackingController::Compute(double t_s, const Vec& x_p, const Vec& x_sigma, const Vec& x_sigma_dot,
                                            Vec& v) const {
  Vec f;
  model_->Evaluate(x_p, t_s, f);
  ComputeWithDrift(f, x_p, x_sigma, x_sigma_dot, v);
}

void GeneralizedTrackingController::ComputeWithDrift(const Vec& f, const Vec& x_p, const Vec& x_sigma,
                                                     const Vec& x_sigma_dot, Vec& v) const {
  if (!scalar_gain_) {
    const Vec error = x_p - x_sigma;
    v = x_sigma_dot - effective_gain_ * error - f;  // (4-17): ẋ_σ − (k + d̄²/ε I)(x_p − x_σ) − f(x_p, t)
    return;
  }
  // k + d̄²/ε I = g I: the same, componentwise (component i reads only inputs' component i, so v may alias them).
  const double g = *scalar_gain_;
  const Eigen::Index n = x_p.size();
  v.resize(n);
  ForEachEntry(n, [&](Eigen::Index i) {
    v[i] = x_sigma_dot[i] - g * (x_p[i] - x_sigma[i]) - f[i];  // (4-17): ẋ_σ − (k + d̄²/ε I)(x_p − x_σ) − f(x_p, t)
  });
}

}  // namespace dwell::control
