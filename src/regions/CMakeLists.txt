# regions layer: feedback regions F (§3.2, §4.4) with witness, boundary projection x_b, cushion x_ε (4-16).
dwell_add_layer(regions
  SOURCES ball.cpp polygon.cpp union.cpp
  DEPENDS dwell::math fmt::fmt)
