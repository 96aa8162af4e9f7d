#pragma once
/// The smooth projection operator of Krstić, Kanellakopoulos and Kokotović,
/// *Nonlinear and Adaptive Control Design* (1995), Appendix E: the "proj" of
/// the predictor (2-8) (keep (x̂, ŷ) in a box) and of the weight update
/// (5-29) (keep ‖Ŵ‖_F <= W̄, Assumption 5.7).
///
/// For a convex set Π = {θ : P(θ) <= 0} with P smooth and convex, the
/// enlarged set Π_δ = {θ : P(θ) <= δ} (δ > 0), a diagonal gain Γ > 0 and an
/// update τ that already carries Γ (the argument of (5-29) is Γσeᵀ, of (2-8)
/// S(q̂)v with Γ = I):
///
///   proj(τ) = τ                                        if P(θ) <= 0 or ∇Pᵀτ <= 0,
///   proj(τ) = τ − c(θ) Γ∇P ∇Pᵀτ / (∇PᵀΓ∇P)             otherwise,
///   c(θ) = min(1, P(θ)/δ).
///
/// Its properties (KKK Lemma E.1), each a law test in tests/math/projection_test.cpp:
///  (i)   θ̇ = proj(τ) with θ(0) ∈ Π_δ keeps θ(t) ∈ Π_δ (at P = δ, c = 1 removes
///        the outward part: Ṗ = ∇Pᵀτ (1 − c) <= 0);
///  (ii)  (θ − θ*)ᵀ Γ⁻¹ (proj(τ) − τ) <= 0 for every θ* ∈ Π (convexity:
///        ∇P(θ)ᵀ(θ − θ*) >= P(θ) − P(θ*) >= 0), so a Lyapunov function
///        ½ θ̃ᵀΓ⁻¹θ̃ loses nothing by the projection;
///  (iii) proj is continuous in θ (c → 0 as P → 0) and equals τ inside Π.
///
/// The sets dwell needs:
///  - NormBall: ‖θ‖ <= θ̄ for a parameter of any size, a matrix flattened (Ŵ is
///    L × n with L up to a few tens: pass Eigen::Map<const Eigen::VectorXd>(W.data(), W.size()),
///    and Γ's diagonal repeated per column, I_n ⊗ Γ); ‖θ‖ is then ‖Ŵ‖_F (5-29).
///  - ComponentBox: lo_i <= θ_i <= hi_i on chosen components (the (x, y) box of
///    (2-8)), the product of one interval set per component. With Γ diagonal
///    the product's projection is the per-component one, and (i)-(iii) hold
///    component by component (the sum of the (ii) terms is <= 0).
/// Each is parameterised by its size and a margin ε > 0 in the same units:
/// Π_δ is the set grown by ε (‖θ‖ <= θ̄ + ε; lo_i − ε <= θ_i <= hi_i + ε).
///
/// Per call: allocation-free, never throws; vectors are any contiguous Eigen
/// vectors or maps (dwell::Vec, Eigen::VectorXd, a Map of a matrix). A size
/// mismatch returns false and leaves `out` untouched. `out` may alias τ, not θ.
/// Not for: non-convex sets, or a non-diagonal Γ (not needed by any chapter).

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "dwell/math/validate.hpp"

