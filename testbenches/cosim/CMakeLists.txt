# testbenches/cosim: lockstep co-simulation of the Verilated blinkspot_top and its C++ model
# (directed and random), the long regression driver (scripts/regress.sh) and the Icarus run.
if(NOT TARGET blinkspot_cosim)
  return()
endif()

blinkspot_catch_test(NAME test_cosim_directed SOURCES test_cosim_directed.cpp
                     LIBS blinkspot_cosim blinkspot_cmodel)
blinkspot_catch_test(NAME test_cosim_random SOURCES test_cosim_random.cpp
                     LIBS blinkspot_cosim blinkspot_cmodel)

blinkspot_catch_test(NAME test_engines SOURCES test_engines.cpp
                     LIBS blinkspot_rtl_engine blinkspot_cosim blinkspot_cmodel)

# scripts/regress.sh FRAMES SEED: the long random regression (and its coverage build).
add_executable(cosim_regress regress_main.cpp)
target_link_libraries(cosim_regress PRIVATE blinkspot_cosim blinkspot_cmodel)
blinkspot_warnings(cosim_regress)
add_executable(cosim_regress_cov EXCLUDE_FROM_ALL regress_main.cpp)
target_link_libraries(cosim_regress_cov PRIVATE blinkspot_cosim_cov blinkspot_cmodel)
blinkspot_warnings(cosim_regress_cov)

# Icarus Verilog simulates the RTL on a few frames; its pins are compared with the C++ model.
find_program(IVERILOG iverilog)
if(IVERILOG)
  add_executable(icarus_gen icarus/icarus_gen.cpp)
  target_link_libraries(icarus_gen PRIVATE blinkspot_cosim blinkspot_cmodel)
  blinkspot_warnings(icarus_gen)
  add_test(NAME icarus_rtl_equals_model_on_a_few_frames
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/icarus/run_icarus.sh $<TARGET_FILE:icarus_gen>
                   ${BLINKSPOT_RTL_DIR} ${CMAKE_CURRENT_BINARY_DIR}/icarus)
  set_tests_properties(icarus_rtl_equals_model_on_a_few_frames PROPERTIES TIMEOUT 900)
  # A build whose width is a multiple of 4 but not of 16 (5 cells per row) and not square.
  add_test(NAME icarus_rtl_equals_model_in_a_build_20_pixels_wide
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/icarus/run_icarus.sh $<TARGET_FILE:icarus_gen>
                   ${BLINKSPOT_RTL_DIR} ${CMAKE_CURRENT_BINARY_DIR}/icarus_w20 20 12)
  set_tests_properties(icarus_rtl_equals_model_in_a_build_20_pixels_wide PROPERTIES TIMEOUT 900)
  # Every RAM unset (BS_RAM_NO_ZERO_INIT: bs_sdp_ram skips its zero-initialization), each word X
  # until written, so an output that depended on a never-written word would show X.
  add_test(NAME icarus_rtl_equals_model_with_every_ram_starting_x
           COMMAND ${CMAKE_COMMAND} -E env ICARUS_FLAGS=-DBS_RAM_NO_ZERO_INIT
                   ${CMAKE_CURRENT_SOURCE_DIR}/icarus/run_icarus.sh $<TARGET_FILE:icarus_gen>
                   ${BLINKSPOT_RTL_DIR} ${CMAKE_CURRENT_BINARY_DIR}/icarus_ram_x)
  set_tests_properties(icarus_rtl_equals_model_with_every_ram_starting_x PROPERTIES TIMEOUT 900)
endif()

# The latency bound (docs/pipeline.md) on the RTL in lockstep with the model; the bench is
# testbenches/cmodel/latency_bench.hpp (with the labeler's patterns).
blinkspot_catch_test(NAME test_latency_bound_rtl SOURCES test_latency_bound_rtl.cpp
                     LIBS blinkspot_cosim blinkspot_cmodel ${OpenCV_LIBS})
target_include_directories(test_latency_bound_rtl PRIVATE ${OpenCV_INCLUDE_DIRS}
                           ${PROJECT_SOURCE_DIR}/testbenches/cmodel
                           ${PROJECT_SOURCE_DIR}/testbenches/labeler)
