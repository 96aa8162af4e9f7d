dwell_add_layer(theory
  SOURCES dwell_time.cpp online_condition.cpp budget.cpp relay_budget.cpp
  DEPENDS dwell::math fmt::fmt)
