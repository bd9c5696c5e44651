# The pair kernel's law loop must vectorise where vdem is tuned for the machine (VDEM_NATIVE on
# x86-64): on session 9's AVX2 machine GCC 12 had left it scalar (the step 2.2-3.5x slower), and
# no test saw it. Disassembles BINARY and checks every function holding the law loop of a model
# (an out-of-line detail::evaluate_pair_block, or an evaluate_pairs it was inlined into: the
# functions of either name that take a square root): each must take them packed (sqrtpd or
# vsqrtpd, any vector width; the scalar loop takes them with sqrtsd), one per pair.
# Run as: cmake -DOBJDUMP=<objdump> -DBINARY=<test_pair_batch> -P check_vectorised.cmake
execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn -C ${BINARY}
                OUTPUT_VARIABLE asm RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${OBJDUMP} -d ${BINARY} failed (${rc})")
endif()
string(REPLACE ";" "," asm "${asm}")  # keep CMake from splitting the listing at semicolons
string(REGEX REPLACE "\n\n" ";" functions "${asm}")
set(found 0)
set(scalar "")
foreach(f IN LISTS functions)
  string(REGEX MATCH "^\n*[0-9a-f]+ <[^\n]*" head "${f}")  # the function's own label line
  if(head MATCHES "<vdem::PairBatchSummary vdem::evaluate_pairs<|<void vdem::detail::evaluate_pair_block<"
     AND f MATCHES "sqrt")
    math(EXPR found "${found} + 1")
    if(NOT f MATCHES "sqrtpd[ \t]")
      string(STRIP "${head}" head)
      list(APPEND scalar "${head}")
    endif()
  endif()
endforeach()
if(found EQUAL 0)
  message(FATAL_ERROR "no function of ${BINARY} holds the pair kernel's law loop")
endif()
if(scalar)
  string(REPLACE ";" "\n  " scalar "${scalar}")
  message(FATAL_ERROR "pair kernel not vectorised (square roots not packed) in:\n  ${scalar}")
endif()
message(STATUS "all ${found} functions holding the pair kernel's law loop take packed square roots")
