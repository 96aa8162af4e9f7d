# One library per layer of DESIGN.md, bottom to top; a layer links only those below it:
# math -> models, regions -> learning -> estimation, control, theory, planning -> supervisor -> sim -> scenario.

# The precompiled header the layer libraries reuse (precompiled/layers.hpp:
# fmt, Eigen's core, the standard library). REUSE_FROM needs the libraries'
# flags, so this object is built as one of them: -fPIC, dwell_options (with the
# sanitizers of the asan preset) and the definitions of dwell::math's
# dependencies (fmt's FMT_SHARED), which every layer links. dwell_scenario
# precompiles its own, larger set (precompiled/scenario.hpp); the CLI none
# (apps/dwell/CMakeLists.txt).
add_library(dwell_pch OBJECT precompiled/precompiled.cpp)
set_target_properties(dwell_pch PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(dwell_pch PRIVATE dwell_options Boost::headers Eigen3::Eigen fmt::fmt)
target_precompile_headers(dwell_pch PRIVATE precompiled/layers.hpp)

add_subdirectory(math)
add_subdirectory(theory)
add_subdirectory(models)
add_subdirectory(regions)
add_subdirectory(learning)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(planning)
add_subdirectory(supervisor)
add_subdirectory(sim)
add_subdirectory(scenario)
