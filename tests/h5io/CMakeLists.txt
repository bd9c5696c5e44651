# The HDF5 (H5MD) writer and reader, packing files, the XDMF sidecar, and the figure/report scripts
# run on generated results.
if(NOT TARGET vdem_sim)
  return()
endif()
vdem_test(NAME test_h5io SOURCES test_h5io.cpp LABELS unit LIBS vdem_sim)
