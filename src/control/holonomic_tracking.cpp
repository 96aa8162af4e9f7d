#include "dwell/control/holonomic_tracking.hpp"

#include <utility>

#include "dwell/math/validate.hpp"

namespace dwell::control {
namespace {

constexpr std::string_view kWhere = "holonomic tracking controller (3-10)";

std::shared_ptr<const models::Drift> RequireModel(std::shared_ptr<const models::Drift> model) {
  if (!model) detail::Fail(kWhere, "model", "null", "a drift model");
  detail::RequireDimension(kWhere, "model.dim", model->dim());
  return model;
}

}  // namespace

void EstimateTrackingError(const Vec& x_hat, const Vec& x_bar_d, Vec& e1) {
  e1 = x_hat - x_bar_d;  // (3-3)
}

HolonomicTrackingController::HolonomicTrackingController(std::shared_ptr<const models::Drift> model, const Mat& k1)
    : model_(RequireModel(std::move(model))), k1_(k1), k1_min_eigenvalue_(0.0) {
  k1_min_eigenvalue_ = detail::RequireSymmetricPositiveDefinite(kWhere, "k1", k1_, model_->dim()).min;
  scalar_k1_ = detail::ScalarOf(k1_);
}

HolonomicTrackingController::HolonomicTrackingController(std::shared_ptr<const models::Drift> model, double k1)
    : HolonomicTrackingController(model, detail::ScalarGain(kWhere, "k1", RequireModel(model)->dim(), k1)) {}

void HolonomicTrackingController::Compute(double t_s, const Vec& x_hat, const Vec& x_bar_d, const Vec& x_bar_d_dot,
                                          const Vec* v_r, Vec& v) const {
  Vec f;
  model_->Evaluate(x_hat, t_s, f);
  ComputeWithDrift(f, x_hat, x_bar_d, x_bar_d_dot, v_r, v);
}

void HolonomicTrackingController::ComputeWithDrift(const Vec& f, const Vec& x_hat, const Vec& x_bar_d,
                                                   const Vec& x_bar_d_dot, const Vec* v_r, Vec& v) const {
  if (!scalar_k1_) {
    const Vec e1 = x_hat - x_bar_d;  // (3-3)
    Vec out = x_bar_d_dot - f - k1_ * e1;  // (3-10), p = u: ẋ̄_d − f(x̂, t) − k1 e1
    if (v_r != nullptr) out -= *v_r;       // (3-10), p = a: ... − v_r
    v = out;
    return;
  }
  // k1 = k I: the same, componentwise (component i reads only inputs' component i, so v may alias them).
  const double k = *scalar_k1_;
  const Eigen::Index n = x_hat.size();
  v.resize(n);
  ForEachEntry(n, [&](Eigen::Index i) {
    const double e1 = x_hat[i] - x_bar_d[i];          // (3-3)
    double out = x_bar_d_dot[i] - f[i] - k * e1;      // (3-10), p = u: ẋ̄_d − f(x̂, t) − k1 e1
    if (v_r != nullptr) out -= (*v_r)[i];             // (3-10), p = a: ... − v_r
    v[i] = out;
  });
}

}  // namespace dwell::control
