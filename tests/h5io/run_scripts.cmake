# Runs the fake-results generator, scripts/figures.py and scripts/report.py on a fresh folder and
# checks the outputs; then again with cases missing, which must be skipped, not fatal.
# -D GENERATOR=... -D PYTHON=... -D SOURCE_DIR=... -D WORK=...
set(ENV{MPLBACKEND} Agg)
set(ENV{MPLCONFIGDIR} ${WORK}/mplconfig)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()

function(expect_nonempty file)
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "missing output ${file}")
  endif()
  file(SIZE ${file} size)
  if(size LESS 1000)
    message(FATAL_ERROR "output ${file} is only ${size} bytes")
  endif()
endfunction()

function(expect_contains file text)
  file(READ ${file} content)
  string(FIND "${content}" "${text}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "${file} does not contain '${text}'")
  endif()
endfunction()

# All seven cases.
set(all ${WORK}/all)
file(REMOVE_RECURSE ${all})
file(MAKE_DIRECTORY ${all})
run(${GENERATOR} ${all} --columns 60)
run(${PYTHON} ${SOURCE_DIR}/scripts/report.py ${all} --figures)
foreach(png figure1_rotation_rate figure2_rotation figure4_load energy_Km=0 energy_Small)
  expect_nonempty(${all}/${png}.png)
endforeach()
expect_nonempty(${all}/report.md)
foreach(claim "The flow pattern is not symmetric" "Without rolling resistance the rotations are large"
        "Large rotations concentrate near the punch corners" "Dilation in the regions beside the punch"
        "A near-triangular non-rotating zone moves with the punch"
        "Rolling resistance changes the load markedly" "| Km=1000 | complete |")
  expect_contains(${all}/report.md "${claim}")
endforeach()
run(${PYTHON} ${SOURCE_DIR}/tests/h5io/check_outputs.py ${all})

# Km=0 and Km=300 missing: Figure 2 is skipped, Figure 1 has one panel, the report says so.
set(some ${WORK}/some)
file(REMOVE_RECURSE ${some})
file(MAKE_DIRECTORY ${some})
run(${GENERATOR} ${some} --columns 40 --omit Km=0 --omit Km=300)
run(${PYTHON} ${SOURCE_DIR}/scripts/report.py ${some} --figures --no-energy)
expect_nonempty(${some}/figure1_rotation_rate.png)
expect_nonempty(${some}/figure4_load.png)
if(EXISTS ${some}/figure2_rotation.png)
  message(FATAL_ERROR "figure 2 drawn without the Km=300 case")
endif()
expect_contains(${some}/report.md "Missing cases (skipped): Km=0, Km=300")
expect_contains(${some}/report.md "**not checked**")

# An empty folder is an error with a message, not a traceback.
set(none ${WORK}/none)
file(REMOVE_RECURSE ${none})
file(MAKE_DIRECTORY ${none})
execute_process(COMMAND ${PYTHON} ${SOURCE_DIR}/scripts/figures.py ${none} RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "no readable case files" OR err MATCHES "Traceback")
  message(FATAL_ERROR "figures.py on an empty folder: rc ${rc}, stderr: ${err}")
endif()
