#include "blinkspot/model/bs_cell_accumulator.hpp"

#include "blinkspot/cell_math.hpp"
#include "blinkspot/params.hpp"

namespace blinkspot::model {

namespace {
// Line buffer word layout: {sy, sx, m00} (kCellSyBits, kCellSxBits, kCellM00Bits).
constexpr int kSxShift = kCellM00Bits;
constexpr int kSyShift = kSxShift + kCellSxBits;
constexpr std::uint32_t kM00Mask = (1u << kCellM00Bits) - 1u;
constexpr std::uint32_t kSxMask = (1u << kCellSxBits) - 1u;
constexpr std::uint32_t kSyMask = (1u << kCellSyBits) - 1u;
constexpr std::uint32_t kLastLineInCell = kCellSize - 1;
}  // namespace

bs_cell_accumulator::bs_cell_accumulator(int col_width)
    : line_buffer_(col_width), col_mask_((1u << col_width) - 1u) {
  reset();
}

void bs_cell_accumulator::reset() {
  s1_valid_q = false;
  s1_m00_q = s1_sx_q = s1_sy_q = s1_line_q = s1_col_q = 0;
  s1_eof_q = s1_sof_q = s1_abort_q = false;
  next_col_q = 0;
  lb_we_q = false;
  // (The RTL's write pending at the reset edge still lands, and lb_q reloads during a reset;
  // neither is modelled: the landed word is in a column that the next line 0 rewrites before
  // anything reads it, and lb_q is read only with s1_valid_q.)
  // lb_waddr_q, lb_wdata_q: no reset (as in the RTL; the RAM takes them only with lb_we_q)
  // lb_q: no reset (as in the RTL; it is read only with s1_valid_q, and reloads every clock)
  s1_frame_q = FrameDescriptor{};
  out_q = Outputs{};
  rd_miss_ = lb_miss_ = false;  // (the stale-read check; its count is kept)
}

bs_cell_accumulator::Outputs bs_cell_accumulator::outputs() const { return out_q; }

void bs_cell_accumulator::step(const Inputs& in) {
  // stage 0: the beat's own sums (cell_math::add_beat on an empty cell)
  const bool in_valid = in.beat.valid && in.beat.mode == static_cast<std::uint32_t>(kModeRecords);
  cell_math::CellSums b;
  cell_math::add_beat(b, in.beat.mask, in.beat.line);

  // the line buffer is read one clock ahead, for the next beat's column (the RTL's header)
  const std::uint32_t beat_next_col = in.beat.last_col ? 0u : (in.beat.col + 1) & col_mask_;
  const std::uint32_t lb_raddr = in_valid ? beat_next_col : next_col_q;

  // stage 1: add the partial sums read from the line buffer (registered: lb_q)
  const std::uint32_t rd = lb_q;
  const bool first_line = s1_line_q == 0;
  const std::uint32_t sum_m00 = ((first_line ? 0 : rd & kM00Mask) + s1_m00_q) & kM00Mask;
  const std::uint32_t sum_sx = ((first_line ? 0 : (rd >> kSxShift) & kSxMask) + s1_sx_q) & kSxMask;
  const std::uint32_t sum_sy = ((first_line ? 0 : (rd >> kSyShift) & kSyMask) + s1_sy_q) & kSyMask;
  const bool emit = s1_valid_q && s1_line_q == kLastLineInCell;

  // the write is registered (lb_*_q) and lands one clock after stage 1 (the RTL's header)
  const bool lb_we = s1_valid_q && s1_line_q != kLastLineInCell;
  bs_sdp_ram<std::uint32_t>::Inputs ri;
  ri.we = lb_we_q;
  ri.waddr = lb_waddr_q;
  ri.wdata = lb_wdata_q;
  ri.re = true;
  ri.raddr = lb_raddr;
  const std::uint32_t lb_rdata = line_buffer_.rdata();  // before this edge, as lb_q samples
  line_buffer_.step(ri);

  // the RTL's FORMAL assertion: the read in lb_q, used by a stage-1 beat of lines 1..3, is of
  // its column and missed no write to it (one landing at the read's edge returns the old word;
  // one landing later but before the beat's own would be overwritten)
  if (s1_valid_q && !first_line && (lb_miss_ || lb_addr_ != s1_col_q)) ++stale_reads_;
  lb_addr_ = rd_addr_;
  lb_miss_ = rd_miss_ || (lb_we && s1_col_q == rd_addr_);
  rd_addr_ = lb_raddr;
  rd_miss_ = (lb_we_q && lb_waddr_q == lb_raddr) || (lb_we && s1_col_q == lb_raddr);

  out_q.sof = s1_sof_q;
  out_q.abort = s1_abort_q;
  if (s1_sof_q) out_q.frame = s1_frame_q;
  out_q.cell_valid = emit;
  out_q.cell_eof = emit && s1_eof_q;
  if (emit) {
    out_q.cell_m00 = sum_m00;
    out_q.cell_sx = sum_sx;
    out_q.cell_sy = sum_sy;
  }

  lb_we_q = lb_we;
  lb_waddr_q = s1_col_q;
  lb_wdata_q = sum_m00 | (sum_sx << kSxShift) | (sum_sy << kSyShift);
  s1_valid_q = in_valid;
  if (in_valid) next_col_q = beat_next_col;
  lb_q = lb_rdata;
  s1_m00_q = b.m00;
  s1_sx_q = b.sx;
  s1_sy_q = b.sy;
  s1_line_q = in.beat.line;
  s1_col_q = in.beat.col;
  s1_eof_q = in.beat.eof;
  s1_sof_q = in.rec_sof;
  s1_abort_q = in.rec_abort;
  if (in.rec_sof) s1_frame_q = in.frame;
}

}  // namespace blinkspot::model
