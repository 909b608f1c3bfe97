# Host software tests (Catch2). The benchmark and the fuzzer's replay are built here too.
blinkspot_catch_test(NAME test_host_roundtrip SOURCES test_roundtrip.cpp LIBS blinkspot_host)
blinkspot_catch_test(NAME test_host_patterns SOURCES test_patterns.cpp LIBS blinkspot_host)
blinkspot_catch_test(NAME test_host_decode SOURCES test_decode.cpp LIBS blinkspot_host)
blinkspot_catch_test(NAME test_host_batches SOURCES test_batches.cpp LIBS blinkspot_host)
blinkspot_catch_test(NAME test_host_column_match SOURCES test_column_match.cpp LIBS blinkspot_host)
blinkspot_catch_test(NAME test_host_track_batch SOURCES test_track_batch.cpp LIBS blinkspot_host)
blinkspot_catch_test(NAME test_host_record_reader SOURCES test_record_reader.cpp LIBS blinkspot_host)
blinkspot_catch_test(NAME test_host_triangulation SOURCES test_triangulation.cpp LIBS blinkspot_host)
blinkspot_catch_test(NAME test_host_config_output SOURCES test_config_output.cpp LIBS blinkspot_host)
blinkspot_catch_test(NAME test_host_output_file SOURCES test_output_file.cpp LIBS blinkspot_host)
blinkspot_catch_test(NAME test_host_args SOURCES test_args.cpp LIBS blinkspot_host)

# CLI tests: the built `blinkspot` on a synthetic measurement made by make_fixture.
add_executable(make_host_fixture make_fixture.cpp)
target_link_libraries(make_host_fixture PRIVATE blinkspot_host)
blinkspot_warnings(make_host_fixture)
set(FIX ${CMAKE_CURRENT_BINARY_DIR}/cli_fixture)
add_test(NAME host_cli_fixture
         COMMAND sh -c "mkdir -p '${FIX}' && '$<TARGET_FILE:make_host_fixture>' '${FIX}' 240")
set_tests_properties(host_cli_fixture PROPERTIES FIXTURES_SETUP host_cli)
set(BS $<TARGET_FILE:blinkspot>)
function(host_cli_test name script)
  add_test(NAME ${name} COMMAND sh -c "${script}")
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED host_cli TIMEOUT 120)
endfunction()
host_cli_test(host_cli_reconstruct_writes_csv_and_ply
  "rm -rf '${FIX}/out' && '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out' --quiet && head -1 '${FIX}/out/points.csv' | grep -qx 'frame,xi,eta,x_c,y_c,size,x,y,z,residual' && [ $(wc -l < '${FIX}/out/points.csv') -gt 50000 ] && head -2 '${FIX}/out/points.ply' | grep -q binary_little_endian")
host_cli_test(host_cli_reconstruct_reads_stdin_per_frame_ply_and_overlays
  "rm -rf '${FIX}/out2' && '${BS}' reconstruct --records - --calib '${FIX}/calib.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out2' --ply per-frame --overlay --quiet < '${FIX}/records.bin' && [ -f '${FIX}/out2/ply/frame_100.ply' ] && [ -f '${FIX}/out2/overlay/frame_100.png' ]")
host_cli_test(host_cli_reconstruct_survives_corrupt_stream_and_reports_offsets
  "rm -rf '${FIX}/out3' && '${BS}' reconstruct --records '${FIX}/bad_records.bin' --calib '${FIX}/calib.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out3' 2> '${FIX}/err3.txt' && grep -q 'byte [0-9]*: .*garbage' '${FIX}/err3.txt' && grep -q 'CRC mismatch' '${FIX}/err3.txt' && ! '${BS}' reconstruct --records '${FIX}/bad_records.bin' --calib '${FIX}/calib.yaml' --out '${FIX}/out3' --strict --quiet")
host_cli_test(host_cli_reconstruct_rejects_bad_files_and_arguments
  "'${BS}' reconstruct --records '${FIX}/garbage.bin' --calib '${FIX}/calib.yaml' --out '${FIX}/out4' --quiet; [ $? -eq 1 ] || exit 1; '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/records.bin' --out '${FIX}/out4' 2>&1 | grep -q 'calib\\|FileStorage\\|YAML' || exit 1; '${BS}' reconstruct --records '${FIX}/records.bin' --out x; [ $? -eq 2 ] && '${BS}' reconstruct --bogus 2>&1 | grep -q \"unknown option '--bogus'\" && '${BS}' reconstruct --records /nonexistent --calib '${FIX}/calib.yaml' --out '${FIX}/out4' 2>&1 | grep -q 'cannot open'")
