#include "dwell/sim/design_facts.hpp"

namespace dwell::sim {

DesignFacts ReadDesignFacts(const supervisor::Supervisor& supervisor) {
  const supervisor::DwellPolicy& policy = supervisor.policy();
  const theory::OnlineForm& form = policy.form();  // the condition registry's entry
  DesignFacts facts;
  facts.bounded = form.bounded;
  facts.check_threshold = form.threshold_quantity != theory::ThresholdQuantity::kNone;
  facts.upper_bound = policy.UpperBound();
  facts.threshold = policy.Threshold();
  facts.feedback_timeout_s = supervisor.monitor().timeout_s();
  return facts;
}

}  // namespace dwell::sim
