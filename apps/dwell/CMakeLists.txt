# The CLI is a thin layer over dwell_cli's testable Run(); main() only forwards.
add_library(dwell_cli STATIC cli.cpp budget_command.cpp run_command.cpp sweep_command.cpp report_command.cpp
            export_command.cpp child_process.cpp)
target_include_directories(dwell_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dwell_cli PUBLIC dwell::theory dwell::scenario CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json yaml-cpp)
# The CLI's own code at -O0 under the sanitizers (the asan preset): it parses and
# formats; what it runs is in the layer libraries, built with the preset's flags.
target_compile_options(dwell_cli PRIVATE $<$<CONFIG:Debug>:-O0>)
target_compile_definitions(dwell_cli PRIVATE DWELL_VERSION="${PROJECT_VERSION}")
target_compile_definitions(dwell_cli PRIVATE DWELL_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python")  # dwell report: python/dwell/report
# The installed package, from the installed executable's directory (whatever --prefix the install is given).
file(RELATIVE_PATH dwell_python_from_bin "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${DWELL_INSTALL_PYTHONDIR}")
target_compile_definitions(dwell_cli PRIVATE DWELL_INSTALLED_PYTHON_DIR="${dwell_python_from_bin}")

# No precompiled header here but one translation unit for dwell_cli's files
# (src/scenario/CMakeLists.txt has the measurement): CLI11, nlohmann/json,
# yaml-cpp and the layers' headers parsed once, and CLI11's namespace-scope
# validators constructed once, not in every file that sees them.
set_target_properties(dwell_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)

add_executable(dwell main.cpp)
target_link_libraries(dwell PRIVATE dwell_cli)
install(TARGETS dwell RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

include(${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake)
file(GLOB budget_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/budget/*.yaml)
# Sorted by name, as the scenarios (src/scenario/CMakeLists.txt): "a-z.yaml" sorts before "a.yaml" as a path.
set(budget_example_names "")
foreach(file IN LISTS budget_examples)
  get_filename_component(stem "${file}" NAME_WE)
  list(APPEND budget_example_names "${stem}")
endforeach()
list(SORT budget_example_names)
set(budget_examples "")
foreach(stem IN LISTS budget_example_names)
  list(APPEND budget_examples "${PROJECT_SOURCE_DIR}/examples/budget/${stem}.yaml")
endforeach()
dwell_embed_files(${CMAKE_CURRENT_BINARY_DIR}/budget_examples.cpp
  NAMESPACE dwell::cli FUNCTION BudgetExamples FILES ${budget_examples})
target_sources(dwell_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/budget_examples.cpp)
