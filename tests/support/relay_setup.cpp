#include "relay_setup.hpp"

#include <cmath>
#include <memory>
#include <vector>

#include "dwell/planning/circle_path.hpp"
#include "dwell/regions/ball.hpp"

namespace dwell::testing {

Eigen::MatrixXd TrueWeights(int basis_size, double norm) {
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(basis_size, 3);
  for (int i = 0; i < basis_size; ++i) {
    W(i, 0) = std::cos(1.3 * i);
    W(i, 1) = std::sin(0.7 * i + 0.4);
    W(i, 2) = 0.3 * std::cos(0.5 * i);
  }
  return W * (norm / W.norm());
}

supervisor::RelayDesignConfig RelayConfig(bool out_of_span) {
  auto region = std::make_shared<const regions::BallRegion>(3, std::vector<int>{0, 1}, Vec::Zero(2), kRelayFRadius);
  planning::CirclePathOptions path;
  path.radius_m = 1.8;
  path.angular_rate_rad_s = 0.3;  // x_int circles F at 0.48 m: the excitation while the relay waits in F
  path.embedding.dim = 3;
  path.embedding.x_component = 0;
  path.embedding.y_component = 1;
  planning::SwitchingTrajectoryOptions options;
  options.cushion_depth_m = kRelayFRadius;  // x_ε at the centre: the inscribed ball of radius ẽ_r,M (§5.4.3)
  options.partition_weights = {0.0, 0.3, 0.3, 0.4};
  options.blend = planning::BlendKind::kSmootherStep;
  options.intermediate_scale = 0.8;
  options.intermediate_components = {0, 1};
  supervisor::RelayDesignConfig c;
  c.trajectory = std::make_shared<const planning::SwitchingTrajectory>(
      region, std::make_shared<const planning::CirclePath>(path), options);
  c.basis.input_dim = 3;
  c.basis.neurons = 2;
  c.basis.seed = 2;
  c.basis.input_scale = 4.0;
  c.basis.bias_scale = 0.2;
  c.gains.weight_bound = 2.0;
  c.gains.concurrent_learning_gain = 0.7;
  c.gains.learning_rate = 0.05 * Eigen::MatrixXd::Identity(c.basis.neurons + 1, c.basis.neurons + 1);
  c.stack.capacity = 20;
  c.stack.window_s = 1.0;
  c.stack.excitation_threshold = 0.1;
  c.k_r = 0.8 * Mat::Identity(3, 3);
  c.epsilon = 0.01;
  c.d_bar_r = 0.01;
  c.eps_bar = out_of_span ? kOutOfSpanAmplitude * std::sqrt(2.0) : 0.0;
  c.etilde_I = 0.2;
  c.etilde_M = 0.6;
  c.min_inside_s = 3.0;
  c.min_excursion_s = 2.0;
  c.max_excursion_s = 20.0;
  return c;
}

}  // namespace dwell::testing
