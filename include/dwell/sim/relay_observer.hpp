#pragma once
/// Fills the chapter 5 relay's per-excursion report (relay_report.hpp) from
/// the closed loop of sim::Simulate, as a TickObserver: at the tick an
/// excursion begins (the supervisor's cycle counter steps) it takes the exit's
/// rates, budgets, the bound on ‖W̃‖ and λ_min from the relay design's state;
/// until the relay is back in F (the first tick with x_r in F after x_r left
/// it) the largest true ‖W − Ŵ‖_F and ‖x_r − x̂_r‖, and ‖x_r − x̂_r‖ at the
/// first tick of u2 (the target reached).
///
/// W, the true weights, is the simulator's knowledge of the plant (the drift
/// f = Wᵀσ(x) (+ a residual outside the span), scenario/chapter5_scenario.cpp);
/// the supervisor never sees it. Not for another design: the constructor
/// refuses a supervisor whose design is not a supervisor::RelayDesign.

#include <Eigen/Core>

#include "dwell/regions/region.hpp"
#include "dwell/sim/relay_report.hpp"
#include "dwell/sim/simulation.hpp"
#include "dwell/supervisor/designs/relay_design.hpp"

namespace dwell::sim {

class RelayObserver final : public TickObserver {
 public:
  /// @param supervisor runs a RelayDesign (else std::invalid_argument);
  /// @param true_weights W, (L+1)×n, the design's basis size by its state dimension (else std::invalid_argument);
  /// @param region F, membership of the true state. Both must outlive the observer.
  RelayObserver(const supervisor::Supervisor& supervisor, Eigen::MatrixXd true_weights, const regions::Region& region);

  void OnTick(double t, const AgentTick& tick, const supervisor::Supervisor& supervisor) override;

  const RelayReport& report() const { return report_; }

 private:
  /// ‖W − Ŵ‖_F.
  double TrueWeightError(const supervisor::RelayState& state) const;

  const supervisor::RelayDesign* design_;
  Eigen::MatrixXd W_;
  const regions::Region& region_;
  RelayReport report_;
  int cycle_ = 0;
  bool flying_ = false;  ///< an excursion is under way (not back in F yet)
  bool left_ = false;    ///< the true state has left F during it
};

}  // namespace dwell::sim