host_cli_test(host_cli_reconstruct_quiet_still_reports_stream_errors_and_strict_says_why
  "rm -rf '${FIX}/out5' && '${BS}' reconstruct --records '${FIX}/bad_records.bin' --calib '${FIX}/calib.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out5' --quiet 2> '${FIX}/err5.txt' && grep -q 'byte [0-9]*: .*CRC mismatch' '${FIX}/err5.txt' && grep -q 'stream: [1-9][0-9]* errors' '${FIX}/err5.txt' && ! grep -q 'frames,\\|%)' '${FIX}/err5.txt' && ! '${BS}' reconstruct --records '${FIX}/bad_records.bin' --calib '${FIX}/calib.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out5' --quiet --strict 2> '${FIX}/err5s.txt' && grep -q 'CRC mismatch' '${FIX}/err5s.txt' && grep -q 'error: --strict: [1-9][0-9]* stream errors' '${FIX}/err5s.txt' && '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out5' --quiet --strict 2> '${FIX}/err5c.txt' && [ ! -s '${FIX}/err5c.txt' ]")
host_cli_test(host_cli_reconstruct_warns_on_calibration_image_size_mismatch_and_strict_fails
  "rm -rf '${FIX}/out6' && '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib_other_size.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out6' --quiet 2> '${FIX}/err6.txt' && [ $(grep -c 'warning: frame 0: the records. image size is [0-9]*x[0-9]* but the calibration.s camera_image_size .* is [0-9]*x[0-9]*' '${FIX}/err6.txt') -eq 1 ] && ! '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib_other_size.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out6' --quiet --strict 2> '${FIX}/err6s.txt' && grep -q 'error: frame 0: the records. image size' '${FIX}/err6s.txt'")
host_cli_test(host_cli_reconstruct_reports_frame_index_going_back_as_a_restart
  "rm -rf '${FIX}/out7' && '${BS}' reconstruct --records '${FIX}/restart_records.bin' --calib '${FIX}/calib.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out7' --strict 2> '${FIX}/err7.txt' && grep -q 'warning: .*restart_records.bin: byte [0-9]*: .*frame_index goes back from 119 to 0' '${FIX}/err7.txt' && grep -q '1 frame_index restarts (new streams)' '${FIX}/err7.txt'")
host_cli_test(host_cli_reconstruct_names_a_directory_given_as_records
  "'${BS}' reconstruct --records '${FIX}' --calib '${FIX}/calib.yaml' --out '${FIX}/out8' 2> '${FIX}/err8.txt'; [ $? -eq 1 ] && grep -q \"${FIX}: is a directory, not a records file\" '${FIX}/err8.txt'")
host_cli_test(host_cli_reconstruct_rejects_unbounded_frame_field_width
  "'${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --out '${FIX}/out9' --overlay --frames '{frame:0999999999}' 2> '${FIX}/err9.txt'; [ $? -eq 2 ] && grep -q 'width W of 0 ... 20 digits' '${FIX}/err9.txt' && '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --out '${FIX}/out9' --overlay --frames 'f{frame:x}.png' 2>/dev/null; [ $? -eq 2 ]")
host_cli_test(host_cli_reconstruct_missing_or_wrong_size_overlay_frames_give_one_clear_line_each
  "rm -rf '${FIX}/out10' '${FIX}/cam' && mkdir -p '${FIX}/cam' && '${BS}' patterns --out '${FIX}/cam' --spots 9x9 >/dev/null && cp '${FIX}/cam/pattern_00.png' '${FIX}/cam/000001.png' && head -c 1 /dev/zero > '${FIX}/cam/000002.png' && '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out10' --ply none --no-csv --overlay --frames '${FIX}/cam/{frame:06}.png' --quiet 2> '${FIX}/err10.txt' && ! grep -q 'WARN' '${FIX}/err10.txt' && grep -q 'warning: frame 0: camera image .*cam/000000.png: no such file' '${FIX}/err10.txt' && grep -q 'frame 1: camera image .*: size [0-9]*x[0-9]*, the record.s is' '${FIX}/err10.txt' && grep -q 'frame 2: camera image .*: not a readable image' '${FIX}/err10.txt' && [ $(grep -c 'warning: frame [0-9]*: camera image' '${FIX}/err10.txt') -eq 20 ] && grep -q 'further missing camera images are only counted' '${FIX}/err10.txt' && grep -q '240 overlay frames without a camera image' '${FIX}/err10.txt' && [ -f '${FIX}/out10/overlay/frame_100.png' ]")
