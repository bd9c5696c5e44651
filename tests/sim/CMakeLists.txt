vdem_test(NAME test_scene_punch SOURCES test_scene_punch.cpp LABELS regression LIBS vdem_sim)
target_compile_definitions(test_scene_punch PRIVATE
  VDEM_TEST_SCENE="${CMAKE_CURRENT_SOURCE_DIR}/tiny_punch.toml"
  VDEM_TEST_REFERENCE="${CMAKE_CURRENT_SOURCE_DIR}/tiny_punch_reference.csv"
  VDEM_TEST_HASH="${CMAKE_CURRENT_SOURCE_DIR}/tiny_punch_hash.txt")
vdem_test(NAME test_paper_scenes SOURCES test_paper_scenes.cpp LABELS unit LIBS vdem_sim)
if(TARGET vdem_cli)
  vdem_test(NAME test_signal SOURCES test_signal.cpp LABELS stability LIBS vdem_sim)
  target_compile_definitions(test_signal PRIVATE VDEM_EXE="$<TARGET_FILE:vdem_cli>")
  add_dependencies(test_signal vdem_cli)
endif()
vdem_test(NAME test_threads SOURCES test_threads.cpp LABELS unit LIBS vdem_sim)
vdem_test(NAME test_side_laws SOURCES test_side_laws.cpp LABELS unit LIBS vdem_sim)
vdem_test(NAME test_types SOURCES test_types.cpp LABELS unit LIBS vdem_sim)
vdem_test(NAME test_contact_network SOURCES test_contact_network.cpp LABELS unit LIBS vdem_sim)
vdem_test(NAME test_type_laws SOURCES test_type_laws.cpp LABELS unit LIBS vdem_sim)
