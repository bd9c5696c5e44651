# Stability stress tests (issue 8): measured blow-up dt against the SPEC §5 estimates, random
# valid scenes that stay finite, extreme but valid inputs, runaway detection, and a long elastic
# run with bounded energy drift (label slow as well: CI's sanitizer pass skips it).
if(NOT TARGET vdem_sim)
  return()
endif()
vdem_test(NAME test_stability
          SOURCES test_dt_sweep.cpp test_random_scenes.cpp test_extreme_inputs.cpp test_runaway.cpp
          LABELS stability LIBS vdem_sim)
vdem_test(NAME test_stability_long SOURCES test_long_run.cpp LABELS stability slow LIBS vdem_sim)
