#include "blinkspot/model/blinkspot_top.hpp"

#include <stdexcept>

#include "blinkspot/params.hpp"

namespace blinkspot::model {

namespace {
constexpr int kTlastBit = 32;  // output FIFO word: {tuser, tlast, tdata[31:0]}
constexpr int kTuserBit = 33;
constexpr std::uint64_t kDataMask = 0xFFFFFFFFull;
}  // namespace

int top_col_width(int max_width) {
  int w = 0;
  while ((1 << w) < max_width / kPixelsPerBeat) ++w;
  return w;
}

namespace {
// blinkspot_top.v's initial-block check of OUT_FIFO_DEPTH (the others are the modules' own).
const TopParams& checked(const TopParams& p) {
  const int d = p.out_fifo_depth;
  if (d < kMinOutFifoDepth || d > kLargestOutFifoDepth || (d & (d - 1)) != 0)
    throw std::invalid_argument(
        "blinkspot_top: OUT_FIFO_DEPTH must be a power of two in 16..524288");
  return p;
}

// blinkspot_top.v's ITEM_DEPTH: ITEM_FIFO_DEPTH, or when it is 0 a power of two >= the cells of
// a row (the labeler's largest REGION burst, at a frame's end), at least kMinItemFifoDepth.
int top_item_depth(const TopParams& p) {
  if (p.item_fifo_depth != 0) return p.item_fifo_depth;
  int burst = 1;
  while (burst < p.max_width / kCellSize) burst <<= 1;
  return burst > kMinItemFifoDepth ? burst : kMinItemFifoDepth;
}
}  // namespace

blinkspot_top::blinkspot_top(const TopParams& p)
    : params_(checked(p)),
      u_regs(p.max_width, p.max_height, p.max_labels),
      u_frame_sync(top_col_width(p.max_width)),
      u_binarize(),
      u_cell_accumulator(top_col_width(p.max_width)),
      u_labeler(p.max_width, p.max_height, p.max_labels),
      u_record_builder(top_item_depth(p)),
      u_data_selector(),
      u_out_fifo(p.out_fifo_depth) {}

blinkspot_top::Outputs blinkspot_top::outputs() const {
  const auto ro = u_regs.outputs();
  const auto oo = u_out_fifo.outputs();
  Outputs o;
  o.s_axis_tready = true;
  o.m_axis_tdata = static_cast<std::uint32_t>(oo.out_data & kDataMask);
  o.m_axis_tvalid = oo.out_valid;
  o.m_axis_tlast = ((oo.out_data >> kTlastBit) & 1u) != 0;
  o.m_axis_tuser = ((oo.out_data >> kTuserBit) & 1u) != 0;
  o.s_axil_awready = ro.awready;
  o.s_axil_wready = ro.wready;
  o.s_axil_bresp = ro.bresp;
  o.s_axil_bvalid = ro.bvalid;
  o.s_axil_arready = ro.arready;
  o.s_axil_rdata = ro.rdata;
  o.s_axil_rresp = ro.rresp;
  o.s_axil_rvalid = ro.rvalid;
  return o;
}

void blinkspot_top::step(const Inputs& in) {
  if (!in.rst_n) {
    u_regs.reset();
    u_frame_sync.reset();
    u_binarize.reset();
    u_cell_accumulator.reset();
    u_labeler.reset();
    u_record_builder.reset();
    u_data_selector.reset();
    u_out_fifo.reset();
    return;
  }
  // every module's outputs before this edge
  const auto ro = u_regs.outputs();
  const auto fo = u_frame_sync.outputs();
  const auto bo = u_binarize.outputs();
  const auto co = u_cell_accumulator.outputs();
  const auto lo = u_labeler.outputs();
  const auto rbo = u_record_builder.outputs();
  const auto so = u_data_selector.outputs();
  const auto oo = u_out_fifo.outputs();

  bs_axil_regs::Inputs ri;
  ri.awaddr = in.s_axil_awaddr;
  ri.awvalid = in.s_axil_awvalid;
  ri.wdata = in.s_axil_wdata;
  ri.wstrb = in.s_axil_wstrb;
  ri.wvalid = in.s_axil_wvalid;
  ri.bready = in.s_axil_bready;
  ri.araddr = in.s_axil_araddr;
  ri.arvalid = in.s_axil_arvalid;
  ri.rready = in.s_axil_rready;
  ri.frame_count = fo.frame_count;
  ri.in_frame = fo.in_frame;
  ri.active_enable = fo.active_enable;
  // blinkspot_top.v's core_busy: every stage's valid or strobe output
  ri.core_busy = fo.in_frame || fo.beat.valid || fo.rec_sof || fo.rec_abort || fo.img_abort ||
                 bo.beat.valid || bo.rec_sof || bo.rec_abort || bo.img_abort || co.sof ||
                 co.cell_valid || co.abort || lo.busy || lo.item_valid || rbo.busy ||
                 rbo.out_valid || so.out_valid || oo.nonempty;
  ri.malformed = fo.malformed;
  ri.rec_drop = rbo.rec_drop;
  ri.region_drop = rbo.region_drop;
  ri.record_done = rbo.record_done;
  ri.record_flags = rbo.record_flags;
  ri.img_drop = so.img_drop;
  ri.frame_drop = lo.frame_drop;

  bs_frame_sync::Inputs fi;
  fi.s_tdata = in.s_axis_tdata;
  fi.s_tvalid = in.s_axis_tvalid;
  fi.s_tuser = in.s_axis_tuser;
  fi.s_tlast = in.s_axis_tlast;
  fi.cfg.enable = ro.cfg_enable;
  fi.cfg.mode = ro.cfg_mode;
  fi.cfg.width = ro.cfg_width;
  fi.cfg.height = ro.cfg_height;
  fi.cfg.theta_b = ro.cfg_theta_b;
  fi.cfg.theta_l = ro.cfg_theta_l;
  fi.clear_counters = ro.clear;

  bs_binarize::Inputs bi;
  bi.beat = fo.beat;
  bi.theta_b = fo.frame.theta_b;
  bi.rec_sof = fo.rec_sof;
  bi.rec_abort = fo.rec_abort;
  bi.img_abort = fo.img_abort;
  bi.frame = fo.frame;

  bs_cell_accumulator::Inputs ci;
  ci.beat = bo.beat;
  ci.rec_sof = bo.rec_sof;
  ci.rec_abort = bo.rec_abort;
  ci.frame = bo.frame;

  bs_labeler::Inputs li;
  li.sof = co.sof;
  li.frame_index = co.frame.frame_index;
  li.frame_width = co.frame.width;
  li.frame_height = co.frame.height;
  li.frame_theta_b = co.frame.theta_b;
  li.frame_theta_l = co.frame.theta_l;
  li.cell_valid = co.cell_valid;
  li.cell_m00 = co.cell_m00;
  li.cell_sx = co.cell_sx;
  li.cell_sy = co.cell_sy;
  li.cell_eof = co.cell_eof;
  li.abort = co.abort;

  bs_record_builder::Inputs rbi;
  rbi.item_valid = lo.item_valid;
  rbi.item.kind = lo.item_kind;
  rbi.item.frame_index = lo.item_frame_index;
  rbi.item.width = lo.item_width;
  rbi.item.height = lo.item_height;
  rbi.item.theta_b = lo.item_theta_b;
  rbi.item.theta_l = lo.item_theta_l;
  rbi.item.m00 = lo.item_m00;
  rbi.item.m10 = lo.item_m10;
  rbi.item.m01 = lo.item_m01;
  rbi.item.cell_x0 = lo.item_cell_x0;
  rbi.item.cell_y0 = lo.item_cell_y0;
  rbi.item.cell_x1 = lo.item_cell_x1;
  rbi.item.cell_y1 = lo.item_cell_y1;
  rbi.item.flags = lo.item_flags;
  rbi.fifo_free = oo.free;
  rbi.sel_valid = so.out_valid;
  rbi.sel_ready = so.rec_ready;
  rbi.hold = so.hold;

  bs_data_selector::Inputs si;
  si.beat = bo.beat;
  si.img_abort = bo.img_abort;
  si.rec_valid = rbo.out_valid;
  si.rec_data = rbo.out_data;
  si.rec_last = rbo.out_last;
  si.rec_busy = rbo.busy;
  si.lab_busy = lo.busy;
  si.fifo_free = oo.free;

  bs_fifo<std::uint64_t>::Inputs oi;
  oi.push = so.out_valid;
  oi.push_data = static_cast<std::uint64_t>(so.out_data) |
                 (static_cast<std::uint64_t>(so.out_last) << kTlastBit) |
                 (static_cast<std::uint64_t>(so.out_user) << kTuserBit);
  oi.pop = in.m_axis_tready;

  u_regs.step(ri);
  u_frame_sync.step(fi);
  u_binarize.step(bi);
  u_cell_accumulator.step(ci);
  u_labeler.step(li);
  u_record_builder.step(rbi);
  u_data_selector.step(si);
  u_out_fifo.step(oi);
}

}  // namespace blinkspot::model
