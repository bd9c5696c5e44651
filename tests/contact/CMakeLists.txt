vdem_test(NAME test_contact_laws
          SOURCES test_normal_hysteretic.cpp test_tangential_coulomb.cpp test_rolling_spring.cpp
                  test_critical_dt.cpp test_validate.cpp
          LABELS unit property)
vdem_test(NAME test_contact_model SOURCES test_model.cpp LABELS unit property)
vdem_test(NAME test_pair_batch SOURCES test_pair_batch.cpp LABELS unit property)
