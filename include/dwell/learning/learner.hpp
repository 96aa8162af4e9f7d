#pragma once
/// One tick of the relay's learning, (5-23)-(5-29) in the order a supervisor
/// runs them: σ(x_r(t)) once, the history stack records the sample
/// (history_stack.hpp), then Ŵ is integrated over [t, t + dt] by the case of
/// (5-29) that applies (update_law.hpp). The immutable Learner holds the
/// network and the stack's rules; the agent's LearnerState holds Ŵ and the stack.
///
/// Per tick: allocation-free, never throws; bad input is reported through
/// LearningStatus::accepted (Ŵ and the stack unchanged). Not for: designs
/// that integrate Ŵ with a different sampling (call the parts directly).

#include <cmath>
#include <utility>

#include "dwell/learning/history_stack.hpp"
#include "dwell/learning/network.hpp"
#include "dwell/learning/update_law.hpp"
#include "dwell/math/vector.hpp"

namespace dwell::learning {

/// The agent's learning state.
struct LearnerState {
  NetworkState network;
  HistoryStackState stack;
};

/// What one tick did.
struct LearningStatus {
  bool accepted = false;  ///< false: refused (dt <= 0, sizes, non-finite x or e_r); nothing changed
  StackEvent stack_event = StackEvent::kNone;
  UpdateCase update_case = UpdateCase::kFrozen;
};

class Learner {
 public:
  /// @throws dwell::InvalidParameter from the stack's config.
  Learner(Network network, const HistoryStackConfig& stack_config)
      : network_(std::move(network)), stack_(network_, stack_config) {}

  const Network& network() const { return network_; }
  const HistoryStack& stack() const { return stack_; }

  /// Ŵ = 0, empty stack.
  LearnerState MakeState() const { return {network_.MakeState(), stack_.MakeState()}; }
  /// Ŵ = initial_weights (see Network::MakeState), empty stack.
  LearnerState MakeState(const Eigen::MatrixXd& initial_weights) const {
    return {network_.MakeState(initial_weights), stack_.MakeState()};
  }

  /// @param t_s the tick's time; x_r the measured state when measured_in_F
  ///        (ignored otherwise: the case-4 law does not use it);
  /// @param e_r = x_r − x_aux (5-6) at t_s (used when measured_in_F);
  /// @param control_since_last the control term held over [previous tick, t_s];
  /// @param dt_s the tick length (> 0): Ŵ is propagated to t_s + dt_s.
  LearningStatus Step(LearnerState& state, double t_s, double dt_s, const Vec& x_r, bool measured_in_F, const Vec& e_r,
                      const Vec& control_since_last) const {
    LearningStatus status;
    const int n = network_.state_dim();
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return status;
    if (measured_in_F && (x_r.size() != n || e_r.size() != n || !AllFiniteEntries(x_r) || !AllFiniteEntries(e_r)))
      return status;
    BasisVec sigma;
    if (measured_in_F) {
      network_.basis().Evaluate(x_r, sigma);
    } else {
      sigma.setZero(network_.basis_size());  // unused outside F: (5-29) cases 2 and 4 have no σ(x_r) term
    }
    status.stack_event = stack_.Record(state.stack, t_s, x_r, sigma, measured_in_F, control_since_last);
    status.update_case = SelectUpdateCase(measured_in_F, state.stack.excited);
    status.accepted = PropagateWeights(network_, status.update_case, sigma, e_r, state.stack, dt_s, state.network);
    return status;
  }

 private:
  Network network_;
  HistoryStack stack_;
};

}  // namespace dwell::learning