host_cli_test(host_cli_reconstruct_failed_run_keeps_earlier_points_csv_and_ply
  "rm -rf '${FIX}/out11' && '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out11' --quiet && cksum < '${FIX}/out11/points.csv' > '${FIX}/sum11a' && cksum < '${FIX}/out11/points.ply' >> '${FIX}/sum11a' && : > '${FIX}/empty.bin' && for bad in empty.bin garbage.bin; do '${BS}' reconstruct --records \"${FIX}/$bad\" --calib '${FIX}/calib.yaml' --config '${FIX}/config.yaml' --out '${FIX}/out11' --quiet 2> '${FIX}/err11.txt'; [ $? -eq 1 ] || exit 1; grep -q 'holds no valid record' '${FIX}/err11.txt' || exit 1; done && cksum < '${FIX}/out11/points.csv' > '${FIX}/sum11b' && cksum < '${FIX}/out11/points.ply' >> '${FIX}/sum11b' && cmp '${FIX}/sum11a' '${FIX}/sum11b' && [ ! -e '${FIX}/out11/points.csv.partial' ] && [ ! -e '${FIX}/out11/points.ply.partial' ]")
host_cli_test(host_cli_reconstruct_frames_pattern_needs_exactly_one_frame_field_and_overlay
  "for p in 'f{frame:6}.png' 'f{fram}.png' 'a.png' '{frame}{frame}.png' 'f{frame:0}.png' 'f{frame:021}.png' 'f{frame}}.png' 'f{{frame}.png'; do '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --out '${FIX}/out12' --overlay --frames \"$p\" 2> '${FIX}/err12.txt'; [ $? -eq 2 ] || { echo \"accepted: $p\"; exit 1; }; grep -q -- '--frames' '${FIX}/err12.txt' || exit 1; done; [ ! -e '${FIX}/out12' ] && '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --out '${FIX}/out12' --frames 'f{frame}.png' 2> '${FIX}/err12.txt'; [ $? -eq 2 ] && grep -q -- '--frames is for the overlays: give --overlay' '${FIX}/err12.txt' && [ ! -e '${FIX}/out12' ]")
host_cli_test(host_cli_option_missing_its_value_does_not_take_the_next_option
  "rm -rf '${FIX}/cwd13' && mkdir -p '${FIX}/cwd13' && cd '${FIX}/cwd13' && '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --out --quiet 2> err.txt; [ $? -eq 2 ] && grep -q \"option '--out' needs a value\" err.txt && [ ! -e ./--quiet ] && '${BS}' patterns --out --spots 9x9 2> err.txt; [ $? -eq 2 ] && [ ! -e ./--spots ] && '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --out o --k-f -3 2> err.txt; [ $? -eq 2 ] && grep -q 'k_f' err.txt")
host_cli_test(host_cli_bad_config_value_is_exit_1_naming_file_and_key
  "printf '%%YAML:1.0\\n---\\ntracking:\\n  theta_d: -3\\n' > '${FIX}/bad_td.yaml' && printf '%%YAML:1.0\\n---\\npipeline:\\n  theta_b: 300\\n' > '${FIX}/bad_tb.yaml' && for c in bad_td.yaml bad_tb.yaml; do '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --config \"${FIX}/$c\" --out '${FIX}/out14' --quiet 2> '${FIX}/err14.txt'; [ $? -eq 1 ] || exit 1; grep -q \"$c: \" '${FIX}/err14.txt' || exit 1; '${BS}' patterns --out '${FIX}/pat14' --config \"${FIX}/$c\" 2> /dev/null; [ $? -eq 1 ] || exit 1; done; grep -q 'pipeline.theta_b' '${FIX}/err14.txt'")
