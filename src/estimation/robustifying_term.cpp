#include "dwell/estimation/robustifying_term.hpp"

#include <Eigen/Eigenvalues>

#include "dwell/math/validate.hpp"

namespace dwell::estimation {
namespace {

constexpr std::string_view kSlidingWhere = "observer robustifying term, sliding mode (3-6)/(4-19)";
constexpr std::string_view kHighGainWhere = "observer robustifying term, high gain (footnote 1, ch. 3)";

double SgnOf(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }  // sgn(0) = 0

}  // namespace

void Sgn(const Vec& x, Vec& out) {
  out.resize(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    out[i] = SgnOf(x[i]);
  }
}

std::string_view ToString(RobustifyingForm form) {
  switch (form) {
    case RobustifyingForm::kSlidingMode: return "sliding_mode";
    case RobustifyingForm::kHighGain: return "high_gain";
  }
  return "unknown";
}

bool ParseRobustifyingForm(std::string_view text, RobustifyingForm* form) {
  if (text == "sliding_mode") {
    *form = RobustifyingForm::kSlidingMode;
    return true;
  }
  if (text == "high_gain") {
    *form = RobustifyingForm::kHighGain;
    return true;
  }
  return false;
}

RobustifyingTerm::RobustifyingTerm(RobustifyingForm form, const Mat& gain, double d_bar, double epsilon,
                                   double min_eigenvalue)
    : form_(form),
      gain_(gain),
      effective_gain_(gain),
      d_bar_(d_bar),
      epsilon_(epsilon),
      min_gain_eigenvalue_(min_eigenvalue),
      max_effective_eigenvalue_(0.0) {
  if (form_ == RobustifyingForm::kHighGain) {
    // footnote 1, ch. 3: K + d̄²/ε I
    effective_gain_.diagonal().array() += d_bar_ * d_bar_ / epsilon_;
  }
  scalar_effective_gain_ = detail::ScalarOf(effective_gain_);
  const Eigen::SelfAdjointEigenSolver<Mat> eig(effective_gain_, Eigen::EigenvaluesOnly);
  max_effective_eigenvalue_ = eig.eigenvalues().maxCoeff();
}

RobustifyingTerm RobustifyingTerm::SlidingMode(const Mat& gain, double d_bar) {
  const auto ev = detail::RequireSymmetricPositiveDefinite(kSlidingWhere, "gain", gain, -1);
  detail::RequireNonNegative(kSlidingWhere, "d_bar", d_bar);
  return RobustifyingTerm(RobustifyingForm::kSlidingMode, gain, d_bar, 0.0, ev.min);
}

RobustifyingTerm RobustifyingTerm::SlidingMode(int dim, double gain, double d_bar) {
  return SlidingMode(detail::ScalarGain(kSlidingWhere, "gain", dim, gain), d_bar);
}

RobustifyingTerm RobustifyingTerm::HighGain(const Mat& gain, double d_bar, double epsilon) {
  const auto ev = detail::RequireSymmetricPositiveDefinite(kHighGainWhere, "gain", gain, -1);
  detail::RequireNonNegative(kHighGainWhere, "d_bar", d_bar);
  detail::RequirePositive(kHighGainWhere, "epsilon", epsilon);
  return RobustifyingTerm(RobustifyingForm::kHighGain, gain, d_bar, epsilon, ev.min);
}

RobustifyingTerm RobustifyingTerm::HighGain(int dim, double gain, double d_bar, double epsilon) {
  return HighGain(detail::ScalarGain(kHighGainWhere, "gain", dim, gain), d_bar, epsilon);
}

void RobustifyingTerm::Compute(const Vec& e_tilde, Vec& v_r) const {
  const bool sliding = form_ == RobustifyingForm::kSlidingMode;
  if (scalar_effective_gain_) {
    // K = k I: componentwise, the same sums as the matrix product (its off-diagonal terms are zeros).
    const double k = *scalar_effective_gain_;
    v_r.resize(e_tilde.rows());
    ForEachEntry(e_tilde.rows(), [&](Eigen::Index i) {
      const double e = e_tilde[i];
      v_r[i] = sliding ? k * e + d_bar_ * SgnOf(e)  // (3-6)/(4-19): v_r = K ẽ + d̄ sgn(ẽ)
                       : k * e;                     // footnote 1, ch. 3: v_r = (K + d̄²/ε I) ẽ
    });
  } else if (sliding) {
    // (3-6)/(4-19): v_r = K ẽ + d̄ sgn(ẽ)
    Vec sgn;
    Sgn(e_tilde, sgn);
    v_r = gain_ * e_tilde + d_bar_ * sgn;
  } else {
    // footnote 1, ch. 3: v_r = (K + d̄²/ε I) ẽ
    v_r = effective_gain_ * e_tilde;
  }
}

}  // namespace dwell::estimation
