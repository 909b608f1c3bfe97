# testbenches/formal: the formal checks of the RTL's `ifdef FORMAL properties (Yosys 0.23 +
# yosys-smtbmc + z3), one run.sh case each; docs/results/verification.md "Formal checks" says
# what each proves. Registered only when the three tools are installed (scripts/setup.sh
# installs yosys and z3), independent of BLINKSPOT_WITH_RTL. A "bmc_N_clocks" test is a bounded
# model check of N clocks from reset; an "induction_K" test is the k-induction step of length K
# (yosys-smtbmc -i), which together with the bounded check of at least K clocks proves the
# properties for every depth. A "cover_N_clocks" test requires every cover() statement to be
# reached within N clocks (yosys-smtbmc -c): the bounded check of that depth is not vacuous.
option(BLINKSPOT_WITH_DEEP_FORMAL
       "Register the formal checks that take ten minutes or more (scripts/formal_deep.sh)" OFF)
find_program(BS_YOSYS yosys)
find_program(BS_SMTBMC yosys-smtbmc)
find_program(BS_Z3 z3)
if(BS_YOSYS AND BS_SMTBMC AND BS_Z3)
  set(run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
  # name, check, depth, mode
  set(checks
      "bs_fifo_formal_bmc_20_clocks fifo 20 bmc"
      "bs_fifo_formal_induction_4 fifo 4 induction"
      "bs_axil_regs_formal_axi_lite_responses_bmc_40_clocks axil_regs 40 bmc"
      "bs_axil_regs_formal_axi_lite_responses_induction_8 axil_regs 8 induction"
      "bs_frame_sync_formal_malformed_frame_rules_bmc_30_clocks frame_sync 30 bmc"
      "bs_frame_sync_formal_malformed_frame_rules_induction_6 frame_sync 6 induction"
      "bs_data_selector_formal_records_images_never_interleave_bmc_40_clocks data_selector 40 bmc"
      "bs_data_selector_formal_records_images_never_interleave_induction_6 data_selector 6 induction"
      "bs_cell_accumulator_formal_labeler_interface_bmc_22_clocks cell_accumulator 22 bmc"
      # the front end's proof: the same properties with the cross-stage invariants
      # (cell_accumulator_proof), base case and k-induction step at k = 4
      "bs_cell_accumulator_formal_labeler_interface_invariants_bmc_4_clocks cell_accumulator_proof 4 bmc"
      "bs_cell_accumulator_formal_labeler_interface_induction_4 cell_accumulator_proof 4 induction"
      "bs_record_builder_formal_output_stream_and_record_format_bmc_17_clocks record_builder 17 bmc"
      "bs_record_builder_formal_drop_policy_output_fifo_8_bmc_16_clocks record_builder_fifo8 16 bmc"
      # the output path's proofs (both FIFO depths): the same properties with the cross-stage
      # invariants (record_builder_proof, record_builder_fifo8_proof), base case and k-induction
      # step at k = 4
      "bs_record_builder_formal_output_stream_and_record_format_invariants_bmc_4_clocks record_builder_proof 4 bmc"
      "bs_record_builder_formal_output_stream_and_record_format_induction_4 record_builder_proof 4 induction"
      "bs_record_builder_formal_drop_policy_output_fifo_8_invariants_bmc_4_clocks record_builder_fifo8_proof 4 bmc"
      "bs_record_builder_formal_drop_policy_output_fifo_8_induction_4 record_builder_fifo8_proof 4 induction"
      # reachability: every cover() of the design is reached within the bounded check's depth
      # (a full RAM; both write responses and a read; a complete frame and a missing start of
      # frame; a frame's last cell)
      "bs_fifo_formal_reaches_full_cover_20_clocks fifo 20 cover"
      "bs_axil_regs_formal_reaches_okay_slverr_read_cover_40_clocks axil_regs 40 cover"
      "bs_frame_sync_formal_reaches_frame_end_and_missing_sof_cover_30_clocks frame_sync 30 cover"
      "bs_cell_accumulator_formal_reaches_last_cell_cover_22_clocks cell_accumulator 22 cover"
      # bs_labeler alone (16 x 8 pixels, 4 labels): any frames to 14 clocks (HEADERs, dropped
      # frames, malformed TRAILERs, the first labels), one frame right after reset to 33 clocks
      # (a REGION, a label freed, a complete TRAILER), and what those 33 clocks reach
      "bs_labeler_formal_item_stream_and_label_bookkeeping_bmc_14_clocks labeler 14 bmc"
      "bs_labeler_formal_one_frame_regions_and_label_bookkeeping_bmc_33_clocks labeler_frame 33 bmc"
      "bs_labeler_formal_reaches_region_label_freed_trailer_cover_33_clocks labeler_frame 33 cover")
  if(BLINKSPOT_WITH_LONG_TESTS)
    # the whole core: about 2 minutes of one core, most of it Yosys
    list(APPEND checks "blinkspot_top_formal_axis_stream_rules_bmc_12_clocks top 12 bmc")
    # the labeler deeper: any frames to 17 clocks (about 1 minute); that one frame up to 32
    # pixels wide reaches the exhaustion of its 4 labels (a LABELS_EXHAUSTED TRAILER at clock 40)
    list(APPEND checks
         "bs_labeler_formal_item_stream_and_label_bookkeeping_bmc_17_clocks labeler 17 bmc"
         "bs_labeler_formal_w32_reaches_exhaustion_cover_41_clocks labeler_w32 41 cover")
  endif()
  if(BLINKSPOT_WITH_DEEP_FORMAL)
    # the properties through that exhaustion, 41 clocks: more than 10 minutes of one core, so out of
    # the CI run (scripts/formal_deep.sh runs it)
    list(APPEND checks "bs_labeler_formal_w32_exhaustion_bmc_41_clocks labeler_w32 41 bmc")
    # label reuse within a frame (three cell rows): reached at clock 55, and the properties
    # through it
    list(APPEND checks
         "bs_labeler_formal_recycle_reaches_label_reuse_cover_56_clocks labeler_recycle 56 cover"
         "bs_labeler_formal_recycle_label_reuse_bmc_58_clocks labeler_recycle 58 bmc")
  endif()
  foreach(entry ${checks})
    separate_arguments(entry)
    list(GET entry 0 name)
    list(GET entry 1 check)
    list(GET entry 2 depth)
    list(GET entry 3 mode)
    add_test(NAME ${name} COMMAND ${run} ${check} ${BLINKSPOT_RTL_DIR} ${work}/${name} ${depth} ${mode})
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "Status: PASSED"
                         FAIL_REGULAR_EXPRESSION "FAILED" TIMEOUT 600)
  endforeach()
  if(BLINKSPOT_WITH_DEEP_FORMAL)
    # at 35 clocks about 10 minutes of one core (z3's time per clock grows past clock 30); the
    # 41 clocks since session 15's three pipeline stages have not been timed yet
    set_tests_properties(bs_labeler_formal_w32_exhaustion_bmc_41_clocks PROPERTIES TIMEOUT 7200)
    # the reuse bmc: 21 CPU-minutes at 46 clocks on the Zen 4 machine of session 11 (z3 near 3
    # minutes a clock at its end); 58 clocks since session 15, not timed yet: four hours
    set_tests_properties(bs_labeler_formal_recycle_label_reuse_bmc_58_clocks PROPERTIES TIMEOUT 14400)
  endif()
  # The checks can fail: each planted bug must make its check fail with an assertion and a
  # counterexample trace (mutate.sh CHECK RTL WORK FILE SED DEPTH).
  function(bs_formal_mutation name check file sed depth)
    add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mutate.sh ${check} ${BLINKSPOT_RTL_DIR}
                                  ${work}/${name} ${file} "${sed}" ${depth})
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "the planted bug is caught"
                         TIMEOUT 300)
  endfunction()
  # bs_axil_regs drops bvalid without bready: the AXI4-Lite response check
  bs_formal_mutation(bs_axil_regs_formal_catches_a_planted_response_drop axil_regs bs_axil_regs.v
    "s/end else if (s_axil_bvalid && s_axil_bready) begin/end else if (s_axil_bvalid) begin/" 24)
  # STATUS.BUSY read from the unsampled core_busy_i (a clock early): the STATUS read check
  bs_formal_mutation(bs_axil_regs_formal_catches_an_unsampled_status_busy axil_regs bs_axil_regs.v
    "s/read_word\\[BS_STATUS_BUSY\\] = core_busy_q;/read_word[BS_STATUS_BUSY] = core_busy_i;/" 24)
  # a STATUS write's deferred W1C clears an event of the write's own clock: the check of STATUS
  # against its update in the write's clock
  bs_formal_mutation(bs_axil_regs_formal_catches_a_deferred_clear_losing_an_event axil_regs
    bs_axil_regs.v "s/(status_q \\& ~(status_w1c_q \\& ~status_set_q))/(status_q \\& ~status_w1c_q)/" 24)
  # the registered room test without its image-beat correction: the check that it never claims
  # room the test of the clock itself would not find
  bs_formal_mutation(bs_record_builder_formal_catches_a_room_test_blind_to_an_image_beat
    record_builder bs_record_builder.v
    "s/wire room_hdr = img_beat_before ? room_hdr_m1_q : room_hdr_q;/wire room_hdr = room_hdr_q;/" 17)
  # the allocator hands out the same never-used label again (alloc_new_q not advanced): the
  # one-frame labeler check
  bs_formal_mutation(bs_labeler_formal_catches_a_label_handed_out_twice labeler_frame bs_labeler.v
    "s/else alloc_new_d = alloc_new_q + 1'b1;/else alloc_new_d = alloc_new_q;/" 20)
endif()
