# control layer: holonomic tracking (3-10) and the generalized controller with
# switched input x_p (4-17), the unicycle tracking controller of chapter 2 (2-9)-(2-24), the chapter 5
# explorer's tracking controller on (5-48).
dwell_add_layer(control
  SOURCES holonomic_tracking.cpp generalized_tracking.cpp unicycle_tracking.cpp explorer_tracking.cpp
  DEPENDS dwell::models dwell::math fmt::fmt)
