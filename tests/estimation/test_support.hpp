#pragma once
// Test-local drifts and a true-plant integrator for the estimation and control
// tests. The plant is integrated independently of the code under test: an
// adaptive Dormand–Prince 5(4) stepper (Boost.Odeint) at tight tolerances,
// not the fixed-step RK4 the estimator uses. The integrator and the
// eigen-decompositions are compiled once (test_support.cpp, library
// dwell_test_support): instantiated in each test they cost seconds of compile time.

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <utility>

#include "dwell/math/vector.hpp"
#include "dwell/models/drift.hpp"

namespace dwell::testing {

/// f(x, t) = A x, Lipschitz constant ‖A‖₂ (A symmetric in these tests, so the
/// largest |eigenvalue|).
class LinearTestDrift final : public models::Drift {
 public:
  explicit LinearTestDrift(Mat A);
  int dim() const override { return static_cast<int>(A_.rows()); }
  void Evaluate(const Vec& x, double /*t*/, Vec& f) const override { f = A_ * x; }
  double LipschitzConstant() const override { return lipschitz_; }
  std::string Describe() const override { return "test linear drift"; }

 private:
  Mat A_;
  double lipschitz_;
};

/// f_i(x, t) = c sin(x_i + t): nonlinear, time-varying, Lipschitz constant c
/// (its Jacobian is diag(c cos(x_i + t))).
class SineDrift final : public models::Drift {
 public:
  SineDrift(int dim, double c) : dim_(dim), c_(c) {}
  int dim() const override { return dim_; }
  void Evaluate(const Vec& x, double t, Vec& f) const override {
    f.resize(dim_);
    for (int i = 0; i < dim_; ++i) f[i] = c_ * std::sin(x[i] + t);
  }
  double LipschitzConstant() const override { return c_; }
  std::string Describe() const override { return "test sine drift"; }

 private:
  int dim_;
  double c_;
};

/// f = 0.
class ZeroTestDrift final : public models::Drift {
 public:
  explicit ZeroTestDrift(int dim) : dim_(dim) {}
  int dim() const override { return dim_; }
  void Evaluate(const Vec& /*x*/, double /*t*/, Vec& f) const override { f.setZero(dim_); }
  double LipschitzConstant() const override { return 0.0; }
  std::string Describe() const override { return "test zero drift"; }

 private:
  int dim_;
};

/// The right-hand side ẋ = rhs(x, t) written into dxdt.
using Rhs = std::function<void(const Vec& x, double t, Vec& dxdt)>;

/// Integrates ẋ = rhs(x, t) over [t0, t1] adaptively (abs/rel tolerance 1e-12).
void IntegrateAccurately(const Rhs& rhs, Vec& x, double t0, double t1);

/// The true plant (3-1) over one tick: ẋ = f(x, t) + v + d with v and d held.
void PlantTick(const models::Drift& plant, double t, double dt, const Vec& v, const Vec& d, Vec& x);

/// A disturbance drawn uniformly from the ball ‖d‖ <= d_bar (seeded).
inline Vec UniformInBall(std::mt19937_64& rng, int dim, double d_bar) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Vec direction(dim);
  for (int i = 0; i < dim; ++i) direction[i] = normal(rng);
  const double radius = d_bar * std::pow(uniform(rng), 1.0 / dim);
  return direction.normalized() * radius;
}

/// The worst disturbance for the estimation error: d̄ in the direction of ẽ
/// (it maximises ẽᵀd in V̇ = ẽᵀẽ̇); zero when ẽ = 0.
inline Vec Adversarial(const Vec& e_tilde, double d_bar) {
  const double norm = e_tilde.norm();
  return norm > 0.0 ? Vec(e_tilde * (d_bar / norm)) : Vec(Vec::Zero(e_tilde.rows()));
}

/// exp(−K T) for symmetric K.
Mat ExpNegative(const Mat& K, double T);

inline Vec Vec3(double a, double b, double c) {
  Vec v(3);
  v << a, b, c;
  return v;
}

}  // namespace dwell::testing
