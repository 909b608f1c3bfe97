// rtl_dut.hpp: the Verilated bs_labeler behind the bench's Dut interface. LABELER_VTOP names the
// Verilated class (one per parameter set, see CMakeLists.txt).
#pragma once

#include <memory>

#include "labeler_bench.hpp"
#include "verilated.h"

namespace labeler_tb {

template <class VTop>
class RtlDut : public Dut {
 public:
  RtlDut() : ctx_(std::make_unique<VerilatedContext>()) {
    top_ = std::make_unique<VTop>(ctx_.get());
    top_->clk = 0;
    top_->rst_n = 0;
    top_->eval();
  }
  ~RtlDut() override { top_->final(); }

  void reset() override {
    top_->rst_n = 0;
    apply(Inputs{});
    clock();
    clock();
    top_->rst_n = 1;
  }

  void step(const Inputs& in) override {
    apply(in);
    clock();
  }

  Outputs outputs() const override {
    Outputs o;
    o.item_valid = top_->item_valid_o;
    o.item_kind = top_->item_kind_o;
    o.item_frame_index = top_->item_frame_index_o;
    o.item_width = top_->item_width_o;
    o.item_height = top_->item_height_o;
    o.item_theta_b = top_->item_theta_b_o;
    o.item_theta_l = top_->item_theta_l_o;
    o.item_m00 = top_->item_m00_o;
    o.item_m10 = top_->item_m10_o;
    o.item_m01 = top_->item_m01_o;
    o.item_cell_x0 = top_->item_cell_x0_o;
    o.item_cell_y0 = top_->item_cell_y0_o;
    o.item_cell_x1 = top_->item_cell_x1_o;
    o.item_cell_y1 = top_->item_cell_y1_o;
    o.item_flags = top_->item_flags_o;
    o.busy = top_->busy_o;
    o.frame_drop = top_->frame_drop_o;
    return o;
  }

 private:
  void apply(const Inputs& in) {
    top_->sof_i = in.sof;
    top_->frame_index_i = in.frame_index;
    top_->frame_width_i = in.frame_width;
    top_->frame_height_i = in.frame_height;
    top_->frame_theta_b_i = in.frame_theta_b;
    top_->frame_theta_l_i = in.frame_theta_l;
    top_->cell_valid_i = in.cell_valid;
    top_->cell_m00_i = in.cell_m00;
    top_->cell_sx_i = in.cell_sx;
    top_->cell_sy_i = in.cell_sy;
    top_->cell_eof_i = in.cell_eof;
    top_->abort_i = in.abort;
  }
  void clock() {
    top_->clk = 0;
    top_->eval();
    top_->clk = 1;
    top_->eval();
  }

  std::unique_ptr<VerilatedContext> ctx_;
  std::unique_ptr<VTop> top_;
};

}  // namespace labeler_tb
