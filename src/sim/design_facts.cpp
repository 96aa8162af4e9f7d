#include "dwell/sim/design_facts.hpp"

namespace dwell::sim {

DesignFacts ReadDesignFacts(const supervisor::Supervisor& supervisor) {
  const supervisor::DwellPolicy& policy = supervisor.policy();
  const supervisor::DwellCondition condition = policy.config().condition;
  DesignFacts facts;
  facts.bounded = supervisor::BoundsLyapunovValue(condition) ? BoundedQuantity::kLyapunovValue
                                                             : BoundedQuantity::kTrackingError;
  facts.check_threshold = !supervisor::UsesResetMap(condition);
  facts.upper_bound = policy.UpperBound();
  facts.threshold = policy.Threshold();
  facts.feedback_timeout_s = supervisor.config().feedback_timeout_s;
  return facts;
}

}  // namespace dwell::sim
