#include "relay_setup.hpp"

#include <cmath>
#include <utility>

#include "dwell/learning/basis.hpp"
#include "dwell/planning/circle_path.hpp"
#include "dwell/regions/ball.hpp"

namespace dwell::testing {

Eigen::MatrixXd TrueWeights(int basis_size) {
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(basis_size, 3);
  for (int i = 0; i < basis_size; ++i) {
    W(i, 0) = 0.012 * std::cos(1.3 * i);
    W(i, 1) = 0.012 * std::sin(0.7 * i + 0.4);
    W(i, 2) = 0.004 * std::cos(0.5 * i);
  }
  return W;
}

supervisor::RelayDesignConfig RelayConfig(bool out_of_span) {
  auto region = std::make_shared<const regions::BallRegion>(3, std::vector<int>{0, 1}, Vec::Zero(2), kRelayFRadius);
  planning::CirclePathOptions path;
  path.radius_m = 1.8;
  path.angular_rate_rad_s = 0.05;
  path.embedding.dim = 3;
  path.embedding.x_component = 0;
  path.embedding.y_component = 1;
  planning::SwitchingTrajectoryOptions options;
  options.cushion_depth_m = kRelayFRadius;  // x_ε at the centre: the inscribed ball of radius ẽ_r,M (§5.4.3)
  options.partition_weights = {0.0, 0.3, 0.3, 0.4};
  options.blend = planning::BlendKind::kSmootherStep;
  options.intermediate_scale = 0.7;
  options.intermediate_components = {0, 1};
  supervisor::RelayDesignConfig c;
  c.trajectory = std::make_shared<const planning::SwitchingTrajectory>(
      region, std::make_shared<const planning::CirclePath>(path), options);
  c.basis.input_dim = 3;
  c.basis.neurons = 8;
  c.basis.seed = 5;
  c.basis.input_scale = 0.8;
  c.basis.bias_scale = 1.0;
  c.gains.weight_bound = 2.0;
  c.gains.concurrent_learning_gain = 0.7;
  c.gains.learning_rate = 5.0 * Eigen::MatrixXd::Identity(c.basis.neurons + 1, c.basis.neurons + 1);
  c.stack.capacity = 20;
  c.stack.window_s = 0.5;
  c.stack.excitation_threshold = 1e-4;
  c.k_r = 0.8 * Mat::Identity(3, 3);
  c.epsilon = 0.01;
  c.d_bar_r = 0.01;
  c.eps_bar = out_of_span ? kOutOfSpanAmplitude * std::sqrt(2.0) : 0.0;
  c.etilde_I = 0.2;
  c.etilde_M = 0.6;
  c.min_inside_s = 3.0;
  c.min_excursion_s = 4.0;
  c.max_excursion_s = 20.0;
  return c;
}

std::shared_ptr<const models::Drift> TrueDrift(const supervisor::RelayDesignConfig& config, bool out_of_span) {
  auto basis = std::make_shared<const learning::TanhBasis>(config.basis);
  const Eigen::MatrixXd W = TrueWeights(basis->size());
  auto f = [basis, W, out_of_span](const Vec& x, double, Vec& out) {
    learning::BasisVec sigma;
    basis->Evaluate(x, sigma);
    out.resize(3);
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int i = 0; i < basis->size(); ++i) sum += W(i, j) * sigma[i];
      out[j] = sum;
    }
    if (out_of_span) {
      out[0] += kOutOfSpanAmplitude * std::sin(3.0 * x[1]);
      out[1] += kOutOfSpanAmplitude * std::sin(3.0 * x[0]);
    }
  };
  // Lipschitz: ‖W‖_F ‖A‖₂ + 3 · 0.01 √2 (the sines).
  const double lip = W.norm() * basis->lipschitz_constant() + 3.0 * kOutOfSpanAmplitude * std::sqrt(2.0);
  return std::make_shared<const models::FunctionDrift>(3, std::move(f), lip,
                                                       out_of_span ? "W^T sigma + 0.01 sin" : "W^T sigma");
}

}  // namespace dwell::testing
