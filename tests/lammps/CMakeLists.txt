# Tests of the vdem plugin for LAMMPS (label `lammps`): only with VDEM_LAMMPS_DIR set (see
# lammps/CMakeLists.txt and scripts/build-lammps.sh).
if(NOT VDEM_LAMMPS_DIR)
  return()
endif()
find_program(VDEM_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT VDEM_SYSTEM_PYTHON)
  message(FATAL_ERROR "tests/lammps needs /usr/bin/python3 with numpy (run scripts/install-deps.sh)")
endif()

add_executable(lammps_two_body two_body.cpp)
target_link_libraries(lammps_two_body PRIVATE vdem vdem_options)

set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
foreach(_case walton_braun_impact dashpot_impact dashpot_wall_impact oblique_gross_sliding oblique_sticking rolling_decay_on_wall spin_down)
  add_test(NAME lammps_two_body_${_case}
    COMMAND ${VDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/two_body_cases.py --case ${_case}
      --lmp ${VDEM_LAMMPS_LMP} --plugin $<TARGET_FILE:vdemplugin>
      --vdem $<TARGET_FILE:lammps_two_body> --work ${_work})
  set_tests_properties(lammps_two_body_${_case} PROPERTIES LABELS lammps)
endforeach()

# LAMMPS's own pair granular / fix wall/gran with the parameters bench/lammps/in.punch uses, against
# vdem's analytic linear spring-dashpot impacts and rolling spring (no plugin).
foreach(_case impact_pair impact_wall rolling_pair)
  add_test(NAME lammps_hooke_${_case}
    COMMAND ${VDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hooke_dashpot.py --case ${_case}
      --lmp ${VDEM_LAMMPS_LMP} --work ${_work})
  set_tests_properties(lammps_hooke_${_case} PROPERTIES LABELS lammps)
endforeach()

add_test(NAME lammps_bad_input
  COMMAND ${VDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.py --lmp ${VDEM_LAMMPS_LMP}
    --plugin $<TARGET_FILE:vdemplugin> --work ${_work}/bad_input)
set_tests_properties(lammps_bad_input PROPERTIES LABELS lammps)

# The small punch scene on 1 and 2 MPI ranks against `vdem run` (needs the vdem command).
if(TARGET vdem_cli)
  add_test(NAME lammps_punch_small
    COMMAND ${VDEM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/punch_compare.py
      --vdem $<TARGET_FILE:vdem_cli> --lmp ${VDEM_LAMMPS_LMP} --plugin $<TARGET_FILE:vdemplugin>
      --scene ${PROJECT_SOURCE_DIR}/scenes/small/punch.toml --work ${_work}/punch_small)
  set_tests_properties(lammps_punch_small PROPERTIES LABELS lammps)
endif()
