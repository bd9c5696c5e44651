# Bad input: every malformed or invalid scene, packing or output folder gets one clear vdem::Error
# (file, line or key, value, what was expected) and a non-zero exit of the `vdem` command.
if(NOT TARGET vdem_sim OR NOT TARGET vdem_cli)
  return()
endif()
vdem_test(NAME test_badinput SOURCES test_badinput_scene.cpp test_badinput_files.cpp
          test_badinput_types.cpp LABELS unit badinput
          LIBS vdem_sim)
# The tests run the real command line on files they write into a temporary folder.
target_compile_definitions(test_badinput PRIVATE VDEM_CLI="$<TARGET_FILE:vdem_cli>")
add_dependencies(test_badinput vdem_cli)
