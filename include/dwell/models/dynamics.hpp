#pragma once
/// A control-affine agent ẋ = f(x, t) + B(x) u + d: the drift f (Drift) and
/// the input map B (InputMap) joined, with state dimension n and input
/// dimension m. Chapter 3/4's holonomic agent (3-1)/(4-1) is B = I (a Drift
/// alone); chapter 2's unicycle (2-1) and chapter 5's explorer (5-47) are
/// f = 0 with B = S(q) (2-3); chapter 5's relay (5-2) is B = I with an
/// unknown f.
///
/// Evaluation orders, fixed so that B = I reproduces the holonomic code's
/// floating-point results bit for bit:
///   without d: f(x, t) + (B(x) u)            (estimator: (3-7), (2-8) before proj)
///   with d:    f(x, t) + ((B(x) u) + d)      (plant: (3-1), (2-1))
/// and IdentityInput::Apply returns u exactly. Consumers (sim::Plant,
/// estimation::Estimator) still detect holonomic() once at construction and
/// run their existing holonomic code.
///
/// Immutable; Evaluate never allocates. Not for inputs that enter
/// non-affinely (ẋ = f(x, u)): those are not expressible here.

#include <memory>
#include <string>

#include "dwell/math/vector.hpp"
#include "dwell/models/drift.hpp"
#include "dwell/models/input_map.hpp"

namespace dwell::models {

class Dynamics {
 public:
  /// The holonomic agent: B = I (IdentityInput of the drift's dimension).
  /// @throws dwell::InvalidParameter ("drift") when drift is null.
  explicit Dynamics(std::shared_ptr<const Drift> drift);
  /// f and B of the same state dimension n.
  /// @throws dwell::InvalidParameter naming "drift", "input_map" or "input_map.dim".
  Dynamics(std::shared_ptr<const Drift> drift, std::shared_ptr<const InputMap> input_map);

  /// State dimension n.
  int dim() const { return dim_; }
  /// Input dimension m.
  int input_dim() const { return input_dim_; }
  /// B = I_n exactly (InputMap::IsIdentity).
  bool holonomic() const { return holonomic_; }
  /// B does not depend on x.
  bool input_state_independent() const { return state_independent_; }
  /// f and B do not depend on t (B never does; f by Drift::TimeInvariant).
  bool TimeInvariant() const { return drift_->TimeInvariant(); }

  const Drift& drift() const { return *drift_; }
  const InputMap& input_map() const { return *input_map_; }
  const std::shared_ptr<const Drift>& drift_ptr() const { return drift_; }
  const std::shared_ptr<const InputMap>& input_map_ptr() const { return input_map_; }

  /// ẋ = f(x, t) + B(x) u, into dxdt (resized to n). u has m rows. dxdt must not alias x or u.
  void Evaluate(const Vec& x, double t, const Vec& u, Vec& dxdt) const;
  /// ẋ = f(x, t) + (B(x) u + d), into dxdt; d has n rows. dxdt must not alias x, u or d.
  void Evaluate(const Vec& x, double t, const Vec& u, const Vec& d, Vec& dxdt) const;

  /// A Lipschitz constant in x of x ↦ f(x, t) + B(x) u for this u:
  /// c + L_B ‖u‖ (c: Drift::LipschitzConstant, L_B: InputMap::LipschitzConstant);
  /// +infinity when either is unknown.
  double LipschitzConstant(const Vec& u) const;

  /// e.g. "linear A = 0.5 I3; input identity, n = 3".
  std::string Describe() const;

 private:
  std::shared_ptr<const Drift> drift_;
  std::shared_ptr<const InputMap> input_map_;
  int dim_ = 0, input_dim_ = 0;
  bool holonomic_ = false, state_independent_ = false;
};

}  // namespace dwell::models
