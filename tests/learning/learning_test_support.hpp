#pragma once
// A closed loop for the learning-layer tests: the relay plant of (5-26) with
// ε = d = 0, ẋ = Wᵀσ(x) + v, W in the span of the basis, integrated by
// Boost.Odeint (RK4, 4 steps per tick, v held over the tick), driven by the
// controller (5-27) with x_p = x (feedback) along a persistently exciting
// auxiliary trajectory x_aux(t) (a Lissajous curve), and the Learner stepping
// (5-29) each tick.

#include <boost/numeric/odeint.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>
#include <vector>

#include "dwell/learning/learner.hpp"

namespace dwell::learning::testing {

/// A (L+1)×n matrix with entries U[−1, 1) scaled to ‖W‖_F = norm.
inline Eigen::MatrixXd RandomWeights(int rows, int cols, double norm, std::uint64_t seed) {
  boost::random::mt19937_64 rng(seed);
  boost::random::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd W(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) W(i, j) = u(rng);
  return W * (norm / W.norm());
}

/// x_aux(t) and ẋ_aux(t): three incommensurate sinusoids per axis.
inline void Auxiliary(double t, int n, Vec& x, Vec& xdot) {
  x.resize(n);
  xdot.resize(n);
  for (int j = 0; j < n; ++j) {
    const double w1 = 0.9 + 0.37 * j, w2 = 2.3 + 0.61 * j, a1 = 0.5, a2 = 0.25;
    x[j] = a1 * std::sin(w1 * t + j) + a2 * std::cos(w2 * t);
    xdot[j] = a1 * w1 * std::cos(w1 * t + j) - a2 * w2 * std::sin(w2 * t);
  }
}

/// The true plant ẋ = Wᵀσ(x) + v (5-26), v held.
class Plant {
 public:
  Plant(const TanhBasis& basis, Eigen::MatrixXd W) : basis_(basis), W_(std::move(W)) {}
  void Step(Vec& x, const Vec& v, double t, double dt) const {
    std::vector<double> state(x.data(), x.data() + x.size());
    const auto system = [&](const std::vector<double>& s, std::vector<double>& ds, double) {
      Vec xs(static_cast<Eigen::Index>(s.size()));
      for (std::size_t i = 0; i < s.size(); ++i) xs[static_cast<Eigen::Index>(i)] = s[i];
      BasisVec sigma;
      basis_.Evaluate(xs, sigma);
      const Eigen::VectorXd f = W_.transpose() * Eigen::VectorXd(sigma);
      ds.resize(s.size());
      for (std::size_t i = 0; i < s.size(); ++i) ds[i] = f[static_cast<Eigen::Index>(i)] + v[static_cast<Eigen::Index>(i)];
    };
    boost::numeric::odeint::integrate_n_steps(boost::numeric::odeint::runge_kutta4<std::vector<double>>(), system,
                                              state, t, dt / 4, 4);
    for (std::size_t i = 0; i < state.size(); ++i) x[static_cast<Eigen::Index>(i)] = state[i];
  }
  const Eigen::MatrixXd& W() const { return W_; }

 private:
  const TanhBasis& basis_;
  Eigen::MatrixXd W_;
};

/// The closed loop of (5-26), (5-27), (5-29). The controller always uses the
/// true x (x_p = x): outside F only the learner is told "not measured"; the
/// tests check the learning, not the predictor (5-28).
struct Loop {
  const Learner& learner;
  const Plant& plant;
  double k_r = 1.0;
  double dt = 0.01;
  double t = 0.0;
  Vec x;
  Vec v;  ///< the command held over the last tick
  LearnerState state;

  Loop(const Learner& l, const Plant& p) : learner(l), plant(p), state(l.MakeState()) {
    const int n = l.network().state_dim();
    Vec xa, xd;
    Auxiliary(0.0, n, xa, xd);
    x = xa;
    v = Vec::Zero(n);
  }

  /// One tick: learner step at t with (x, measured), then the command (5-27),
  /// then the plant over [t, t + dt].
  LearningStatus Tick(bool measured) {
    const int n = learner.network().state_dim();
    Vec xa, xd;
    Auxiliary(t, n, xa, xd);
    const Vec e = x - xa;  // (5-6)
    const WeightMat W_start = state.network.W_hat;
    const LearningStatus status = learner.Step(state, t, dt, x, measured, e, v);
    // (5-27) with ε̄ = d̄ = 0 and the Ŵ of the tick's start (held over the tick).
    Vec f_hat;
    Network::Estimate(W_start, Sigma(), f_hat);
    v = xd - f_hat - k_r * e;
    plant.Step(x, v, t, dt);
    t += dt;
    return status;
  }

 private:
  BasisVec Sigma() const {
    BasisVec s;
    learner.network().basis().Evaluate(x, s);
    return s;
  }
};

/// V = ½ tr((W* − Ŵ)ᵀ Γ⁻¹ (W* − Ŵ)).
inline double WeightLyapunov(const Network& network, const Eigen::MatrixXd& W_star, const WeightMat& W_hat) {
  const Eigen::MatrixXd err = W_star - Eigen::MatrixXd(W_hat);
  double v = 0.0;
  for (int j = 0; j < err.cols(); ++j)
    for (int i = 0; i < err.rows(); ++i) v += err(i, j) * err(i, j) / network.learning_rate_diagonal()[i];
  return 0.5 * v;
}

}  // namespace dwell::learning::testing
