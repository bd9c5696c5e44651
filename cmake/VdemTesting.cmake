# vdem_test(NAME <target> SOURCES <files...> LABELS <labels...> [LIBS <libs...>])
# One GoogleTest executable; its tests are discovered into CTest with the given labels.
find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

function(vdem_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LABELS;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE vdem::vdem vdem_options GTest::gtest GTest::gtest_main
                        rapidcheck rapidcheck_gtest ${T_LIBS})
  # A list inside PROPERTIES must keep its semicolons escaped, or only the first label survives.
  string(REPLACE ";" "\\;" _labels "${T_LABELS}")
  gtest_discover_tests(${T_NAME} DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS "${_labels}"
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
