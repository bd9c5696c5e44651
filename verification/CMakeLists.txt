# The analytic verification suite: every verification/case_*.cpp registers its cases; the runner
# (runner.cpp) prints and writes them. An OBJECT library keeps every registration linked in.
file(GLOB _cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/case_*.cpp)
add_library(vdem_verification OBJECT runner.cpp ${_cases})
target_link_libraries(vdem_verification PUBLIC vdem::vdem PRIVATE vdem_options)
