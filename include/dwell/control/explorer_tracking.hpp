#pragma once
/// The chapter 5 explorer's tracking controller: a globally exponentially
/// stable law that makes a unicycle follow the reference vehicle (5-48),
/// q̇_ref = S(q_ref) v_ref, run on the explorer's estimate q̂_e of (5-49).
///
/// Which controller. §5.4.2 says "exponentially stable controllers may be
/// implemented from existing literature, such as [84, 85]" and §5.5 that "the
/// control design in [85]" ran with λ_e^a = 0.18. [85] is L. E. Aguilar M.,
/// P. Souères, M. Courdesses and S. Fleury, "Robust path-following control with
/// exponential stability for mobile robots", ICRA 1998; [84] is C. Samson,
/// "Control of chained systems: application to path following and
/// time-varying point-stabilization of mobile robots", IEEE TAC 40(1), 1995.
/// Both are path-following laws (a distance and an angle to a geometric path,
/// exponential in the distance travelled); the dissertation reproduces neither
/// law nor its gains, and its own reference (5-48) is a time-parametrised
/// reference vehicle. So this controller is not [85] (docs/FIDELITY.md): it is
/// the cascaded tracking law of E. Panteley, E. Lefeber, A. Loría and
/// H. Nijmeijer, "Exponential tracking control of a mobile car using a cascaded
/// approach" (IFAC Workshop on Motion Control, 1998), globally K-exponentially
/// stable for a reference whose ω_ref is persistently exciting, which tracks
/// (5-48) itself and whose rate has a closed form from its gains on the
/// chapter's circle. Per tick, with θ unwrapped and never wrapped:
///
///   (x_e, y_e) = R(θ̂)ᵀ (p_d − p̂),  θ_e = θ_d − θ̂        (body-frame errors; ‖(x_e, y_e, θ_e)‖ = ‖ê_e‖)
///   v_ref = cos θ_d ẋ_d + sin θ_d ẏ_d,  ω_ref = θ̇_d     (5-48) read back from q̇_d
///   v1 = v_ref cos θ_e + c2 x_e − c3 ω_ref y_e
///   v2 = ω_ref + c1 θ_e
///
/// (Panteley et al. write v1 = v_ref + c2 x_e − c3 ω y_e; v_ref cos θ_e and the
/// reference's ω_ref in the cross term make the position subsystem below
/// exactly linear and time-invariant on a circle; both variants are
/// cascades with the same nominal system.)
///
/// Closed loop. The error dynamics of a unicycle (ẋ_e = ω y_e − v1 + v_ref cos θ_e,
/// ẏ_e = −ω x_e + v_ref sin θ_e, θ̇_e = ω_ref − ω) become
///   θ̇_e = −c1 θ_e                                        (θ_e(t) = θ_e(0) e^{−c1 t}, exactly)
///   ż = A z + c1 θ_e J z + (0, v_ref sin θ_e),  z = (x_e, y_e),
///   A = [[−c2, (1 + c3) ω_ref], [−ω_ref, 0]],  J = [[0, 1], [−1, 0]],
/// a linear system driven by θ_e, which decays exponentially (the perturbation
/// is at most |θ_e| (c1 ‖z‖ + |v_ref|)). On a circle (constant v_ref,
/// ω_ref ≠ 0) A is constant, Hurwitz for c2 > 0, c3 > −1, with eigenvalues
/// the roots of s² + c2 s + (1 + c3) ω_ref² = 0, so
///   σ = c2/2                                  if c2² <= 4 (1 + c3) ω_ref²,
///   σ = (c2 − √(c2² − 4 (1 + c3) ω_ref²))/2    otherwise,
/// and ‖ê_e(t)‖ <= κ(‖ê_e(0)‖) ‖ê_e(0)‖ e^{−λ_e^a t} with
///   λ_e^a = min(c1, σ)                                    (ConvergenceRate)
/// (for c1 = σ the bound carries a factor (1 + t): take c1 ≠ σ). λ_e^a is the
/// rate (5-20) and Theorems 5.3, 5.4 use. The §5.5 value λ_e^a = 0.18 on the
/// explorer's circle (ω_ref = 0.3 rad/s) comes from c2 = 0.36 with c1 = 0.5
/// (the defaults). For a straight line (ω_ref = 0) σ = 0: this law does not
/// converge exponentially there, and ConvergenceRate says 0.
///
/// Use for the explorer design (supervisor/designs/explorer_design.hpp) and any
/// unicycle tracking a reference vehicle. Not for chapter 2's design, whose
/// controller (unicycle_tracking.hpp, Dixon et al.) carries the observer's
/// update term; not for a holonomic agent.
///
/// Description vs. values: the controller is immutable and stateless (the law
/// is static feedback); Compute never allocates and never throws, and reports
/// bad input by returning false.

