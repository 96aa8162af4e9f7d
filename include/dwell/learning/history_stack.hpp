#pragma once
/// The history stack of integral concurrent learning (ICL, Parikh,
/// Kamalapurkar and Dixon [82]) for the update law (5-29), built from sampled
/// data without a measured ẋ: over a window [t_l − Δt, t_l] of (5-26),
///   x_r(t_l) − x_r(t_l − Δt) − ∫ v_r dτ = Wᵀ ∫ σ(x_r) dτ + ∫ (ε + d_r) dτ,
/// so the stack keeps Y_l = ∫ σ(x_r) dτ ∈ R^{L+1} and
/// b_l = x_r(t_l) − x_r(t_l − Δt) − ∫ v_r dτ ∈ R^n, l = 1..N, with
/// A = Σ Y_l Y_lᵀ and B = Σ Y_l b_lᵀ, so that the G of (5-29) is
/// Σ Y_l (b_lᵀ − Y_lᵀŴ) = B − A Ŵ.
///
/// Sampled data, per tick (Record): the caller gives the time t_k, the
/// measured x_r(t_k), whether it was measured in F at t_k (p_r = a_r), and
/// the control term held over the interval just ended [t_{k−1}, t_k] (the
/// zero-order hold of the supervisor). Quadrature over each interval:
/// trapezoid for σ, ½(σ(x_{k−1}) + σ(x_k))(t_k − t_{k−1}) (x is known only at
/// the ticks), rectangle for the held control, v_{k−1}(t_k − t_{k−1}) (exact
/// under the hold). A window opens at a measured tick and closes at the first
/// later tick with t_k − t_open >= Δt (the next window opens there: windows
/// are back to back, not sliding). An interval is used only if both its ticks
/// were measured in F; a tick not measured in F discards the open window (it
/// is "not measured in F throughout it") and the stack is frozen until the
/// next measured tick: what happens between two measured ticks is not seen.
///
/// Replacement (when the stack is full): the singular value maximising
/// algorithm of Chowdhary and Johnson ("A singular value maximizing data
/// recording algorithm for concurrent learning", ACC 2011), the history-stack
/// management used by the text's references [75] and [83] ("collected and
/// updated using the method provided in [75, 83]", §5.4.1): the new window
/// tentatively replaces each stored window in turn, and the replacement that
/// gives the largest λ_min(Σ Y_l Y_lᵀ) (= σ_min² of [Y_1 ... Y_N]) is kept if
/// it beats the current λ_min; otherwise the new window is dropped. Until the
/// stack is full every window is added (Chowdhary's novelty threshold is not
/// used), which cannot lower λ_min either (Weyl: A + Y Yᵀ ⪰ A). So λ_min never
/// decreases. λ_min comes from Eigen's SelfAdjointEigenSolver (eigenvalues only).
///
/// T of Assumption 5.6: the first tick at which λ_min >= λ̲, latched.
///
/// Per tick: allocation-free (the N windows are preallocated by MakeState),
/// never throws; a tick with a bad time step or non-finite data is refused
/// and discards the open window. A stack event (a window closing) costs one
/// eigen solve while filling; when full, N Cholesky factorisations that skip
/// every candidate that cannot beat the current λ_min, and an eigen solve for
/// each of the others (Insert; the choice is that of solving all N). Not for:
/// windows of another quadrature, or data with a measured ẋ (plain concurrent
/// learning).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dwell/learning/basis.hpp"
#include "dwell/learning/network.hpp"
#include "dwell/math/vector.hpp"

namespace dwell::learning {

/// A = Σ Y_l Y_lᵀ ∈ R^{(L+1)×(L+1)}, fixed capacity.
using GramMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxBasisSize, kMaxBasisSize>;

/// Largest stack capacity N accepted (a full stack costs N eigen solves per window).
inline constexpr int kMaxStackCapacity = 1024;

struct HistoryStackConfig {
  int capacity = 20;                  ///< N, L + 1 <= N <= kMaxStackCapacity
  double window_s = 0.5;              ///< Δt > 0, finite
  double excitation_threshold = 1e-3; ///< λ̲ of Assumption 5.6, 0 < λ̲ < N Δt²
};

/// What a Record call did.
enum class StackEvent {
  kNone,       ///< measured tick inside an open window (or opening one)
  kAdded,      ///< a window closed and was added (stack not full)
  kReplaced,   ///< a window closed and replaced a stored one (λ_min grew)
  kRejected,   ///< a window closed; no replacement would raise λ_min: dropped
  kFrozen,     ///< not measured in F: stack unchanged (an open window is discarded)
  kRefused,    ///< bad input (time not increasing, non-finite data, wrong sizes): window discarded
};
const char* ToString(StackEvent event);

/// The stack's per-tick state (made by HistoryStack::MakeState).
struct HistoryStackState {
  std::vector<BasisVec> Y;  ///< Y_l, the first `count` entries in use (capacity N)
  std::vector<Vec> b;       ///< b_l
  int count = 0;
  GramMat A;                ///< Σ Y_l Y_lᵀ
  WeightMat B;              ///< Σ Y_l b_lᵀ, (L+1)×n
  double lambda_min = 0.0;  ///< λ_min(A), non-decreasing
  bool excited = false;     ///< λ_min >= λ̲ has happened (t >= T)
  double excitation_time_s = 0.0;  ///< T, valid when excited
  // The open window.
  bool window_open = false;
  double window_start_s = 0.0;
  double last_time_s = 0.0;
  Vec window_start_x;
  BasisVec last_sigma;
  BasisVec window_Y;        ///< ∫σ so far
  Vec window_control;       ///< ∫ control so far
  // Counters.
  long windows_closed = 0;
  long windows_discarded = 0;  ///< open windows lost to a tick outside F (or a refused tick)
  long replacements = 0;
  long rejections = 0;
};

class HistoryStack {
 public:
  /// @param basis_size L + 1, @param state_dim n.
  /// @throws dwell::InvalidParameter naming capacity, window_s or excitation_threshold.
  HistoryStack(int basis_size, int state_dim, const HistoryStackConfig& config);
  /// For `network`'s basis size and state dimension.
  HistoryStack(const Network& network, const HistoryStackConfig& config)
      : HistoryStack(network.basis_size(), network.state_dim(), config) {}

  HistoryStackState MakeState() const;

  /// One tick: see the header. `sigma` = σ(x) at this tick (the caller
  /// evaluates it once per tick), `control_since_last` = the control term
  /// held over [previous tick, t_s] (dim n; ignored when no window is open).
  StackEvent Record(HistoryStackState& state, double t_s, const Vec& x, const BasisVec& sigma, bool measured_in_F,
                    const Vec& control_since_last) const;

  int capacity() const { return capacity_; }
  double window_s() const { return window_s_; }
  double excitation_threshold() const { return threshold_; }
  int basis_size() const { return basis_size_; }
  int state_dim() const { return state_dim_; }

  /// λ_min of a symmetric matrix (eigenvalues only); allocation-free.
  static double MinEigenvalue(const GramMat& A);

 private:
  StackEvent Insert(HistoryStackState& state, double t_s, const BasisVec& Y, const Vec& b) const;
  void OpenWindow(HistoryStackState& state, double t_s, const Vec& x, const BasisVec& sigma) const;

  int basis_size_, state_dim_, capacity_;
  double window_s_, threshold_;
};

}  // namespace dwell::learning
