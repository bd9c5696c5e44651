# The HDF5 (H5MD) writer and reader, packing files, the XDMF sidecar, and the figure/report scripts
# run on generated results.
if(NOT TARGET vdem_sim)
  return()
endif()
vdem_test(NAME test_h5io SOURCES test_h5io.cpp LABELS unit LIBS vdem_sim)

# Synthetic results in the exact output layout, written through the real writer.
add_executable(make_fake_results make_fake_results.cpp)
target_link_libraries(make_fake_results PRIVATE vdem_sim vdem_options)
