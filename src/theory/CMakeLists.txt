dwell_add_layer(theory
  SOURCES dwell_time.cpp budget.cpp
  DEPENDS dwell::math fmt::fmt)
