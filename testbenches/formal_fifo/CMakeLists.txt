# testbenches/formal_fifo: bounded model check of bs_fifo's FORMAL properties (Yosys + z3).
find_program(BS_YOSYS yosys)
find_program(BS_SMTBMC yosys-smtbmc)
find_program(BS_Z3 z3)
if(BS_YOSYS AND BS_SMTBMC AND BS_Z3)
  add_test(NAME bs_fifo_formal_bmc_20_clocks
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_bmc.sh ${BLINKSPOT_RTL_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(bs_fifo_formal_bmc_20_clocks PROPERTIES PASS_REGULAR_EXPRESSION "PASSED"
                       TIMEOUT 300)
endif()
