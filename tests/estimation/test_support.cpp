#include "test_support.hpp"

#include <Eigen/Eigenvalues>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

namespace dwell::testing {

LinearTestDrift::LinearTestDrift(Mat A) : A_(std::move(A)) {
  const Eigen::SelfAdjointEigenSolver<Mat> eig(A_, Eigen::EigenvaluesOnly);
  lipschitz_ = eig.eigenvalues().cwiseAbs().maxCoeff();
}

void IntegrateAccurately(const Rhs& rhs, Vec& x, double t0, double t1) {
  namespace odeint = boost::numeric::odeint;
  using Dopri5 = odeint::runge_kutta_dopri5<Vec, double, Vec, double, odeint::vector_space_algebra>;
  auto system = [&rhs](const Vec& state, Vec& dxdt, double t) { rhs(state, t, dxdt); };
  odeint::integrate_adaptive(odeint::make_controlled(1e-12, 1e-12, Dopri5()), system, x, t0, t1, (t1 - t0) / 8.0);
}

void PlantTick(const models::Drift& plant, double t, double dt, const Vec& v, const Vec& d, Vec& x) {
  IntegrateAccurately(
      [&](const Vec& state, double time, Vec& dxdt) {
        plant.Evaluate(state, time, dxdt);
        dxdt += v + d;
      },
      x, t, t + dt);
}

Mat ExpNegative(const Mat& K, double T) {
  const Eigen::SelfAdjointEigenSolver<Mat> eig(K);
  const Vec decay = (-T * eig.eigenvalues()).array().exp().matrix();
  return eig.eigenvectors() * decay.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace dwell::testing
