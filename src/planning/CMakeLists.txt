# planning layer: desired paths g(x_d, t) (circle, polyline, the Bézier spline and its
# unicycle reference (2-6)) and the switching / auxiliary
# trajectories (3-24), (4-20), (4-21). Uses the Region interface
# (dwell/regions/region.hpp) through its virtuals only, so it needs no link
# dependency on dwell::regions.
dwell_add_layer(planning
  SOURCES path.cpp circle_path.cpp polyline_path.cpp bezier_path.cpp switching_trajectory.cpp visibility_plan.cpp
  DEPENDS dwell::math fmt::fmt)