host_cli_test(host_cli_directory_as_config_or_calib_is_named_as_a_directory
  "mkdir -p '${FIX}/adir' && '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/adir' --out '${FIX}/out15' 2> '${FIX}/err15.txt'; [ $? -eq 1 ] || exit 1; grep -q 'adir: is a directory' '${FIX}/err15.txt' && ! grep -q 'Assertion\\|215' '${FIX}/err15.txt' || exit 1; '${BS}' reconstruct --records '${FIX}/records.bin' --calib '${FIX}/calib.yaml' --config '${FIX}/adir' --out '${FIX}/out15' 2> '${FIX}/err15.txt'; [ $? -eq 1 ] || exit 1; grep -q 'adir: is a directory' '${FIX}/err15.txt' || exit 1; '${BS}' patterns --out '${FIX}/pat15' --config '${FIX}/adir' 2> '${FIX}/err15.txt'; [ $? -eq 1 ] || exit 1; grep -q 'adir: is a directory' '${FIX}/err15.txt' && ! grep -q 'Assertion' '${FIX}/err15.txt'")
host_cli_test(host_cli_patterns_out_an_existing_file_says_why
  "printf 'x' > '${FIX}/afile.md' && '${BS}' patterns --out '${FIX}/afile.md' 2> '${FIX}/err16.txt'; [ $? -eq 1 ] && grep -q 'afile.md: cannot create output directory: exists and is not a directory' '${FIX}/err16.txt' && [ \"$(cat '${FIX}/afile.md')\" = x ]")
host_cli_test(host_cli_scene_missing_height_map_gives_only_the_tools_message
  "printf 'objects:\\n  - {type: heightmap, png: nothere.png, size_mm: [60, 60], height_mm: 24}\\n' > '${FIX}/hm_scene.yaml' && '${BS}' render --scene '${FIX}/hm_scene.yaml' --out '${FIX}/out17' --frames 1 --quiet 2> '${FIX}/err17.txt'; [ $? -eq 1 ] && grep -q 'cannot read height map' '${FIX}/err17.txt' && ! grep -q 'WARN\\|findDecoder' '${FIX}/err17.txt' && [ $(wc -l < '${FIX}/err17.txt') -eq 1 ]")
host_cli_test(host_cli_help
  "'${BS}' reconstruct --help | grep -q -- --records && '${BS}' patterns --help | grep -q -- --spots")
host_cli_test(host_cli_patterns_writes_q_pngs_and_json
  "rm -rf '${FIX}/pat' && '${BS}' patterns --out '${FIX}/pat' --spots 9x9 && [ $(ls '${FIX}/pat'/pattern_*.png | wc -l) -eq 6 ] && grep -q '\"pattern_count\": 6' '${FIX}/pat/patterns.json'")
host_cli_test(host_cli_patterns_full_disk_is_exit_1_naming_the_file
  "rm -rf '${FIX}/patfull' && mkdir -p '${FIX}/patfull' && ln -s /dev/full '${FIX}/patfull/patterns.json' && '${BS}' patterns --out '${FIX}/patfull' 2> '${FIX}/patfull.txt'; [ $? -eq 1 ] && grep -q 'patfull/patterns.json: cannot write: No space left on device' '${FIX}/patfull.txt'")
host_cli_test(host_cli_patterns_rejects_huge_projector_as_usage_error
  "'${BS}' patterns --out '${FIX}/pathuge' --projector 100000x100000 2> '${FIX}/pathuge.txt'; [ $? -eq 2 ] && grep -q 'at most 8192' '${FIX}/pathuge.txt' && [ ! -e '${FIX}/pathuge' ]")
host_cli_test(host_cli_stdout_write_error_is_exit_1
  "'${BS}' --help > /dev/full 2> '${FIX}/stdout_full.txt'; [ $? -eq 1 ] || exit 1; grep -q 'cannot write standard output' '${FIX}/stdout_full.txt' || exit 1; '${BS}' patterns --help > /dev/full 2>/dev/null; [ $? -eq 1 ] || exit 1; '${BS}' --version > /dev/null")
host_cli_test(host_cli_patterns_rejects_overlap_with_message
  "'${BS}' patterns --out '${FIX}/pat2' --interval-x 0 2>&1 | grep -q 'spots (0, 0) and (1, 0) would overlap'; r=$?; '${BS}' patterns --out '${FIX}/pat2' --interval-x 0 2>/dev/null; [ $? -eq 2 ] && [ $r -eq 0 ]")

# The benchmark (docs/results/performance.md, "Host"): built, not registered as a test.
add_executable(bench_host bench_host.cpp)
target_link_libraries(bench_host PRIVATE blinkspot_host)
blinkspot_warnings(bench_host)
