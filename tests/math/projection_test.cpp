// Law tests of the smooth projection operator (math/projection.hpp; KKK 1995
// Appendix E, the proj of (2-8) and (5-29)), over every set dwell ships: the
// norm ball on a 3-vector, the norm ball on a 12 x 3 weight matrix (Ŵ of
// (5-29), flattened, with a diagonal Γ) and the (x, y) box of (2-8).
//  - identity inside Π, and outside Π for inward updates;
//  - θ̇ = proj(τ) (Boost.Odeint, Dormand–Prince) never leaves Π_δ for random
//    piecewise-constant τ sequences pushing outwards (and does reach its edge,
//    so the check can fail);
//  - (θ − θ*)ᵀ Γ⁻¹ (proj(τ) − τ) <= 0 for random θ* ∈ Π, θ ∈ Π_δ, τ;
//  - continuity in θ across ∂Π: ‖proj(τ) − τ‖ = O(P(θ)), c → 0 at P = 0;
//  - at P >= δ the outward part is removed entirely (∇Pᵀ proj(τ) = 0);
//  - size mismatches return false, bad parameters throw one line; no heap.
// Seeded Boost.Random streams throughout.

#include "dwell/math/projection.hpp"

#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "dwell/math/vector.hpp"
#include "../support/allocation_counter.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::math {
namespace {

using Eigen::VectorXd;
using dwell::testing::MessageOf;

/// One set under test, behind a uniform face: P/δ (<= 0 in Π, <= 1 in Π_δ),
/// proj, ∇P (for the continuity and c = 1 checks), and samplers.
struct Case {
  std::string name;
  Eigen::Index size;
  VectorXd gamma;  ///< empty: Γ = I
  std::function<double(const VectorXd&)> normalized;  // P(θ)/δ (box: the worst component)
  std::function<void(const VectorXd&, const VectorXd&, VectorXd&)> project;
  std::function<VectorXd(const VectorXd&)> outward;  // a direction with ∇Pᵀ(·) > 0 where P > 0
};

const NormBall kBall(2.0, 0.25);
const NormBall kWeights(2.0, 0.1);  // W̄ = 2.0, as §5.5's simulation
const ComponentBox kRoom({0, 1}, {-3.0, -1.5}, {2.0, 1.5}, 0.2);

VectorXd GammaForWeights() {
  // Γ ∈ R^{L×L} diagonal, L = 12, applied to Ŵ ∈ R^{12×3}: vec(ΓX) = (I_3 ⊗ Γ) vec(X).
  VectorXd diagonal(12);
  for (int i = 0; i < 12; ++i) diagonal[i] = 0.5 + 0.125 * i;
  VectorXd gamma(36);
  for (int column = 0; column < 3; ++column) gamma.segment(12 * column, 12) = diagonal;
  return gamma;
}

std::vector<Case> Cases() {
  std::vector<Case> cases;
  cases.push_back({"ball in R^3, Gamma = I", 3, VectorXd(),
                   [](const VectorXd& t) { return kBall.Value(t) / kBall.delta(); },
                   [](const VectorXd& t, const VectorXd& tau, VectorXd& out) { ASSERT_TRUE(Project(kBall, t, tau, out)); },
                   [](const VectorXd& t) { return VectorXd(t); }});
  const VectorXd gamma = GammaForWeights();
  cases.push_back({"Frobenius ball on W (12 x 3), diagonal Gamma", 36, gamma,
                   [](const VectorXd& t) { return kWeights.Value(t) / kWeights.delta(); },
                   [gamma](const VectorXd& t, const VectorXd& tau, VectorXd& out) {
                     // Ŵ as a matrix, handed over as a map of its entries.
                     Eigen::MatrixXd W = Eigen::Map<const Eigen::MatrixXd>(t.data(), 12, 3);
                     const Eigen::Map<const VectorXd> flat(W.data(), W.size());
                     ASSERT_TRUE(Project(kWeights, flat, tau, gamma, out));
                   },
                   [](const VectorXd& t) { return VectorXd(t); }});
  cases.push_back({"(x, y) box of (2-8) on (x, y, theta), Gamma = I", 3, VectorXd(),
                   [](const VectorXd& t) { return kRoom.NormalizedValue(t); },
                   [](const VectorXd& t, const VectorXd& tau, VectorXd& out) { ASSERT_TRUE(kRoom.Project(t, tau, out)); },
                   [](const VectorXd& t) {
                     VectorXd d = VectorXd::Zero(3);
                     d[0] = t[0] - (-0.5);  // away from the box's middle
                     d[1] = t[1];
                     return d;
                   }});
  return cases;
}

class Sampler {
 public:
  explicit Sampler(unsigned seed) : rng_(seed) {}
  double Uniform(double a, double b) { return boost::random::uniform_real_distribution<double>(a, b)(rng_); }
  VectorXd Gaussian(Eigen::Index n, double sigma) {
    boost::random::normal_distribution<double> normal(0.0, sigma);
    VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = normal(rng_);
    return v;
  }
  /// A point with P/δ in [lo, hi] of `c` (rejection over scaled Gaussians).
  VectorXd PointWith(const Case& c, double lo, double hi) {
    for (;;) {
      const VectorXd v = Gaussian(c.size, Uniform(0.1, 2.5));
      const double value = c.normalized(v);
      if (value >= lo && value <= hi) return v;
    }
  }

