include(${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake)
file(GLOB builtin_scenario_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
# Sorted by name (BuiltinScenarios() promises it), not by path: "a-b.yaml" sorts before "a.yaml".
set(builtin_scenario_names "")
foreach(file IN LISTS builtin_scenario_files)
  get_filename_component(stem "${file}" NAME_WE)
  list(APPEND builtin_scenario_names "${stem}")
endforeach()
list(SORT builtin_scenario_names)
set(builtin_scenarios "")
foreach(stem IN LISTS builtin_scenario_names)
  list(APPEND builtin_scenarios "${PROJECT_SOURCE_DIR}/scenarios/${stem}.yaml")
endforeach()
dwell_embed_files(${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp
  NAMESPACE dwell::scenario FUNCTION BuiltinScenarios FILES ${builtin_scenarios})
dwell_add_layer(scenario
  SOURCES yaml_reader.cpp output_directory.cpp scenario.cpp chapter2_scenario.cpp chapter5_scenario.cpp sweep_text.cpp sweep_spec.cpp sweep_table.cpp sweep_journal.cpp sweep.cpp visibility_check.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp
  DEPENDS dwell::sim dwell::supervisor dwell::learning dwell::planning dwell::regions dwell::models yaml-cpp fmt::fmt nlohmann_json::nlohmann_json
  PRECOMPILE ${PROJECT_SOURCE_DIR}/src/precompiled/scenario.hpp)
# The loaders' and the sweep runner's own code at -O0 under the sanitizers (the
# asan preset), as the CLI's: they parse, check and write, and the loops they
# start are in the layer libraries, built with the preset's flags. (-O0 compiles
# chapter5_scenario.cpp in 24 s against 34 s at -O1 with ASan and UBSan.)
target_compile_options(dwell_scenario PRIVATE $<$<CONFIG:Debug>:-O0>)
# Not under Debug (the asan preset): measured there at -O0, the layer's own
# precompiled header cost more than it saved (110 s of compile CPU before, 121 s with it).
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_target_properties(dwell_scenario PROPERTIES DISABLE_PRECOMPILE_HEADERS ON)
endif()
# The layer's files compiled as one translation unit: yaml-cpp, nlohmann/json,
# fmt and the layers' headers are parsed and their templates instantiated once,
# not in each of twelve files (with the CLI's: 145 s of compile CPU file by
# file, 68 s as one unit each, release). Names at namespace scope are unique
# across the files for it.
set_target_properties(dwell_scenario PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
