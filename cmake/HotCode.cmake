# The simulation's inner loop (world model, controllers, HAL, simulated robot, in-process runner):
# -O3 and link-time optimisation, so that the many small calls of a step (integrate, cell_of,
# the sensors, the radio) are inlined across files. Neither changes a floating-point result:
# there is no fast-math, and -ffp-contract=off is set for every target.
include(CheckIPOSupported)
check_ipo_supported(RESULT SWARMSWEEP_IPO OUTPUT SWARMSWEEP_IPO_WHY LANGUAGES CXX)
if(NOT SWARMSWEEP_IPO)
  message(STATUS "swarmsweep: no link-time optimisation here (${SWARMSWEEP_IPO_WHY})")
endif()

function(swarmsweep_hot_code target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
  if(SWARMSWEEP_IPO)
    set_property(TARGET ${target} PROPERTY INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
    set_property(TARGET ${target} PROPERTY INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO ON)
  endif()
endfunction()