 private:
  boost::random::mt19937 rng_;
};

// ---------------------------------------------------------------------------

TEST(Projection, IsTheIdentityInsideTheSet) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    Sampler sampler(11);
    for (int trial = 0; trial < 500; ++trial) {
      const VectorXd theta = sampler.PointWith(c, -50.0, 0.0);
      const VectorXd tau = sampler.Gaussian(c.size, 5.0);
      VectorXd out(c.size);
      c.project(theta, tau, out);
      ASSERT_EQ(out, tau);  // bit for bit
    }
  }
}

TEST(Projection, PassesInwardUpdatesUnchangedOutsideTheSet) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    Sampler sampler(12);
    for (int trial = 0; trial < 300; ++trial) {
      const VectorXd theta = sampler.PointWith(c, 0.05, 1.5);
      VectorXd tau = sampler.Gaussian(c.size, 5.0);
      const VectorXd n = c.outward(theta);
      if (tau.dot(n) > 0.0) tau -= 2.0 * tau.dot(n) / n.squaredNorm() * n;  // reflect inwards
      if (c.name.find("box") != std::string::npos) {  // per component: each constrained entry inwards
        for (int i : {0, 1})
          if (tau[i] * n[i] > 0.0) tau[i] = -tau[i];
      }
      VectorXd out(c.size);
      c.project(theta, tau, out);
      ASSERT_EQ(out, tau);
    }
  }
}

// On P >= δ the exact flow has Ṗ = 0 (c = 1), so the integrator's local errors
// accumulate there: measured worst P/δ − 1 over these runs is 2.9e-7 at
// rtol = atol = 1e-12 and 4.8e-6 at 1e-10 (it scales with the tolerance, as an
// integration error does; a wrong c would grow with time instead). The box
// stays within 3e-12 (its boundary is flat). 1e-6 keeps a 3x margin.
constexpr double kFlowTolerance = 1e-6;

TEST(Projection, TheProjectedFlowNeverLeavesTheEnlargedSet) {
  namespace odeint = boost::numeric::odeint;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    for (unsigned seed = 1; seed <= 5; ++seed) {
      Sampler sampler(100 + seed);
      std::vector<double> state(static_cast<std::size_t>(c.size));
      const VectorXd start = sampler.PointWith(c, -1.0, 0.0);
      for (Eigen::Index i = 0; i < c.size; ++i) state[static_cast<std::size_t>(i)] = start[i];
      double worst = -1e300;
      for (int piece = 0; piece < 40; ++piece) {
        // τ held for 0.25 s: a random direction plus a push away from the set's middle.
        const VectorXd noise = sampler.Gaussian(c.size, 3.0);
        const VectorXd here = Eigen::Map<const VectorXd>(state.data(), c.size);
        VectorXd push = c.outward(here);
        if (push.norm() > 0.0) push *= 4.0 / push.norm();
        const VectorXd tau = noise + push;
        const auto rhs = [&](const std::vector<double>& x, std::vector<double>& dxdt, double /*t*/) {
          const VectorXd theta = Eigen::Map<const VectorXd>(x.data(), c.size);
          VectorXd out(c.size);
          c.project(theta, tau, out);
          for (Eigen::Index i = 0; i < c.size; ++i) dxdt[static_cast<std::size_t>(i)] = out[i];
        };
        const auto observe = [&](const std::vector<double>& x, double /*t*/) {
          const VectorXd theta = Eigen::Map<const VectorXd>(x.data(), c.size);
          const double value = c.normalized(theta);
          worst = std::max(worst, value);
          ASSERT_LE(value, 1.0 + kFlowTolerance) << "left Pi_delta at piece " << piece;
        };
        odeint::integrate_adaptive(odeint::make_controlled(1e-12, 1e-12, odeint::runge_kutta_dopri5<std::vector<double>>()),
                                   rhs, state, 0.0, 0.25, 1e-3, observe);
      }
      // The pushes must have driven θ to the edge of Π_δ, or the bound was never tested.
      EXPECT_GT(worst, 0.95) << "seed " << seed;
    }
  }
}