namespace dwell::math {

using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;

/// A convex set Π = {P <= 0} given by P, the entries of ∇P and δ.
template <class Set>
concept SmoothConvexSet = requires(const Set& set, ConstVectorRef theta, Eigen::Index i) {
  { set.Value(theta) } -> std::convertible_to<double>;             // P(θ)
  { set.GradientEntry(theta, i) } -> std::convertible_to<double>;  // ∂P/∂θ_i
  { set.delta() } -> std::convertible_to<double>;                  // δ of Π_δ
};

/// KKK Appendix E, the proj of (2-8) and (5-29): out = proj(τ) at θ for the set
/// {P <= 0}, with Γ = diag(gamma) (gamma empty: Γ = I). True when computed;
/// false (out untouched) when the sizes of θ, τ, out (and gamma, if given) differ.
template <SmoothConvexSet Set>
bool Project(const Set& set, ConstVectorRef theta, ConstVectorRef tau, ConstVectorRef gamma, VectorRef out) {
  const Eigen::Index p = theta.size();
  if (tau.size() != p || out.size() != p || (gamma.size() != 0 && gamma.size() != p)) return false;
  const bool identity = gamma.size() == 0;
  const double value = set.Value(theta);
  double outward = 0.0;  // ∇Pᵀτ
  double weight = 0.0;   // ∇PᵀΓ∇P
  if (value > 0.0) {
    for (Eigen::Index i = 0; i < p; ++i) {
      const double g = set.GradientEntry(theta, i);
      outward += g * tau[i];
      weight += (identity ? 1.0 : gamma[i]) * g * g;
    }
  }
  if (!(value > 0.0) || !(outward > 0.0) || !(weight > 0.0)) {
    if (out.data() != tau.data()) out = tau;  // proj(τ) = τ: inside Π or pointing inwards
    return true;
  }
  const double c = std::min(1.0, value / set.delta());  // c(θ) = min(1, P(θ)/δ)
  const double scale = c * outward / weight;
  for (Eigen::Index i = 0; i < p; ++i) {
    const double g = set.GradientEntry(theta, i);
    out[i] = tau[i] - scale * (identity ? 1.0 : gamma[i]) * g;  // τ − c Γ∇P ∇Pᵀτ / (∇PᵀΓ∇P)
  }
  return true;
}

/// Γ = I.
template <SmoothConvexSet Set>
bool Project(const Set& set, ConstVectorRef theta, ConstVectorRef tau, VectorRef out) {
  return Project(set, theta, tau, Eigen::VectorXd(), out);
}

/// Π = {‖θ‖ <= θ̄}: P(θ) = ‖θ‖² − θ̄², ∇P = 2θ, δ = (θ̄ + ε)² − θ̄² so that
/// Π_δ = {‖θ‖ <= θ̄ + ε}. For Ŵ ∈ R^{L×n} flattened, ‖θ‖ = ‖Ŵ‖_F (5-29).
class NormBall {
 public:
  /// @param radius θ̄ > 0 (W̄ of Assumption 5.7 for (5-29))
  /// @param margin ε > 0: how far past θ̄ the projected flow may go
  /// @throws dwell::InvalidParameter naming "radius" or "margin".
  NormBall(double radius, double margin) : radius_(radius), margin_(margin) {
    dwell::detail::RequirePositive("NormBall", "radius", radius);
    dwell::detail::RequirePositive("NormBall", "margin", margin);
    delta_ = margin * (2.0 * radius + margin);
  }
  double Value(ConstVectorRef theta) const { return theta.squaredNorm() - radius_ * radius_; }
  double GradientEntry(ConstVectorRef theta, Eigen::Index i) const { return 2.0 * theta[i]; }
  double delta() const { return delta_; }
  double radius() const { return radius_; }
  double margin() const { return margin_; }
  /// θ ∈ Π.
  bool Contains(ConstVectorRef theta) const { return Value(theta) <= 0.0; }
  /// θ ∈ Π_δ.
  bool ContainsEnlarged(ConstVectorRef theta) const { return Value(theta) <= delta_; }
  std::string Describe() const { return fmt::format("norm ball |theta| <= {} (margin {})", radius_, margin_); }

 private:
  double radius_, margin_, delta_ = 0.0;
};

/// One component's interval [lo, hi] as {P <= 0} with P(s) = (s − m)² − r²
/// (m, r: midpoint and half-width), δ = (r + ε)² − r² (Π_δ = [lo − ε, hi + ε]).
/// A 1-D SmoothConvexSet on a single entry; ComponentBox applies it per component.
class Interval {
 public:
  /// @throws dwell::InvalidParameter naming "lower", "upper" or "margin".
  Interval(double lower, double upper, double margin) {
    dwell::detail::RequireFinite("Interval", "lower", lower);
    dwell::detail::RequireFinite("Interval", "upper", upper);
    if (!(upper > lower)) dwell::detail::Fail("Interval", "upper", upper, fmt::format("> lower = {}", lower));
    dwell::detail::RequirePositive("Interval", "margin", margin);
    mid_ = 0.5 * (lower + upper);
    half_ = 0.5 * (upper - lower);
    delta_ = margin * (2.0 * half_ + margin);
  }
  double Value(ConstVectorRef s) const { return (s[0] - mid_) * (s[0] - mid_) - half_ * half_; }
  double GradientEntry(ConstVectorRef s, Eigen::Index /*i*/) const { return 2.0 * (s[0] - mid_); }
  double delta() const { return delta_; }

