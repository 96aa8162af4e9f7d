# The `dwell` command line: dwell::cli::Run in-process, and the real binary
# end to end (help text, exit codes, one-line errors on stderr).
dwell_add_test(budget_cli_test SOURCES budget_cli_test.cpp DEPENDS dwell_cli nlohmann_json::nlohmann_json)
target_compile_definitions(budget_cli_test PRIVATE DWELL_BINARY="$<TARGET_FILE:dwell>")
add_dependencies(budget_cli_test dwell)
dwell_add_test(run_cli_test COST 25 SOURCES run_cli_test.cpp DEPENDS nlohmann_json::nlohmann_json)
target_compile_definitions(run_cli_test PRIVATE DWELL_BINARY="$<TARGET_FILE:dwell>")
add_dependencies(run_cli_test dwell)
dwell_add_test(sweep_cli_test COST 14 SOURCES sweep_cli_test.cpp)
target_compile_definitions(sweep_cli_test PRIVATE DWELL_BINARY="$<TARGET_FILE:dwell>")
add_dependencies(sweep_cli_test dwell)
dwell_add_test(visibility_check_cli_test SOURCES visibility_check_cli_test.cpp DEPENDS nlohmann_json::nlohmann_json)
target_compile_definitions(visibility_check_cli_test PRIVATE DWELL_BINARY="$<TARGET_FILE:dwell>")
add_dependencies(visibility_check_cli_test dwell)
# With the ROS component, ros/CMakeLists.txt defines DWELL_TEST_WITH_BAG_EXPORT for it.
dwell_add_test(export_cli_test SOURCES export_cli_test.cpp)
target_compile_definitions(export_cli_test PRIVATE DWELL_BINARY="$<TARGET_FILE:dwell>")
add_dependencies(export_cli_test dwell)
# The installed package and CLI, with the source tree hidden (needs the Python module).
if(BUILD_PYTHON)
  add_test(NAME install_without_source_tree
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${DWELL_INSTALL_PYTHONDIR})
  set_tests_properties(install_without_source_tree PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
