vdem_test(NAME test_neighbor_grid SOURCES test_neighbor_grid.cpp LABELS unit property)