 private:
  double mid_ = 0.0, half_ = 0.0, delta_ = 0.0;
};

/// Π = {lo_k <= θ_{i_k} <= hi_k, k = 1..K} on chosen components i_k of θ; the
/// other components are free (their proj is the identity). (2-8): the (x, y)
/// components of q̂ = (x̂, ŷ, θ̂) kept in the room, S(q̂)v projected.
class ComponentBox {
 public:
  /// @param components distinct indices >= 0, one per constrained component
  /// @param lower, upper the bounds, lower < upper, one per component
  /// @param margin ε > 0 (Π_δ: each bound moved out by ε)
  /// @throws dwell::InvalidParameter naming the parameter.
  ComponentBox(std::vector<int> components, const std::vector<double>& lower, const std::vector<double>& upper,
               double margin)
      : components_(std::move(components)), margin_(margin) {
    constexpr const char* kWhere = "ComponentBox";
    dwell::detail::RequirePositive(kWhere, "margin", margin);
    if (components_.empty())
      dwell::detail::Fail(kWhere, "components", "[]", "at least one component index");
    if (lower.size() != components_.size() || upper.size() != components_.size())
      dwell::detail::Fail(kWhere, "lower/upper", fmt::format("{} and {} bounds", lower.size(), upper.size()),
                          fmt::format("{} each (one per component)", components_.size()));
    for (std::size_t k = 0; k < components_.size(); ++k) {
      const int i = components_[k];
      if (i < 0 || std::count(components_.begin(), components_.end(), i) > 1)
        dwell::detail::Fail(kWhere, "components", fmt::format("[{}]", fmt::join(components_, ", ")),
                            "distinct indices >= 0");
      dwell::detail::RequireFinite(kWhere, fmt::format("lower[{}]", k), lower[k]);
      dwell::detail::RequireFinite(kWhere, fmt::format("upper[{}]", k), upper[k]);
      if (!(upper[k] > lower[k]))
        dwell::detail::Fail(kWhere, fmt::format("upper[{}]", k), upper[k], fmt::format("> lower[{}] = {}", k, lower[k]));
      max_index_ = std::max(max_index_, i);
      intervals_.emplace_back(lower[k], upper[k], margin);
    }
  }

  /// out = proj(τ) at θ, per component (Γ = diag(gamma), empty: I). False (out
  /// untouched) when sizes differ or a component index is >= θ's size.
  bool Project(ConstVectorRef theta, ConstVectorRef tau, ConstVectorRef gamma, VectorRef out) const {
    const Eigen::Index p = theta.size();
    if (tau.size() != p || out.size() != p || (gamma.size() != 0 && gamma.size() != p) || max_index_ >= p)
      return false;
    if (out.data() != tau.data()) out = tau;  // free components: proj = identity
    for (std::size_t k = 0; k < components_.size(); ++k) {
      const Eigen::Index i = components_[k];
      if (gamma.size() == 0) {
        math::Project(intervals_[k], theta.segment(i, 1), tau.segment(i, 1), out.segment(i, 1));
      } else {
        math::Project(intervals_[k], theta.segment(i, 1), tau.segment(i, 1), gamma.segment(i, 1), out.segment(i, 1));
      }
    }
    return true;
  }
  bool Project(ConstVectorRef theta, ConstVectorRef tau, VectorRef out) const {
    return Project(theta, tau, Eigen::VectorXd(), out);
  }
  /// max_k P_k(θ)/δ_k: <= 0 in Π, <= 1 in Π_δ (for tests and monitors).
  double NormalizedValue(ConstVectorRef theta) const {
    double worst = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < components_.size(); ++k) {
      const auto s = theta.segment(components_[k], 1);
      worst = std::max(worst, intervals_[k].Value(s) / intervals_[k].delta());
    }
    return worst;
  }
  bool Contains(ConstVectorRef theta) const { return NormalizedValue(theta) <= 0.0; }
  bool ContainsEnlarged(ConstVectorRef theta) const { return NormalizedValue(theta) <= 1.0; }
  const std::vector<int>& components() const { return components_; }
  double margin() const { return margin_; }

 private:
  std::vector<int> components_;
  std::vector<Interval> intervals_;
  double margin_;
  int max_index_ = -1;
};

}  // namespace dwell::math
