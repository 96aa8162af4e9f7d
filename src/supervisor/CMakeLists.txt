dwell_add_layer(supervisor
  SOURCES dwell_policy.cpp supervisor.cpp designs/holonomic_design.cpp designs/unicycle_design.cpp
    designs/relay_design.cpp  # chapter 5 relay
    designs/explorer_design.cpp  # chapter 5 explorer
  DEPENDS dwell::theory dwell::learning dwell::estimation dwell::control dwell::planning dwell::models dwell::regions dwell::math fmt::fmt)
