# sim/board: the SystemC 2.3.4 virtual board (docs/board.md): camera head, the pipeline as a
# selectable DUT (the Verilated RTL built with `verilator --sc`, or the C++ cycle model in an
# sc_module), board FIFO, DMA engine, host driver and host consumer; library blinkspot_board and
# the sizing-study tool board_study. Optional like sim/cosim: it needs the Verilated RTL and
# SystemC.
if(NOT BLINKSPOT_WITH_RTL)
  message(STATUS "sim/board: skipped (BLINKSPOT_WITH_RTL is OFF)")
  return()
endif()

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(SYSTEMC QUIET IMPORTED_TARGET systemc)
endif()
if(NOT SYSTEMC_FOUND)
  message(STATUS "sim/board: SystemC (systemc.pc) not found: the virtual board is not built "
                 "(install libsystemc-dev)")
  return()
endif()
message(STATUS "sim/board: SystemC ${SYSTEMC_VERSION} found, building the virtual board")

# The same Verilator arguments as sim/cosim's builds of blinkspot_top, here for `--sc`.
blinkspot_verilator_flags(BLINKSPOT_BOARD_VERILATOR_FLAGS)
set(BLINKSPOT_BOARD_VERILATOR_ARGS
    --top-module blinkspot_top -I${BLINKSPOT_RTL_DIR}/include -y ${BLINKSPOT_RTL_DIR}
    ${BLINKSPOT_BOARD_VERILATOR_FLAGS} ${BLINKSPOT_RTL_DIGEST_DEFINE})

file(GLOB BLINKSPOT_BOARD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(blinkspot_board STATIC ${BLINKSPOT_BOARD_SOURCES})
target_include_directories(blinkspot_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(blinkspot_board PUBLIC blinkspot_host blinkspot_cmodel blinkspot_scene
                                             PkgConfig::SYSTEMC)
# Its own prefix: the class must not clash with sim/cosim's Vblinkspot_top in one executable.
verilate(blinkspot_board SYSTEMC PREFIX Vbs_board_top
         DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/Vbs_board_top
         SOURCES ${BLINKSPOT_RTL_DIR}/blinkspot_top.v
         VERILATOR_ARGS ${BLINKSPOT_BOARD_VERILATOR_ARGS})
# libsystemc.so's own main() needs an sc_main; a static library's object would never be pulled
# in for it, so every executable that links the board compiles this one file itself.
target_sources(blinkspot_board INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/entry/sc_main.cpp)
# The project warnings apply to our sources only, not to the Verilator-generated code.
set(board_warn -Wall -Wextra)
if(BLINKSPOT_WERROR)
  list(APPEND board_warn -Werror)
endif()
set_source_files_properties(${BLINKSPOT_BOARD_SOURCES} PROPERTIES COMPILE_OPTIONS "${board_warn}")

# The sizing study of docs/results/board.md (scripts/board_study.sh runs it).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/board_study.cpp)
  add_executable(board_study tools/board_study.cpp)
  target_link_libraries(board_study PRIVATE blinkspot_board)
  blinkspot_warnings(board_study)
endif()
