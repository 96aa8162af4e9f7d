# Theory layer: every dwell-time condition against hand-computed values, its
# limits and monotonicity laws (seeded std::mt19937_64 loops: rapidcheck picks
# a random seed per run unless RC_PARAMS is set, and our tests are seeded), and
# the named-parameter budgets built on them.
dwell_add_test(dwell_time_test SOURCES dwell_time_test.cpp DEPENDS dwell::theory)
dwell_add_test(budget_test SOURCES budget_test.cpp DEPENDS dwell::theory)
# The online forms, chapter 2's with the policy a supervisor builds from it.
dwell_add_test(online_condition_test SOURCES online_condition_test.cpp DEPENDS dwell::theory dwell::supervisor)
dwell_add_test(relay_budget_test SOURCES relay_budget_test.cpp DEPENDS dwell::theory)
