# sim/cosim: the Verilated builds of blinkspot_top, the lockstep co-simulation harness
# (library blinkspot_cosim) and the rtl engine (library blinkspot_rtl_engine, linked into the
# blinkspot command when it exists).
if(NOT BLINKSPOT_WITH_RTL)
  return()
endif()

blinkspot_verilator_flags(BLINKSPOT_VERILATOR_FLAGS)
set(BLINKSPOT_VERILATOR_ARGS
    --top-module blinkspot_top -I${BLINKSPOT_RTL_DIR}/include -y ${BLINKSPOT_RTL_DIR}
    ${BLINKSPOT_VERILATOR_FLAGS})

# The project warnings apply to our sources only, not to the Verilator-generated code.
function(blinkspot_cosim_warnings)
  set(warn -Wall -Wextra)
  if(BLINKSPOT_WERROR)
    list(APPEND warn -Werror)
  endif()
  set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "${warn}")
endfunction()

# blinkspot_verilate_top(TARGET PREFIX [COVERAGE] PARAMS -Gx=y...)
function(blinkspot_verilate_top target prefix)
  cmake_parse_arguments(V "COVERAGE" "" "PARAMS" ${ARGN})
  set(extra)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${prefix})
  if(V_COVERAGE)
    set(extra COVERAGE)
    set(dir ${dir}_cov)
  endif()
  verilate(${target} ${extra} TRACE_FST PREFIX ${prefix}
           DIRECTORY ${dir}
           SOURCES ${BLINKSPOT_RTL_DIR}/blinkspot_top.v
           VERILATOR_ARGS ${BLINKSPOT_VERILATOR_ARGS} ${BLINKSPOT_RTL_DIGEST_DEFINE} ${V_PARAMS})
endfunction()

set(BLINKSPOT_COSIM_SOURCES src/targets.cpp src/lockstep.cpp)

add_library(blinkspot_cosim STATIC ${BLINKSPOT_COSIM_SOURCES})
target_include_directories(blinkspot_cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(blinkspot_cosim PUBLIC blinkspot_cmodel)
blinkspot_verilate_top(blinkspot_cosim Vblinkspot_top)
blinkspot_verilate_top(blinkspot_cosim Vblinkspot_top_lab PARAMS -GMAX_LABELS=8)
blinkspot_verilate_top(blinkspot_cosim Vblinkspot_top_2k PARAMS -GMAX_WIDTH=2048 -GMAX_HEIGHT=2048)
blinkspot_verilate_top(blinkspot_cosim Vblinkspot_top_fifo PARAMS -GOUT_FIFO_DEPTH=16 -GITEM_FIFO_DEPTH=4)

add_library(blinkspot_rtl_engine STATIC src/rtl_engine.cpp)
target_include_directories(blinkspot_rtl_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(blinkspot_rtl_engine PUBLIC blinkspot_cosim)
blinkspot_cosim_warnings(${BLINKSPOT_COSIM_SOURCES} src/rtl_engine.cpp)

# The coverage build (scripts/regress.sh --coverage): the same harness with every Verilated
# build instrumented for line coverage. Not built by default.
add_library(blinkspot_cosim_cov STATIC EXCLUDE_FROM_ALL ${BLINKSPOT_COSIM_SOURCES})
target_include_directories(blinkspot_cosim_cov PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(blinkspot_cosim_cov PUBLIC blinkspot_cmodel)
# Only the builds the regression runs on are instrumented.
target_compile_definitions(blinkspot_cosim_cov PRIVATE BLINKSPOT_COSIM_DEFAULT_ONLY=1)
blinkspot_verilate_top(blinkspot_cosim_cov Vblinkspot_top COVERAGE)
blinkspot_verilate_top(blinkspot_cosim_cov Vblinkspot_top_fifo COVERAGE
                       PARAMS -GOUT_FIFO_DEPTH=16 -GITEM_FIFO_DEPTH=4)
