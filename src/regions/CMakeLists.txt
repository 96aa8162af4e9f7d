# regions layer: feedback regions F (§3.2, §4.4) with witness, boundary projection x_b, cushion x_ε (4-16);
# the camera field of view of a landmark over the pose (§2.2); the communication range over two agents (§5.2).
dwell_add_layer(regions
  SOURCES ball.cpp polygon.cpp union.cpp field_of_view.cpp communication_range.cpp
  DEPENDS dwell::math fmt::fmt)
