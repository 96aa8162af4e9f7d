#include "dwell/learning/update_law.hpp"

#include <algorithm>

// odeint's Eigen adaptors need the odeint core declared first.
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include "dwell/math/projection.hpp"

namespace dwell::learning {
namespace {

namespace odeint = boost::numeric::odeint;

/// odeint's element-wise operations over every stored entry of a WeightMat
/// (column-major, rows = L+1: data() is vec(Ŵ)), in a plain loop: no Eigen
/// expression set-up and no heap (the stages are fixed-capacity WeightMats).
struct WeightLoopAlgebra {
  template <class S1, class Op>
  static void for_each1(S1& s1, Op op) {
    for (Eigen::Index i = 0; i < s1.size(); ++i) op(s1.data()[i]);
  }
  template <class S1, class S2, class Op>
  static void for_each2(S1& s1, S2& s2, Op op) {
    for (Eigen::Index i = 0; i < s1.size(); ++i) op(s1.data()[i], s2.data()[i]);
  }
  template <class S1, class S2, class S3, class Op>
  static void for_each3(S1& s1, S2& s2, S3& s3, Op op) {
    for (Eigen::Index i = 0; i < s1.size(); ++i) op(s1.data()[i], s2.data()[i], s3.data()[i]);
  }
  template <class S1, class S2, class S3, class S4, class Op>
  static void for_each4(S1& s1, S2& s2, S3& s3, S4& s4, Op op) {
    for (Eigen::Index i = 0; i < s1.size(); ++i) op(s1.data()[i], s2.data()[i], s3.data()[i], s4.data()[i]);
  }
  template <class S1, class S2, class S3, class S4, class S5, class Op>
  static void for_each5(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, Op op) {
    for (Eigen::Index i = 0; i < s1.size(); ++i)
      op(s1.data()[i], s2.data()[i], s3.data()[i], s4.data()[i], s5.data()[i]);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class Op>
  static void for_each6(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, Op op) {
    for (Eigen::Index i = 0; i < s1.size(); ++i)
      op(s1.data()[i], s2.data()[i], s3.data()[i], s4.data()[i], s5.data()[i], s6.data()[i]);
  }
};

using Stepper = odeint::runge_kutta4_classic<WeightMat, double, WeightMat, double, WeightLoopAlgebra>;

/// Ŵ' = (5-29) with σ, e_r, A, B held over the tick.
struct WeightSystem {
  const Network& network;
  UpdateCase update_case;
  const BasisVec& sigma;
  const Vec& e_r;
  const GramMat& A;
  const WeightMat& B;
  void operator()(const WeightMat& W, WeightMat& dWdt, double /*t*/) const {
    WeightRate(network, update_case, W, sigma, e_r, A, B, dWdt);
  }
};

}  // namespace

const char* ToString(UpdateCase update_case) {
  switch (update_case) {
    case UpdateCase::kGradient: return "gradient";
    case UpdateCase::kFrozen: return "frozen";
    case UpdateCase::kGradientConcurrent: return "gradient+concurrent";
    case UpdateCase::kConcurrent: return "concurrent";
  }
  return "unknown";
}

bool WeightRate(const Network& network, UpdateCase update_case, const WeightMat& W_hat, const BasisVec& sigma,
                const Vec& e_r, const GramMat& A, const WeightMat& B, WeightMat& rate) {
  const Eigen::Index p = network.basis_size();
  const Eigen::Index n = network.state_dim();
  if (W_hat.rows() != p || W_hat.cols() != n) return false;
  const bool gradient = update_case == UpdateCase::kGradient || update_case == UpdateCase::kGradientConcurrent;
  const bool concurrent = update_case == UpdateCase::kGradientConcurrent || update_case == UpdateCase::kConcurrent;
  if (gradient && (sigma.size() != p || e_r.size() != n)) return false;
  if (concurrent && (A.rows() != p || A.cols() != p || B.rows() != p || B.cols() != n)) return false;
  rate.resize(p, n);
  if (update_case == UpdateCase::kFrozen) {
    rate.setZero();  // case 2: Ŵ' = 0
    return true;
  }
  const BasisVec& gamma = network.learning_rate_diagonal();
  const double k_cl = network.concurrent_learning_gain();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < p; ++i) {
      double inner = 0.0;
      if (concurrent) {
        double AW = 0.0;
        for (Eigen::Index k = 0; k < p; ++k) AW += A(i, k) * W_hat(k, j);
        inner = k_cl * (B(i, j) - AW);  // k_CL G, G = Σ Y_l (b_lᵀ − Y_lᵀŴ) = B − A Ŵ
      }
      if (gradient) inner = sigma[i] * e_r[j] + inner;  // σ(x_r) e_rᵀ (+ k_CL G)
      rate(i, j) = gamma[i] * inner;                    // Γ (…), Γ diagonal
    }
  }
  // proj of (5-29): keeps ‖Ŵ‖_F within W̄ (+ margin); out may alias τ.
  const Eigen::Index size = p * n;
  const Eigen::Map<const Eigen::VectorXd> theta(W_hat.data(), size);
  Eigen::Map<Eigen::VectorXd> tau(rate.data(), size);
  math::Project(network.ball(), theta, tau, network.projection_gamma(), tau);
  return true;
}

bool PropagateWeights(const Network& network, UpdateCase update_case, const BasisVec& sigma, const Vec& e_r,
                      const HistoryStackState& stack, double dt_s, NetworkState& state) {
  const Eigen::Index p = network.basis_size();
  const Eigen::Index n = network.state_dim();
  if (!(dt_s > 0.0) || state.W_hat.rows() != p || state.W_hat.cols() != n) return false;
  if (update_case == UpdateCase::kFrozen) return true;  // case 2: Ŵ held exactly
  WeightMat probe;
  if (!WeightRate(network, update_case, state.W_hat, sigma, e_r, stack.A, stack.B, probe)) return false;
  const int steps = network.substeps();
  const double h = dt_s / steps;
  const WeightSystem system{network, update_case, sigma, e_r, stack.A, stack.B};
  Stepper stepper;
  // The first stage reuses the rate just computed; t_k = k h, not accumulated (as odeint::integrate_n_steps).
  stepper.do_step(system, state.W_hat, probe, 0.0, h);
  for (int step = 1; step < steps; ++step) stepper.do_step(system, state.W_hat, static_cast<double>(step) * h, h);
  // The projected flow stays in Π_δ (KKK Lemma E.1 (i)); its RK4 discretisation
  // may step past it when dt does not resolve the law. Then (only then) Ŵ is
  // scaled back onto ‖Ŵ‖_F = W̄ + margin, and the state counts it.
  const double limit = network.weight_bound() + network.ball().margin();
  const double norm = state.W_hat.norm();
  if (norm > limit) {
    const double scale = limit / norm;
    for (Eigen::Index i = 0; i < state.W_hat.size(); ++i) state.W_hat.data()[i] *= scale;
    ++state.projection_clamps;
    state.largest_clamped_overshoot = std::max(state.largest_clamped_overshoot, norm / limit - 1.0);
  }
  return true;
}

double WeightLyapunovRate(const Network& network, double stack_lambda_min) {
  return 2.0 * network.concurrent_learning_gain() * stack_lambda_min * network.learning_rate_min();
}

}  // namespace dwell::learning
