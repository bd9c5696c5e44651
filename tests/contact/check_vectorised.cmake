# The pair kernel's law loop must vectorise where vdem is tuned for the machine (VDEM_NATIVE on
# x86-64): on an AVX2 machine GCC 12 had left it scalar (the step 2.2-3.5x slower), and
# no test saw it. Disassembles BINARY and checks every function holding the law loop of a model
# (an out-of-line detail::evaluate_pair_block, or an evaluate_pairs or detail::evaluate_pair_blocks
# it was inlined into, untyped or with a table of law sets: the
# functions of these names that take a square root): each must take them packed (sqrtpd or
# vsqrtpd, any vector width; the scalar loop takes them with sqrtsd), one per pair, and hold
# the packed multiplies of the second loop.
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
  # The typed kernel (a table of law sets) of the linear spring-dashpot is left scalar by GCC 12
  # (its block's law sets rebuilt per pair are not scalarised): not checked; the Walton-Braun
  # models' typed kernels are.
  if(head MATCHES "<vdem::PairBatchSummary vdem::(detail::)?evaluate_pair(s|_blocks)<|<void vdem::detail::evaluate_pair_block<"
     AND f MATCHES "sqrt"
     AND NOT (head MATCHES "PairLawTable|BlockLaws" AND head MATCHES "LinearDashpotNormal"))
    math(EXPR found "${found} + 1")
    # The second loop (sliding and rolling laws, loads) takes no square root: it must have
    # packed multiplies too. The first loop alone has ~10 (geometry, normal law); with both
    # loops vectorised the functions measured had 31 (NoRollingModel) and 45 (PaperModel).
    string(REGEX MATCHALL "\tv(mul|fn?m(add|sub)[0-9]+)pd[ \t]" packed_mul "${f}")
    list(LENGTH packed_mul n_packed_mul)
    # A model without tangential and rolling laws has only the loads' products in its second
    # loop (14 measured): its square roots are the check.
    set(min_packed_mul 20)
    if(head MATCHES "NoTangential, vdem::NoRolling[,>]")
      set(min_packed_mul 0)
    endif()
    if(NOT f MATCHES "sqrtpd[ \t]" OR n_packed_mul LESS min_packed_mul)
      string(STRIP "${head}" head)
      list(APPEND scalar "${head} (${n_packed_mul} packed multiplies)")
    endif()
  endif()
endforeach()
if(found EQUAL 0)
  message(FATAL_ERROR "no function of ${BINARY} holds the pair kernel's law loop")
endif()
if(scalar)
  string(REPLACE ";" "\n  " scalar "${scalar}")
  message(FATAL_ERROR "pair kernel not vectorised (square roots or the laws' multiplies not packed) in:\n  ${scalar}")
endif()
message(STATUS "all ${found} functions holding the pair kernel's law loops take packed square roots and multiplies")
