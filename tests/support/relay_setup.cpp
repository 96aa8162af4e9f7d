#include "relay_setup.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "dwell/learning/basis.hpp"
#include "dwell/planning/circle_path.hpp"
#include "dwell/regions/ball.hpp"
#include "dwell/sim/disturbance.hpp"
#include "dwell/sim/plant.hpp"
#include "dwell/sim/sensor.hpp"
#include "dwell/supervisor/supervisor.hpp"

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

std::shared_ptr<const models::Drift> TrueDrift(const supervisor::RelayDesignConfig& config,
                                               const Eigen::MatrixXd& W, bool out_of_span) {
  auto basis = std::make_shared<const learning::TanhBasis>(config.basis);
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
  const double lip = W.norm() * basis->lipschitz_constant() + (out_of_span ? 3.0 * kOutOfSpanAmplitude * std::sqrt(2.0) : 0.0);
  return std::make_shared<const models::FunctionDrift>(3, std::move(f), lip,
                                                       out_of_span ? "W^T sigma + 0.01 sin" : "W^T sigma");
}

sim::SimulationConfig RelaySimulationConfig(const supervisor::RelayDesignConfig& c, std::uint64_t seed,
                                            double duration_s) {
  sim::SimulationConfig s;
  s.duration_s = duration_s;
  s.control_period_s = kRelayControlPeriodS;
  s.disturbance.kind = sim::DisturbanceKind::kNormBounded;
  s.disturbance.bound = c.d_bar_r;
  s.disturbance.period_s = kRelayControlPeriodS;
  s.sensor.period_s = kRelayControlPeriodS;
  s.plant.method = sim::PlantMethod::kRungeKutta4;
  s.seed = seed;
  return s;
}

RelayFlight FlyRelay(const supervisor::RelayDesignConfig& c, const models::Drift& drift, const Eigen::MatrixXd& W,
                     std::uint64_t seed, double duration_s) {
  const sim::SimulationConfig s = RelaySimulationConfig(c, seed, duration_s);
  const auto design = supervisor::MakeRelayDesign(c);
  const auto& relay = static_cast<const supervisor::RelayDesign&>(*design);
  supervisor::Supervisor sup(design, kRelayFeedbackTimeoutS);
  const regions::Region& region = c.trajectory->region();
  // As sim::Simulate: the same objects, seeds and call order.
  const sim::Plant plant(drift, region, s.plant);
  sim::Disturbance disturbance(s.disturbance, 3, seed);
  sim::Sensor sensor(s.sensor, region, seed);
  const double T = s.control_period_s;
  const auto ticks = static_cast<std::int64_t>(std::llround(s.duration_s / T));

  RelayFlight out;
  out.x.reserve(static_cast<std::size_t>(3 * (ticks + 1)));
  Vec x = Vec::Zero(3), v = Vec::Zero(3);
  sup.Reset(0.0, x);
  sim::CrossingList crossings;
  int cycle = 0;
  bool flying = false, left = false;
  for (std::int64_t k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * T;
    const std::optional<estimation::Measurement> m = sensor.Sample(t, x);  // sensor period = control period
    const supervisor::Status& st = sup.Step(t, m ? &*m : nullptr, nullptr, v);
    const auto& rs = static_cast<const supervisor::RelayState&>(*sup.state().design);
    const double w_tilde = (W - Eigen::MatrixXd(rs.learner.network.W_hat)).norm();
    const double etilde = (x - st.x_hat).norm();
    const bool inside = region.Contains(x);
    for (int i = 0; i < 3; ++i) out.x.push_back(x[i]);
    if (st.cycle > cycle) {  // an excursion began at this tick
      cycle = st.cycle;
      RelayExcursion e;
      e.exit_s = t;
      e.rates = rs.exit_rates;
      e.budgets = rs.exit_budgets;
      e.weight_error_bound = relay.WeightErrorBound(rs);
      e.weight_error_at_exit = w_tilde;
      e.ehat_at_exit = (st.x_hat - st.x_sigma).norm();
      out.excursions.push_back(e);
      flying = true;
      left = false;
    }
    if (flying) {
      RelayExcursion& e = out.excursions.back();
      if (!inside) left = true;
      if (left && inside) {
        e.back_s = t;
        flying = false;
      } else {
        e.peak_etilde = std::max(e.peak_etilde, etilde);
        e.max_weight_error = std::max(e.max_weight_error, w_tilde);
        if (e.target_s < 0.0 && st.phase == planning::SwitchingPhase::kU2) {
          e.target_s = t;
          e.etilde_at_target = etilde;
        }
      }
    }
    if (k == ticks || !AllFiniteEntries(x) || !AllFiniteEntries(v)) break;
    const Vec& d = disturbance.At(t);
    crossings.clear();
    plant.Advance(x, t, t + T, v, d, crossings);
  }
  return out;
}

}  // namespace dwell::testing
