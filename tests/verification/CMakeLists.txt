# Every registered verification case is one GoogleTest case that asserts all its rows pass. The
# cases register themselves from verification/case_*.cpp at static initialisation: linking the
# OBJECT library directly puts all their objects (hence all registrations) into the executable.
vdem_test(NAME test_verification_suite SOURCES test_suite.cpp LABELS verification
          LIBS vdem_verification)

# The command line prints the same table and writes CSV and JSON (exit status 1 on any FAIL).
if(TARGET vdem_cli)
  add_test(NAME vdem_verify_cli
           COMMAND $<TARGET_FILE:vdem_cli> verify --csv ${CMAKE_CURRENT_BINARY_DIR}/verify.csv
                   --json ${CMAKE_CURRENT_BINARY_DIR}/verify.json)
  set_tests_properties(vdem_verify_cli PROPERTIES LABELS verification)
endif()
