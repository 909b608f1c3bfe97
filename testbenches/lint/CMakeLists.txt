# Lint and style as tests: a Verilator -Wall warning in rtl/ or a clang-format difference in
# the C++ sources fails CTest.
add_test(NAME rtl_lint_verilator_wall_clean
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/lint_rtl.sh ${CMAKE_SOURCE_DIR}/rtl)
# It must fail, and for the planted WIDTH warning (not because Verilator is missing or the path is
# wrong, which a bare WILL_FAIL would also accept).
add_test(NAME rtl_lint_catches_a_deliberate_warning
         COMMAND sh -c "'${CMAKE_SOURCE_DIR}/scripts/lint_rtl.sh' '${CMAKE_CURRENT_SOURCE_DIR}/bad_rtl' > lint_bad.log 2>&1; rc=$?; cat lint_bad.log; [ $rc -ne 0 ] && grep -q '%Warning-WIDTH: .*bs_lint_bad.v:10' lint_bad.log")
add_test(NAME cpp_clang_format_clean
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_format.sh ${CMAKE_SOURCE_DIR})
add_test(NAME params_header_matches_rtl_defs
         COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/check_params.py
                 ${CMAKE_SOURCE_DIR}/rtl/include/bs_defs.vh
                 ${CMAKE_SOURCE_DIR}/rtl/include/bs_widths.vh
                 ${CMAKE_SOURCE_DIR}/cmodel/include/blinkspot/params.hpp)
# bad_params/bs_widths.vh gives m00 one bit less than params.hpp: the check must name it and fail
# (its summary counts the problem, and the script exits non-zero exactly when there is one).
add_test(NAME params_check_catches_a_deliberate_mismatch
         COMMAND sh -c "python3 '${CMAKE_SOURCE_DIR}/scripts/check_params.py' '${CMAKE_CURRENT_SOURCE_DIR}/bad_params/bs_widths.vh' '${CMAKE_SOURCE_DIR}/cmodel/include/blinkspot/params.hpp' > params_bad.log 2>&1; rc=$?; cat params_bad.log; [ $rc -ne 0 ] && grep -q 'differs: BS_M00_BITS = 0x16 but kM00Bits = 0x17' params_bad.log && grep -q '^1 constants checked, 1 problems' params_bad.log")
# The synthesis probe of scripts/ram_ceiling.sh (not part of blinkspot_top), in all four variants.
foreach(variant register address_mux register_outreg address_mux_outreg)
  set(define)
  if(variant MATCHES "^address_mux")
    list(APPEND define -DADDRESS_MUX)
  endif()
  if(variant MATCHES "_outreg$")
    list(APPEND define -DSECOND_REGISTER)
  endif()
  add_test(NAME synth_probe_ram_ceiling_${variant}_lint_clean
           COMMAND verilator --lint-only -Wall ${define} -I${CMAKE_SOURCE_DIR}/rtl/include
                   -y ${CMAKE_SOURCE_DIR}/rtl --top-module ram_ceiling
                   ${CMAKE_SOURCE_DIR}/testbenches/synth/ram_ceiling.v)
endforeach()
# The timing-only RAM stand-in of scripts/labeler_ceiling.sh, both variants.
foreach(variant read_pipelined read_write_pipelined)
  set(define)
  if(variant STREQUAL "read_write_pipelined")
    set(define -DBS_CEILING_WRITE_REGISTER)
  endif()
  add_test(NAME synth_probe_pipelined_ram_${variant}_lint_clean
           COMMAND verilator --lint-only -Wall ${define} -I${CMAKE_SOURCE_DIR}/rtl/include
                   --top-module bs_sdp_ram
                   ${CMAKE_SOURCE_DIR}/testbenches/synth/bs_sdp_ram_pipelined.v)
endforeach()
# scripts/ecp5_outreg.py's rules on small hand-made netlists: what it absorbs into a DP16KD's
# output register and what it must refuse (reset, power-up 1, other clock, two clock enables,
# read data used elsewhere, RST used, GSR, the 36-bit mode, ...).
add_test(NAME ecp5_outreg_absorbs_only_what_it_can_prove
         COMMAND python3 ${CMAKE_SOURCE_DIR}/testbenches/synth/test_ecp5_outreg.py)
