# The record reader's fuzz target. libFuzzer builds need clang (scripts/fuzz.sh); here the same
# harness is built with the project's compiler and a replay main(), and CTest runs the seed
# corpus plus 20,000 deterministic mutations of it on every build.
add_executable(fuzz_record_reader_replay fuzz_record_reader.cpp replay_main.cpp)
target_link_libraries(fuzz_record_reader_replay PRIVATE blinkspot_host)
blinkspot_warnings(fuzz_record_reader_replay)
add_test(NAME fuzz_record_reader_smoke COMMAND fuzz_record_reader_replay 20000)
set_tests_properties(fuzz_record_reader_smoke PROPERTIES TIMEOUT 300)
