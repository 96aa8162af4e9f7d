# math layer: fixed-capacity vectors, root finding over Boost.Math, the
# projection operator and smooth steps (header-only), and the construction-time
# checks every layer shares (validate.cpp, compiled once: its eigenvalue check
# is seconds of compile time in each file that would include it inline).
dwell_add_layer(math
  SOURCES validate.cpp
  DEPENDS Boost::headers Eigen3::Eigen fmt::fmt)
