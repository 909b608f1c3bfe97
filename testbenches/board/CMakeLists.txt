# testbenches/board: the SystemC virtual board (sim/board, docs/board.md): RTL and model DUTs
# agree inside the board, loss under backpressure is the documented one and the host notices
# it, runs are deterministic, the command's errors. Built when the board is.
if(NOT TARGET blinkspot_board)
  return()
endif()
blinkspot_catch_test(NAME board_tests SOURCES test_board.cpp test_board_units.cpp
                     LIBS blinkspot_board)
add_dependencies(board_tests blinkspot)
add_dependencies(board_tests board_study)
target_compile_definitions(board_tests PRIVATE BLINKSPOT_EXE="$<TARGET_FILE:blinkspot>"
                                              BOARD_STUDY_EXE="$<TARGET_FILE:board_study>")