#include <string>

#include "dwell/config_field.hpp"
#include "dwell/math/vector.hpp"

namespace dwell::control {

/// Gains of the law (header comment). Defaults give §5.5's λ_e^a = 0.18 on a
/// circle at ω_ref = 0.3 rad/s.
struct ExplorerTrackingConfig {
  double c1 = 0.5;   ///< heading gain: θ_e decays at c1 (1/s), > 0
  double c2 = 0.36;  ///< along-track gain (1/s), > 0
  double c3 = 0.0;   ///< cross-track gain, > −1

  /// The fields, their scenario keys (section `controller`) and rules (config_field.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(DWELL_FIELD(c1).Rule("> 0").Meaning("heading gain c1 of v2 = omega_ref + c1 theta_e: theta_e decays at c1"));
    a->Visit(DWELL_FIELD(c2).Rule("> 0").Meaning("along-track gain c2 of v1 = v_ref cos theta_e + c2 x_e - c3 omega_ref y_e"));
    a->Visit(DWELL_FIELD(c3).Meaning("cross-track gain c3 of v1, > -1 (A is Hurwitz for c2 > 0, c3 > -1)"));
  }
  /// Throws dwell::InvalidParameter naming the first bad field, its value and the rule.
  void Validate() const;
  /// True if valid; otherwise false with the one-line reason in *error (if non-null).
  bool IsValid(std::string* error) const;
};

/// What one Compute produced (the command and its parts, for logs and tests).
struct ExplorerTrackingOutput {
  Vec v;                 ///< (v1, v2), dim 2
  double x_e = 0.0;      ///< along-track error in the body frame of q̂ (m)
  double y_e = 0.0;      ///< cross-track error (m)
  double theta_e = 0.0;  ///< θ_d − θ̂ (rad, unwrapped)
  double v_ref = 0.0;    ///< (5-48)'s v_ref read from q̇_d
  double omega_ref = 0.0;
};

class ExplorerTrackingController {
 public:
  /// Throws dwell::InvalidParameter when config.Validate() does.
  explicit ExplorerTrackingController(const ExplorerTrackingConfig& config);
  const ExplorerTrackingConfig& config() const { return config_; }

  /// The command at q̂ (dim 3) for the reference q_d, q̇_d (dim 3 each, θ_d
  /// unwrapped, q̇_d = S(q_d) v_ref (5-48)). False (nothing written) on a wrong
  /// size or a non-finite entry. Allocation-free, never throws.
  bool Compute(const Vec& q_hat, const Vec& q_d, const Vec& q_d_dot, ExplorerTrackingOutput& out) const;

  /// λ_e^a = min(c1, σ(c2, c3, ω_ref)) of the header comment, for a reference
  /// of constant angular rate ω_ref (a circle); 0 for ω_ref = 0 or non-finite.
  double ConvergenceRate(double omega_ref_rad_s) const;
  /// σ alone: the decay rate of the position subsystem's nominal part A.
  double PositionRate(double omega_ref_rad_s) const;

 private:
  ExplorerTrackingConfig config_;
};

}  // namespace dwell::control
