dwell_add_layer(sim
  SOURCES disturbance.cpp plant.cpp sensor.cpp design_facts.cpp cycle_analysis.cpp recorder.cpp simulation.cpp run_output.cpp unicycle_plant.cpp
          relay_report.cpp relay_observer.cpp
          provenance.cpp
  DEPENDS dwell::supervisor dwell::models dwell::regions dwell::math fmt::fmt nlohmann_json::nlohmann_json Boost::headers)
target_link_libraries(dwell_sim PRIVATE OpenSSL::Crypto)

# Provenance (summary.json): the version and the commit checked out at
# configure time. Only provenance.cpp sees them, so a new commit recompiles one
# file. Without git, or outside a checkout of this tree, the commit is "unknown".
set(DWELL_SOURCE_COMMIT "")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --show-toplevel HEAD --git-path HEAD
                  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" RESULT_VARIABLE git_result
                  OUTPUT_VARIABLE git_output ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(git_result EQUAL 0)
    string(REPLACE "\n" ";" git_lines "${git_output}")
    list(LENGTH git_lines git_count)
    if(git_count EQUAL 3)
      list(GET git_lines 0 git_toplevel)
      list(GET git_lines 1 git_commit)
      list(GET git_lines 2 git_head)
      file(REAL_PATH "${git_toplevel}" git_toplevel)
      file(REAL_PATH "${PROJECT_SOURCE_DIR}" source_dir)
      # A tree copied into some other repository is not that repository's commit.
      if(git_toplevel STREQUAL source_dir AND git_commit MATCHES "^[0-9a-f]+$")
        set(DWELL_SOURCE_COMMIT "${git_commit}")
        # Configure again when HEAD moves: HEAD itself (checkout) and the branch it names (commit).
        if(NOT IS_ABSOLUTE "${git_head}")
          set(git_head "${PROJECT_SOURCE_DIR}/${git_head}")
        endif()
        set(git_watch "${git_head}")
        execute_process(COMMAND "${GIT_EXECUTABLE}" symbolic-ref -q HEAD WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                        OUTPUT_VARIABLE git_ref ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE ref_result)
        if(ref_result EQUAL 0)
          execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --git-path "${git_ref}"
                          WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE git_ref_file ERROR_QUIET
                          OUTPUT_STRIP_TRAILING_WHITESPACE)
          if(NOT IS_ABSOLUTE "${git_ref_file}")
            set(git_ref_file "${PROJECT_SOURCE_DIR}/${git_ref_file}")
          endif()
          list(APPEND git_watch "${git_ref_file}")
        endif()
        foreach(watched IN LISTS git_watch)
          if(EXISTS "${watched}")  # a packed ref has no file of its own
            set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${watched}")
          endif()
        endforeach()
      endif()
    endif()
  endif()
endif()
message(STATUS "dwell ${PROJECT_VERSION}, source commit: ${DWELL_SOURCE_COMMIT}")
set_source_files_properties(provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "DWELL_VERSION=\"${PROJECT_VERSION}\";DWELL_SOURCE_COMMIT=\"${DWELL_SOURCE_COMMIT}\"")
# The run's files (JSON and CSV writers) at -O0 under the sanitizers, as the
# scenario layer's; the per-tick code of this layer keeps the preset's flags.
set_source_files_properties(run_output.cpp relay_report.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Debug>:-O0>")
# Neither uses the layers' precompiled header (src/precompiled/layers.hpp): under
# Debug it is built at another -O level, and in release it changes what GCC
# inlines in these writers (same results, other machine code), where the rest
# of the layer compiles to the same code with or without it.
set_source_files_properties(run_output.cpp relay_report.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
