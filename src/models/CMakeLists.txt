# models layer: drifts f(x, t) of (3-1); the agent's model and the simulator's true plant.
dwell_add_layer(models
  SOURCES drift.cpp
  DEPENDS dwell::math fmt::fmt)
