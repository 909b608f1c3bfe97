# bench_fastpath: fast path vs OpenCV threshold + connectedComponentsWithStats, side by side on
# rendered blink-spot frames. Built with the project, not a CTest test except a 1-repetition
# smoke run (the timings are meaningless there).
add_executable(bench_fastpath bench_fastpath.cpp)
target_link_libraries(bench_fastpath PRIVATE blinkspot_cmodel ${OpenCV_LIBS})
target_include_directories(bench_fastpath PRIVATE ${OpenCV_INCLUDE_DIRS})
blinkspot_warnings(bench_fastpath)
add_test(NAME bench_fastpath_smoke COMMAND bench_fastpath --reps 1 --warmup 0)
set_tests_properties(bench_fastpath_smoke PROPERTIES TIMEOUT 120)
