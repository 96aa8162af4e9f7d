# tests of the math layer (header-only dwell::math)
dwell_add_test(smoothstep_test SOURCES smoothstep_test.cpp DEPENDS dwell::math)
dwell_add_test(roots_test SOURCES roots_test.cpp DEPENDS dwell::math)
dwell_add_test(vector_test SOURCES vector_test.cpp DEPENDS dwell::math)
# The smooth projection of KKK Appendix E ((2-8), (5-29)); counts heap allocations (one TU).
dwell_add_test(projection_test OPTIMIZED SOURCES projection_test.cpp DEPENDS dwell::math)
