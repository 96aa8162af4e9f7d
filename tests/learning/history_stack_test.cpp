// The integral concurrent learning history stack (5-29): windows of sampled
// data (trapezoid for σ, rectangle for the held control), only windows
// measured in F throughout are stored, the stack is frozen outside F, the
// singular value maximising replacement never lowers λ_min (and picks the best
// replacement), A and B are the sums of the stored windows, T is latched.
#include "dwell/learning/history_stack.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>
#include <vector>

namespace dwell::learning {
namespace {

double LambdaMinOf(const Eigen::MatrixXd& A) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

/// Σ Y_l Y_lᵀ and Σ Y_l b_lᵀ recomputed from the stored windows.
void Sums(const HistoryStackState& s, Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  const auto p = s.A.rows(), n = s.B.cols();
  A = Eigen::MatrixXd::Zero(p, p);
  B = Eigen::MatrixXd::Zero(p, n);
  for (int l = 0; l < s.count; ++l) {
    const Eigen::VectorXd Y = s.Y[static_cast<std::size_t>(l)];
    const Eigen::VectorXd b = s.b[static_cast<std::size_t>(l)];
    A += Y * Y.transpose();
    B += Y * b.transpose();
  }
}

TEST(HistoryStack, OneWindowIsTheQuadratureOfTheSamples) {
  // basis size 2 (σ given directly), n = 1, Δt = 0.3 at ticks of 0.1.
  const HistoryStack stack(2, 1, {.capacity = 2, .window_s = 0.3, .excitation_threshold = 1e-3});
  HistoryStackState s = stack.MakeState();
  const double sig[] = {0.1, 0.4, 0.2, 0.8};
  const double xs[] = {1.0, 1.5, 1.7, 2.6};
  const double vs[] = {0.0, 2.0, -1.0, 3.0};  // v held over [t_{k−1}, t_k]
  StackEvent last = StackEvent::kNone;
  for (int k = 0; k < 4; ++k) {
    BasisVec sigma(2);
    sigma << sig[k], 1.0;
    Vec x(1), v(1);
    x << xs[k];
    v << vs[k];
    last = stack.Record(s, 0.1 * k, x, sigma, true, v);
    if (k < 3) {
      EXPECT_EQ(last, StackEvent::kNone) << k;
    }
  }
  EXPECT_EQ(last, StackEvent::kAdded);
  ASSERT_EQ(s.count, 1);
  const double Y0 = 0.1 * (0.5 * (0.1 + 0.4) + 0.5 * (0.4 + 0.2) + 0.5 * (0.2 + 0.8));
  EXPECT_NEAR(s.Y[0][0], Y0, 1e-15);
  EXPECT_NEAR(s.Y[0][1], 0.3, 1e-15);                              // the bias unit: Δt
  EXPECT_NEAR(s.b[0][0], 2.6 - 1.0 - 0.1 * (2.0 - 1.0 + 3.0), 1e-15);  // x(t_l) − x(t_l − Δt) − ∫v
  EXPECT_NEAR(s.A(0, 0), Y0 * Y0, 1e-15);
  EXPECT_NEAR(s.B(1, 0), 0.3 * s.b[0][0], 1e-15);
  EXPECT_TRUE(s.window_open);  // the next window opens at t_l
  EXPECT_DOUBLE_EQ(s.window_start_s, 0.3);
}

TEST(HistoryStack, NoStoredWindowCrossesTheBoundaryOfF) {
  // x = (t, t²) with no control: b_l = (len, len (t_s + t_l)) identifies each
  // stored window's start t_s and end t_l; every tick in [t_s, t_l] must have
  // been measured in F. Random runs in and out of F.
  const double dt = 0.01, window = 0.2;
  const HistoryStack stack(3, 2, {.capacity = 1000, .window_s = window, .excitation_threshold = 1e-6});
  HistoryStackState s = stack.MakeState();
  boost::random::mt19937_64 rng(2024);
  boost::random::uniform_int_distribution<int> run_length(1, 60);
  std::vector<bool> measured;
  bool in_F = true;
  long expected_windows = 0;
  while (measured.size() < 20000) {
    const int len = run_length(rng);
    for (int k = 0; k < len; ++k) measured.push_back(in_F);
    if (in_F) expected_windows += (len - 1) / 20;  // back-to-back windows of 20 ticks in a run of len ticks
    in_F = !in_F;
  }
  const Vec zero = Vec::Zero(2);
  long frozen = 0;
  for (std::size_t k = 0; k < measured.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    Vec x(2);
    x << t, t * t;
    BasisVec sigma(3);
    sigma << std::sin(t), std::cos(3 * t), 1.0;
    const int count_before = s.count;
    const StackEvent e = stack.Record(s, t, x, sigma, measured[k], zero);
    if (!measured[k]) {
      EXPECT_EQ(e, StackEvent::kFrozen);
      EXPECT_EQ(s.count, count_before);  // frozen outside F
      ++frozen;
    }
  }
  ASSERT_GT(frozen, 1000);
  EXPECT_GT(s.windows_discarded, 100);  // windows cut by an exit were seen, and dropped
  EXPECT_EQ(s.count, expected_windows);
  ASSERT_GT(s.count, 50);
  for (int l = 0; l < s.count; ++l) {
    const double len = s.b[static_cast<std::size_t>(l)][0];
    const double sum = s.b[static_cast<std::size_t>(l)][1] / len;
    const double t_start = 0.5 * (sum - len), t_end = 0.5 * (sum + len);
    EXPECT_NEAR(len, window, 1e-9);
    const auto k0 = static_cast<std::size_t>(std::llround(t_start / dt));
    const auto k1 = static_cast<std::size_t>(std::llround(t_end / dt));
    for (std::size_t k = k0; k <= k1; ++k) ASSERT_TRUE(measured[k]) << "window " << l << " saw tick " << k;
  }
}

TEST(HistoryStack, ReplacementNeverLowersLambdaMinAndPicksTheBest) {
  long replacements = 0, rejections = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const int p = 5, n = 2;
    const HistoryStack stack(p, n, {.capacity = 6, .window_s = 0.05, .excitation_threshold = 1e-4});
    HistoryStackState s = stack.MakeState();
    boost::random::mt19937_64 rng(seed);
    boost::random::uniform_real_distribution<double> u(-1.0, 1.0);
    double previous = 0.0;
    for (int k = 0; k < 3000; ++k) {
      BasisVec sigma(p);
      for (int i = 0; i < p - 1; ++i) sigma[i] = std::tanh(2.0 * u(rng));  // a random stream of σ values
      sigma[p - 1] = 1.0;
      Vec x(n), v(n);
      x << u(rng), u(rng);
      v << u(rng), u(rng);
      const HistoryStackState before = s;
      const StackEvent e = stack.Record(s, 0.01 * k, x, sigma, true, v);
      ASSERT_GE(s.lambda_min, previous) << "seed " << seed << " tick " << k;
      previous = s.lambda_min;
      if (e == StackEvent::kReplaced || e == StackEvent::kRejected) {
        // Brute force over every replacement of the stack as it was, with the new window.
        Eigen::MatrixXd A0, B0;
        Sums(before, A0, B0);
        const double current = before.lambda_min;
        double best = -1.0;
        Eigen::VectorXd Y_new;
        // The new window is where s differs from before (replaced) or, if rejected, rebuild it.
        if (e == StackEvent::kReplaced) {
          for (int l = 0; l < s.count; ++l)
            if (Eigen::VectorXd(s.Y[static_cast<std::size_t>(l)]) !=
                Eigen::VectorXd(before.Y[static_cast<std::size_t>(l)]))
              Y_new = s.Y[static_cast<std::size_t>(l)];
          ASSERT_EQ(Y_new.size(), p);
          for (int l = 0; l < before.count; ++l) {
            const Eigen::VectorXd old = before.Y[static_cast<std::size_t>(l)];
            best = std::max(best, LambdaMinOf(A0 - old * old.transpose() + Y_new * Y_new.transpose()));
          }
          EXPECT_NEAR(s.lambda_min, best, 1e-12);
          EXPECT_GT(s.lambda_min, current);
          ++replacements;
        } else {
          EXPECT_EQ(s.lambda_min, current);
          for (int l = 0; l < s.count; ++l)
            EXPECT_EQ(Eigen::VectorXd(s.Y[static_cast<std::size_t>(l)]),
                      Eigen::VectorXd(before.Y[static_cast<std::size_t>(l)]));
          ++rejections;
        }
      }
    }
    // A and B are the sums of the stored windows; λ_min is that of A.
    Eigen::MatrixXd A, B;
    Sums(s, A, B);
    EXPECT_LT((A - Eigen::MatrixXd(s.A)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((B - Eigen::MatrixXd(s.B)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(s.lambda_min, LambdaMinOf(A), 1e-12);
    EXPECT_TRUE(s.excited);
  }
  EXPECT_GT(replacements, 20);
  EXPECT_GT(rejections, 20);
}

/// Chowdhary & Johnson's rule without the Cholesky screen: every candidate's λ_min by the eigen
/// solver, the largest above the current one wins (-1: dropped). Insert's arithmetic.
int UnscreenedChoice(const HistoryStackState& s, const BasisVec& Y, double& best) {
  const Eigen::Index p = s.A.rows();
  GramMat candidate(p, p);
  best = s.lambda_min;
  int best_index = -1;
  for (int l = 0; l < s.count; ++l) {
    const BasisVec& old = s.Y[static_cast<std::size_t>(l)];
    for (Eigen::Index c = 0; c < p; ++c)
      for (Eigen::Index r = 0; r < p; ++r) candidate(r, c) = s.A(r, c) - old[r] * old[c] + Y[r] * Y[c];
    const double lambda = HistoryStack::MinEigenvalue(candidate);
    if (lambda > best) {
      best = lambda;
      best_index = l;
    }
  }
  return best_index;
}

// The Cholesky screen of the replacement rule changes nothing: at the benchmark's size (L = 16,
// N = 20), from a degenerate stack to an excited one, every replacement and drop, and every stored
// λ_min, is bit for bit that of solving every candidate.
TEST(HistoryStack, TheCholeskyScreenKeepsEveryChoiceOfTheUnscreenedRule) {
  const int p = 17, n = 3;
  const HistoryStack stack(p, n, {.capacity = 20, .window_s = 0.1, .excitation_threshold = 1e-9});
  HistoryStackState s = stack.MakeState();
  boost::random::mt19937_64 rng(7);
  boost::random::uniform_real_distribution<double> u(-1.0, 1.0);
  long replaced = 0, dropped = 0;
  for (int k = 0; k < 20000; ++k) {
    const double t = 0.01 * k;
    BasisVec sigma(p);
    for (int i = 0; i < p - 1; ++i) sigma[i] = std::tanh(std::sin((0.3 + 0.1 * i) * t) + 0.3 * u(rng));
    sigma[p - 1] = 1.0;
    Vec x(n), v(n);
    x << u(rng), u(rng), u(rng);
    v << u(rng), u(rng), u(rng);
    const HistoryStackState before = s;
    const StackEvent e = stack.Record(s, t, x, sigma, true, v);
    if (e != StackEvent::kReplaced && e != StackEvent::kRejected) continue;
    // The window that closed, summed as Record sums it (trapezoid over the last tick).
    BasisVec Y = before.window_Y;
    for (int i = 0; i < p; ++i) Y[i] += 0.5 * (before.last_sigma[i] + sigma[i]) * (t - before.last_time_s);
    double best = 0.0;
    const int choice = UnscreenedChoice(before, Y, best);
    SCOPED_TRACE(::testing::Message() << "tick " << k);
    ASSERT_EQ(e == StackEvent::kReplaced, choice >= 0);
    EXPECT_EQ(s.lambda_min, best);
    if (choice >= 0) {
      EXPECT_EQ(Eigen::VectorXd(s.Y[static_cast<std::size_t>(choice)]), Eigen::VectorXd(Y));
      ++replaced;
    } else {
      ++dropped;
    }
  }
  EXPECT_TRUE(s.excited);
  EXPECT_GT(replaced, 20);
  EXPECT_GT(dropped, 20);
}

TEST(HistoryStack, ExcitationTimeIsTheFirstTickAboveThresholdAndLatched) {
  const int p = 3;
  const HistoryStack stack(p, 1, {.capacity = 3, .window_s = 0.1, .excitation_threshold = 1e-4});
  HistoryStackState s = stack.MakeState();
  boost::random::mt19937_64 rng(5);
  boost::random::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec v = Vec::Zero(1);
  double crossed_at = -1.0;
  for (int k = 0; k < 400; ++k) {
    const double t = 0.01 * k;
    BasisVec sigma(p);
    sigma << std::sin(7 * t), std::cos(4 * t), 1.0;
    Vec x(1);
    x << u(rng);
    const bool was = s.excited;
    stack.Record(s, t, x, sigma, k % 100 < 70, v);
    if (!was && s.excited) crossed_at = t;
    if (s.excited) {
      EXPECT_DOUBLE_EQ(s.excitation_time_s, crossed_at);
    } else {
      EXPECT_LT(s.lambda_min, 1e-4);
    }
  }
  ASSERT_GT(crossed_at, 0.0);
  EXPECT_GE(s.lambda_min, 1e-4);
}

}  // namespace
}  // namespace dwell::learning
