# tests of the regions layer: laws over every region (region_laws_test) and
# per-region values, corner cases and validation messages.
dwell_add_test(region_laws_test OPTIMIZED SOURCES region_laws_test.cpp DEPENDS dwell::regions)
dwell_add_test(ball_region_test SOURCES ball_test.cpp DEPENDS dwell::regions)
dwell_add_test(polygon_region_test SOURCES polygon_test.cpp DEPENDS dwell::regions)
dwell_add_test(union_region_test SOURCES union_test.cpp DEPENDS dwell::regions)
dwell_add_test(field_of_view_region_test SOURCES field_of_view_test.cpp DEPENDS dwell::regions)
dwell_add_test(communication_range_region_test SOURCES communication_range_test.cpp DEPENDS dwell::regions)