TEST(Projection, NeverIncreasesTheParameterErrorLyapunovFunction) {
  // (θ − θ*)ᵀ Γ⁻¹ (proj(τ) − τ) <= 0 for every θ* ∈ Π: KKK Lemma E.1 (iii).
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    Sampler sampler(13);
    int active = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      const VectorXd target = sampler.PointWith(c, -50.0, 0.0);  // θ* ∈ Π
      const VectorXd theta = sampler.PointWith(c, -0.5, 1.0);    // θ ∈ Π_δ
      const VectorXd tau = sampler.Gaussian(c.size, 5.0);
      VectorXd out(c.size);
      c.project(theta, tau, out);
      const VectorXd change = out - tau;
      if (change.norm() > 0.0) ++active;
      double inner = 0.0;
      for (Eigen::Index i = 0; i < c.size; ++i)
        inner += (theta[i] - target[i]) * change[i] / (c.gamma.size() == 0 ? 1.0 : c.gamma[i]);
      ASSERT_LE(inner, 1e-12 * (1.0 + theta.norm() * tau.norm())) << "trial " << trial;
    }
    EXPECT_GT(active, 200);  // the projection acted often enough for the law to mean something
  }
}

TEST(Projection, IsContinuousAcrossTheBoundary) {
  // On ∂Π, P = 0 so c = 0 and proj(τ) = τ; just outside, ‖proj(τ) − τ‖ <= ‖τ‖ c(θ) ∝ P(θ) → 0.
  const VectorXd boundary = (VectorXd(3) << 1.2, -1.6, 0.0).finished();  // ‖·‖ = 2 = θ̄
  ASSERT_NEAR(kBall.Value(boundary), 0.0, 1e-15);
  const VectorXd tau = (VectorXd(3) << 1.0, -0.5, 2.0).finished();  // ∇Pᵀτ = 2 (1.2 + 0.8) > 0
  VectorXd out(3);
  ASSERT_TRUE(Project(kBall, boundary, tau, out));
  EXPECT_EQ(out, tau);
  std::vector<double> ratios;
  for (double h = 1e-2; h >= 1e-8; h /= 10.0) {
    const VectorXd outside = boundary * (1.0 + h);
    ASSERT_TRUE(Project(kBall, outside, tau, out));
    const double jump = (out - tau).norm();
    EXPECT_LE(jump, tau.norm() * kBall.Value(outside) / kBall.delta() * (1.0 + 1e-12));
    ratios.push_back(jump / h);
    const VectorXd inside = boundary * (1.0 - h);
    ASSERT_TRUE(Project(kBall, inside, tau, out));
    EXPECT_EQ(out, tau);
  }
  // Linear in the distance: the difference quotient settles (a jump would make it blow up).
  EXPECT_NEAR(ratios.back(), ratios[ratios.size() - 2], 1e-3 * ratios.back());

  // The box: one component just past its upper bound.
  const VectorXd edge = (VectorXd(3) << 2.0, 0.0, 0.3).finished();
  const VectorXd push = (VectorXd(3) << 1.0, 1.0, 1.0).finished();
  ASSERT_TRUE(kRoom.Project(edge, push, out));
  EXPECT_EQ(out, push);
  for (double h : {1e-4, 1e-6, 1e-8}) {
    const VectorXd past = edge + h * VectorXd::Unit(3, 0);
    ASSERT_TRUE(kRoom.Project(past, push, out));
    EXPECT_GT(out[0], 1.0 - 1e-3);  // (1 − c) τ_x with c ∝ h
    EXPECT_LT(out[0], 1.0);
    EXPECT_EQ(out[1], 1.0);
    EXPECT_EQ(out[2], 1.0);
  }
}

