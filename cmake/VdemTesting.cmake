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
  # PRE_TEST discovery re-splits a label list and keeps only its first entry, so several labels
  # are joined into one ("unit,property"): ctest -L/-LE match labels as regular expressions, so
  # -L property and -L unit both select it.
  string(REPLACE ";" "," _labels "${T_LABELS}")
  gtest_discover_tests(${T_NAME} DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS "${_labels}"
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
