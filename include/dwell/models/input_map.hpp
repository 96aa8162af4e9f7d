#pragma once
/// The input map B(x) of a control-affine agent ẋ = f(x, t) + B(x) u + d:
/// how a command u ∈ R^m moves the state x ∈ R^n.
///
/// - IdentityInput: B = I_n, m = n, the holonomic agent of chapters 3 and 4
///   (ẋ = f(x, t) + v + d, (3-1), (4-1)).
/// - ConstantInput: a state-independent B ∈ R^{n×m} (e.g. only some
///   components actuated).
/// - UnicycleInput: S(q) of (2-3), m = 2, q̇ = S(q) v = [v1 cos θ, v1 sin θ, v2]ᵀ
///   (2-1)-(2-4) on chosen components x, y, θ of the state; (5-47) is the same
///   map for the chapter 5 explorer. The heading is a plain real number: S
///   only reads cos θ and sin θ, nothing here wraps it, so a run that turns
///   past ±π keeps an unwrapped θ (a wrapped θ would jump by 2π and break the
///   estimate error ẽ_θ and any witness over θ).
///
/// The disturbance d stays in R^n (it enters the state, not the input (2-5)).
/// Implementations are immutable; Apply, Evaluate and ApplyJacobian never
/// allocate and never throw (dimensions are checked once, by Dynamics and
/// the Plant/Estimator constructors). Not for input saturation or actuator
/// dynamics: those belong to the controller or to the true plant's drift.

#include <limits>
#include <string>

#include "dwell/math/vector.hpp"

namespace dwell::models {

class InputMap {
 public:
  virtual ~InputMap() = default;
  /// State dimension n.
  virtual int dim() const = 0;
  /// Input dimension m (<= n in every map here).
  virtual int input_dim() const = 0;
  /// out = B(x) u. x has dim() rows, u input_dim() rows; out is resized to
  /// dim(). out must not alias x or u.
  virtual void Apply(const Vec& x, const Vec& u, Vec& out) const = 0;
  /// B(x), written into `B` (resized to dim() × input_dim()).
  virtual void Evaluate(const Vec& x, Mat& B) const = 0;
  /// ∂(B(x) u)/∂x for a fixed u, written into `J` (resized to dim() × dim()).
  virtual void ApplyJacobian(const Vec& x, const Vec& u, Mat& J) const = 0;
  /// True when B = I_n exactly (m = n): callers then take the holonomic
  /// arithmetic f + v unchanged (detected once, at construction).
  virtual bool IsIdentity() const { return false; }
  /// True when B does not depend on x (then B(x)u − B(y)u = 0).
  virtual bool StateIndependent() const { return false; }
  /// L_B with ‖B(x)u − B(y)u‖ <= L_B ‖u‖ ‖x − y‖ for all x, y, u (0 when B is
  /// state-independent), or +infinity when no such bound is known. The plant's
  /// reach test adds L_B ‖u‖ to the drift's Lipschitz constant (sim::Plant).
  virtual double LipschitzConstant() const { return std::numeric_limits<double>::infinity(); }
  /// Short description for logs and run metadata, e.g. "identity, n = 3".
  virtual std::string Describe() const = 0;
};

/// B = I_n: the holonomic input of (3-1)/(4-1), u = v ∈ R^n.
class IdentityInput final : public InputMap {
 public:
  /// @param dim n, 1..kMaxStateDim. @throws dwell::InvalidParameter ("dim").
  explicit IdentityInput(int dim);
  int dim() const override { return dim_; }
  int input_dim() const override { return dim_; }
  /// out = u (bit for bit).
  void Apply(const Vec& x, const Vec& u, Vec& out) const override;
  void Evaluate(const Vec& x, Mat& B) const override;
  /// Zero.
  void ApplyJacobian(const Vec& x, const Vec& u, Mat& J) const override;
  bool IsIdentity() const override { return true; }
  bool StateIndependent() const override { return true; }
  double LipschitzConstant() const override { return 0.0; }
  std::string Describe() const override;

 private:
  int dim_;
};

/// A constant B ∈ R^{n×m}, 1 <= m <= n <= kMaxStateDim.
class ConstantInput final : public InputMap {
 public:
  /// @throws dwell::InvalidParameter ("B") unless 1 <= m <= n <= kMaxStateDim and finite.
  explicit ConstantInput(Mat B);
  int dim() const override { return static_cast<int>(B_.rows()); }
  int input_dim() const override { return static_cast<int>(B_.cols()); }
  void Apply(const Vec& x, const Vec& u, Vec& out) const override;
  void Evaluate(const Vec& x, Mat& B) const override;
  /// Zero.
  void ApplyJacobian(const Vec& x, const Vec& u, Mat& J) const override;
  /// Never: a B that equals I is still applied as a product (use IdentityInput).
  bool IsIdentity() const override { return false; }
  bool StateIndependent() const override { return true; }
  double LipschitzConstant() const override { return 0.0; }
  std::string Describe() const override;
  const Mat& B() const { return B_; }

 private:
  Mat B_;
};

/// S(q) of (2-3) / (5-47): u = v = [v1, v2]ᵀ (linear and angular velocity,
/// (2-4)) moves the components (x, y, θ) of the state by
/// [v1 cos θ, v1 sin θ, v2]ᵀ (2-1); the other components are not actuated
/// (their rows of S are zero).
/// Indices of the unicycle's x, y and θ in the state (the pose q of (2-2)).
struct UnicycleComponents {
  int x = 0;
  int y = 1;
  int theta = 2;
};

class UnicycleInput final : public InputMap {
 public:
  using Components = UnicycleComponents;
  /// @param dim        n, 3..kMaxStateDim
  /// @param components the indices of x, y and θ: distinct, in [0, n)
  /// @throws dwell::InvalidParameter naming "dim" or "components".
  explicit UnicycleInput(int dim = 3, Components components = Components{});
  int dim() const override { return dim_; }
  int input_dim() const override { return 2; }
  /// (2-1)/(2-3): out = S(x) u.
  void Apply(const Vec& x, const Vec& u, Vec& out) const override;
  /// (2-3): S(x), n × 2.
  void Evaluate(const Vec& x, Mat& B) const override;
  /// ∂(S(x)u)/∂x: only the θ column is nonzero, [−v1 sin θ, v1 cos θ, 0]ᵀ.
  void ApplyJacobian(const Vec& x, const Vec& u, Mat& J) const override;
  /// ‖S(x)u − S(y)u‖ = |v1| |e^{iθ_x} − e^{iθ_y}| <= |v1| |θ_x − θ_y| <= ‖u‖ ‖x − y‖: L_B = 1.
  double LipschitzConstant() const override { return 1.0; }
  std::string Describe() const override;
  const Components& components() const { return components_; }

 private:
  int dim_;
  Components components_;
};

}  // namespace dwell::models