TEST(Projection, RemovesTheWholeOutwardPartAtTheEdgeOfTheEnlargedSet) {
  const VectorXd gamma = (VectorXd(3) << 0.5, 1.0, 3.0).finished();
  Sampler sampler(14);
  for (int trial = 0; trial < 200; ++trial) {
    VectorXd theta = sampler.Gaussian(3, 1.0);
    theta *= (kBall.radius() + kBall.margin() * sampler.Uniform(1.0, 2.0)) / theta.norm();  // P >= δ
    const VectorXd tau = theta + sampler.Gaussian(3, 0.5);  // outward
    if (theta.dot(tau) <= 0.0) continue;
    VectorXd out(3);
    ASSERT_TRUE(Project(kBall, theta, tau, gamma, out));
    EXPECT_NEAR(theta.dot(out), 0.0, 1e-12 * theta.norm() * tau.norm());  // ∇Pᵀ proj(τ) = 0
  }
}

TEST(Projection, RejectsMismatchedSizesWithoutTouchingTheOutput) {
  const VectorXd theta = VectorXd::Constant(3, 5.0), tau = VectorXd::Ones(3);
  VectorXd out = VectorXd::Constant(2, 7.0);
  EXPECT_FALSE(Project(kBall, theta, tau, out));
  EXPECT_EQ(out, VectorXd::Constant(2, 7.0));
  VectorXd out3 = VectorXd::Constant(3, 7.0);
  EXPECT_FALSE(Project(kBall, theta, tau, VectorXd::Ones(2), out3));
  EXPECT_FALSE(Project(kBall, theta, VectorXd::Ones(4), out3));
  EXPECT_EQ(out3, VectorXd::Constant(3, 7.0));
  EXPECT_FALSE(kRoom.Project(VectorXd::Zero(1), VectorXd::Zero(1), out3.head(1)));  // component 1 missing
  // out may alias τ.
  VectorXd in_place = tau;
  ASSERT_TRUE(Project(kBall, theta, in_place, in_place));
  VectorXd separate(3);
  ASSERT_TRUE(Project(kBall, theta, tau, separate));
  EXPECT_EQ(in_place, separate);
}

TEST(Projection, BadParametersThrowOneLine) {
  EXPECT_EQ(MessageOf([] { NormBall(0.0, 0.1); }).second, "NormBall: radius = 0 is invalid; expected > 0");
  EXPECT_EQ(MessageOf([] { NormBall(1.0, -1.0); }).second, "NormBall: margin = -1 is invalid; expected > 0");
  EXPECT_EQ(MessageOf([] { ComponentBox({0, 0}, {0, 0}, {1, 1}, 0.1); }).second,
            "ComponentBox: components = [0, 0] is invalid; expected distinct indices >= 0");
  EXPECT_EQ(MessageOf([] { ComponentBox({0}, {0, 1}, {1}, 0.1); }).second,
            "ComponentBox: lower/upper = 2 and 1 bounds is invalid; expected 1 each (one per component)");
  EXPECT_EQ(MessageOf([] { ComponentBox({0}, {1}, {1}, 0.1); }).second,
            "ComponentBox: upper[0] = 1 is invalid; expected > lower[0] = 1");
  EXPECT_EQ(MessageOf([] { ComponentBox({0}, {0}, {1}, 0.0); }).second,
            "ComponentBox: margin = 0 is invalid; expected > 0");
  EXPECT_EQ(MessageOf([] { Interval(0.0, 1.0, std::nan("")); }).second,
            "Interval: margin = nan is invalid; expected a finite number");
}

TEST(Projection, TouchesNoHeap) {
  if (!kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting needs glibc without ASan";
  Vec theta(3), tau(3), out(3);
  theta << 2.1, 0.2, -0.1;
  tau << 1.0, 0.5, 0.0;
  const VectorXd gamma = VectorXd::Constant(3, 2.0);
  Eigen::MatrixXd W = Eigen::MatrixXd::Constant(12, 3, 0.6);
  Eigen::MatrixXd W_dot = Eigen::MatrixXd::Constant(12, 3, 1.0), W_out(12, 3);
  const dwell::testing::AllocationCounter counter;
  bool ok = Project(kBall, theta, tau, out);
  ok = Project(kBall, theta, tau, gamma, out) && ok;
  ok = kRoom.Project(theta, tau, out) && ok;
  ok = Project(kWeights, Eigen::Map<const VectorXd>(W.data(), W.size()), Eigen::Map<const VectorXd>(W_dot.data(), 36),
               Eigen::Map<VectorXd>(W_out.data(), 36)) &&
       ok;
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(ok);
  EXPECT_LT(W_out(0, 0), 1.0);  // ‖W‖_F = 0.6 √36 = 3.6 > W̄ + ε: the projection acted
}

}  // namespace
}  // namespace dwell::math
