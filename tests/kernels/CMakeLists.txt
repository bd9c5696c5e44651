vdem_test(NAME test_geometry SOURCES test_geometry.cpp LABELS unit property)
