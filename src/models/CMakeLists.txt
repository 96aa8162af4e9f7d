# models layer: drifts f(x, t) of (3-1), input maps B(x) (B = I, S(q) of (2-3)) and the
# control-affine dynamics ẋ = f + B(x)u + d joining them; the agent's model and the true plant.
dwell_add_layer(models
  SOURCES drift.cpp input_map.cpp dynamics.cpp
  DEPENDS dwell::math fmt::fmt)
