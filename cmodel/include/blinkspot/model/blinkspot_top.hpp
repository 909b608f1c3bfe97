// blinkspot_top: C++ twin of rtl/blinkspot_top.v. Reads every submodule's outputs (registers),
// wires them into every submodule's inputs exactly as blinkspot_top.v does, and steps them all:
// the semantics of non-blocking assignment. Inputs / Outputs are the top-level pins.
#pragma once

#include <cstdint>

#include "blinkspot/model/bs_axil_regs.hpp"
#include "blinkspot/model/bs_binarize.hpp"
#include "blinkspot/model/bs_cell_accumulator.hpp"
#include "blinkspot/model/bs_data_selector.hpp"
#include "blinkspot/model/bs_fifo.hpp"
#include "blinkspot/model/bs_frame_sync.hpp"
#include "blinkspot/model/bs_labeler.hpp"
#include "blinkspot/model/bs_record_builder.hpp"

namespace blinkspot::model {

// The top-level parameters of blinkspot_top.v.
struct TopParams {
  int max_width = 512;
  int max_height = 512;
  int max_labels = 2048;
  int out_fifo_depth = 1024;
  // 0: derived from max_width, as blinkspot_top.v's default (top_item_depth)
  int item_fifo_depth = 0;
};

// The top-level input pins.
struct TopInputs {
  bool rst_n = true;
  std::uint32_t s_axis_tdata = 0;
  bool s_axis_tvalid = false;
  bool s_axis_tuser = false;
  bool s_axis_tlast = false;
  bool m_axis_tready = false;
  std::uint32_t s_axil_awaddr = 0;
  bool s_axil_awvalid = false;
  std::uint32_t s_axil_wdata = 0;
  std::uint32_t s_axil_wstrb = 0;
  bool s_axil_wvalid = false;
  bool s_axil_bready = false;
  std::uint32_t s_axil_araddr = 0;
  bool s_axil_arvalid = false;
  bool s_axil_rready = false;
};

// The top-level output pins.
struct TopOutputs {
  bool s_axis_tready = true;
  std::uint32_t m_axis_tdata = 0;
  bool m_axis_tvalid = false;
  bool m_axis_tlast = false;
  bool m_axis_tuser = false;
  bool s_axil_awready = false;
  bool s_axil_wready = false;
  std::uint32_t s_axil_bresp = 0;
  bool s_axil_bvalid = false;
  bool s_axil_arready = false;
  std::uint32_t s_axil_rdata = 0;
  std::uint32_t s_axil_rresp = 0;
  bool s_axil_rvalid = false;
};

class blinkspot_top {
 public:
  using Inputs = TopInputs;
  using Outputs = TopOutputs;

  explicit blinkspot_top(const TopParams& p = TopParams{});
  Outputs outputs() const;
  void step(const Inputs& in);
  const TopParams& params() const { return params_; }
  // Submodules, for tests and debugging.
  const bs_labeler& labeler() const { return u_labeler; }
  const bs_frame_sync& frame_sync() const { return u_frame_sync; }
  const bs_cell_accumulator& cell_accumulator() const { return u_cell_accumulator; }
  const bs_record_builder& record_builder() const { return u_record_builder; }
  const bs_data_selector& data_selector() const { return u_data_selector; }
  const bs_fifo<std::uint64_t>& out_fifo() const { return u_out_fifo; }

 private:
  TopParams params_;
  bs_axil_regs u_regs;
  bs_frame_sync u_frame_sync;
  bs_binarize u_binarize;
  bs_cell_accumulator u_cell_accumulator;
  bs_labeler u_labeler;
  bs_record_builder u_record_builder;
  bs_data_selector u_data_selector;
  bs_fifo<std::uint64_t> u_out_fifo;
};

// Bits of a cell column index for a build: $clog2(MAX_WIDTH / 4) of blinkspot_top.v.
int top_col_width(int max_width);

}  // namespace blinkspot::model
