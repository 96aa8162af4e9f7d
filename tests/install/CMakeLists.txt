# Installs dwell into a scratch prefix, then configures, builds and runs a tiny
# outside project that does find_package(dwell) and links dwell::theory.
add_test(NAME install.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DDWELL_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
