#include "dwell/sim/relay_observer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace dwell::sim {

RelayObserver::RelayObserver(const supervisor::Supervisor& supervisor, Eigen::MatrixXd true_weights,
                             const regions::Region& region)
    : design_(dynamic_cast<const supervisor::RelayDesign*>(&supervisor.design())),
      W_(std::move(true_weights)),
      region_(region) {
  if (design_ == nullptr) {
    throw std::invalid_argument(fmt::format("relay observer: design {}; expected chapter5-relay",
                                            supervisor.design().info().name));
  }
  const int rows = design_->learner().network().basis_size(), cols = design_->dim();
  if (W_.rows() != rows || W_.cols() != cols) {
    throw std::invalid_argument(fmt::format("relay observer: true weights are {}x{}; expected {}x{} ((L+1) x n)",
                                            W_.rows(), W_.cols(), rows, cols));
  }
  report_.etilde_I = design_->config().etilde_I;
  report_.etilde_M = design_->config().etilde_M;
}

double RelayObserver::TrueWeightError(const supervisor::RelayState& s) const {
  const learning::WeightMat& W_hat = s.learner.network.W_hat;
  double sum = 0.0;
  for (Eigen::Index j = 0; j < W_.cols(); ++j) {
    for (Eigen::Index i = 0; i < W_.rows(); ++i) {
      const double d = W_(i, j) - W_hat(i, j);
      sum += d * d;
    }
  }
  return std::sqrt(sum);
}

void RelayObserver::OnTick(double t, const AgentTick& tick, const supervisor::Supervisor& supervisor) {
  const supervisor::Status& st = tick.status;
  const auto& rs = static_cast<const supervisor::RelayState&>(*supervisor.state().design);
  const double w_tilde = TrueWeightError(rs);
  const double etilde = Distance(tick.x, st.x_hat);
  const bool inside = region_.Contains(tick.x);
  if (st.cycle > cycle_) {  // an excursion began at this tick
    cycle_ = st.cycle;
    RelayExcursionReport e;
    e.index = st.cycle;
    e.exit_s = t;
    e.rates = rs.exit_rates;
    e.budgets = rs.exit_budgets;
    e.weight_error_bound = design_->WeightErrorBound(rs);
    e.weight_error_at_exit = w_tilde;
    e.lambda_min = rs.learner.stack.lambda_min;
    e.excited = rs.learner.stack.excited;
    e.ehat_at_exit = Distance(st.x_hat, st.x_sigma);
    report_.excursions.push_back(e);
    flying_ = true;
    left_ = false;
  }
  if (flying_) {
    RelayExcursionReport& e = report_.excursions.back();
    if (!inside) left_ = true;
    if (left_ && inside) {
      e.back_s = t;
      flying_ = false;
    } else {
      e.peak_etilde = std::max(e.peak_etilde, etilde);
      e.max_weight_error = std::max(e.max_weight_error, w_tilde);
      if (e.target_s < 0.0 && st.phase == planning::SwitchingPhase::kU2) {
        e.target_s = t;
        e.etilde_at_target = etilde;
      }
    }
  }
  report_.run_end_s = t;
  report_.excited = rs.learner.stack.excited;
  report_.excitation_time_s = rs.learner.stack.excited ? rs.learner.stack.excitation_time_s : -1.0;
  report_.final_lambda_min = rs.learner.stack.lambda_min;
  report_.final_weight_error = w_tilde;
  report_.final_weight_error_bound = design_->WeightErrorBound(rs);
}

}  // namespace dwell::sim
