# estimation layer: robustifying term (3-6)/(4-19), observer/predictor update
# laws (3-5), (3-7), (4-18), reset map (§4.3), per-tick Estimator.
dwell_add_layer(estimation
  SOURCES robustifying_term.cpp update_laws.cpp estimator.cpp
  DEPENDS dwell::models dwell::math fmt::fmt Boost::headers)
