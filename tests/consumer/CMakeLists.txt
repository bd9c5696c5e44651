# Install vdem into a scratch prefix, build a tiny outside project against the exported package
# with find_package(vdem CONFIG REQUIRED), and run it.
add_test(NAME consumer_package
  COMMAND ${CMAKE_COMMAND}
    -DVDEM_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(consumer_package PROPERTIES LABELS "unit;consumer" TIMEOUT 600)
