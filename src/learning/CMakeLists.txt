# learning layer: the relay's single-layer network Ŵᵀσ(x) with a tanh basis
# (5-23)-(5-25), the integral concurrent learning history stack and the update
# law (5-29) with its smooth projection. Between models and estimation/control.
dwell_add_layer(learning
  SOURCES basis.cpp network.cpp history_stack.cpp update_law.cpp
  DEPENDS dwell::math fmt::fmt Boost::headers Eigen3::Eigen)
