#include "blinkspot/model/top_driver.hpp"

#include <stdexcept>
#include <string>

#include "blinkspot/params.hpp"

namespace blinkspot::model {

namespace {
// Clocks allowed after the last beat for a record to appear (the labeler needs a few cell
// rows; a long margin costs nothing when the record comes early).
constexpr std::uint64_t kRecordTimeoutBase = 200000;
}  // namespace

std::vector<StreamBeat> frame_beats(const std::uint8_t* pixels, int width, int height) {
  std::vector<StreamBeat> v;
  const int beats = width / kPixelsPerBeat;
  v.reserve(static_cast<std::size_t>(beats) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    for (int b = 0; b < beats; ++b) {
      StreamBeat s;
      const std::uint8_t* p = pixels + static_cast<std::size_t>(y) * width + b * kPixelsPerBeat;
      for (int i = 0; i < kPixelsPerBeat; ++i)
        s.data |= static_cast<std::uint32_t>(p[i]) << (kPixelBits * i);
      s.user = (y == 0 && b == 0);
      s.last = (b == beats - 1);
      v.push_back(s);
    }
  }
  return v;
}

TopDriver::TopDriver(PinTarget& target, std::uint64_t seed) : target_(target), rng_(seed) {}

bool TopDriver::chance(double p) {
  if (p >= 1.0) return true;
  if (p <= 0.0) return false;
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p;
}

void TopDriver::reset(int cycles) {
  beats_.clear();
  axil_queue_.clear();
  cur_active_ = false;
  stall_left_ = 0;
  TopInputs in;
  in.rst_n = false;
  for (int i = 0; i < cycles; ++i) {
    target_.step(in);
    ++cycle_;
  }
}

void TopDriver::tick() {
  const TopOutputs o = target_.outputs();
  TopInputs in;
  in.rst_n = true;

  // AXI4-Lite master
  if (!cur_active_ && !axil_queue_.empty()) {
    cur_ = axil_queue_.front();
    axil_queue_.pop_front();
    cur_active_ = true;
    aw_done_ = w_done_ = ar_done_ = false;
  }
  bool aw_hs = false, w_hs = false, ar_hs = false, b_hs = false, r_hs = false;
  if (cur_active_ && !cur_.is_read) {
    in.s_axil_awaddr = cur_.addr;
    in.s_axil_awvalid = !aw_done_;
    in.s_axil_wdata = cur_.data;
    in.s_axil_wstrb = cur_.strb;
    in.s_axil_wvalid = !w_done_;
    in.s_axil_bready = chance(timing.axil_ready_prob);
    aw_hs = in.s_axil_awvalid && o.s_axil_awready;
    w_hs = in.s_axil_wvalid && o.s_axil_wready;
    b_hs = in.s_axil_bready && o.s_axil_bvalid;
  } else if (cur_active_) {
    in.s_axil_araddr = cur_.addr;
    in.s_axil_arvalid = !ar_done_;
    in.s_axil_rready = chance(timing.axil_ready_prob);
    ar_hs = in.s_axil_arvalid && o.s_axil_arready;
    r_hs = in.s_axil_rready && o.s_axil_rvalid && ar_done_;
  }

  // video source
  if (!beats_.empty() && chance(timing.in_valid_prob)) {
    in.s_axis_tvalid = true;
    in.s_axis_tdata = beats_.front().data;
    in.s_axis_tuser = beats_.front().user;
    in.s_axis_tlast = beats_.front().last;
    beats_.pop_front();
  }

  // sink
  if (stall_left_ == 0 && timing.stall_start_prob > 0.0 && chance(timing.stall_start_prob)) {
    stall_left_ = timing.stall_min;
    if (timing.stall_max > timing.stall_min)
      stall_left_ += std::uniform_int_distribution<std::uint32_t>(
          0, timing.stall_max - timing.stall_min)(rng_);
  }
  if (stall_left_ > 0) {
    --stall_left_;
    in.m_axis_tready = false;
  } else {
    in.m_axis_tready = chance(timing.out_ready_prob);
  }
  if (in.m_axis_tready && o.m_axis_tvalid)
    received.push_back(OutWord{o.m_axis_tdata, o.m_axis_tlast, o.m_axis_tuser, cycle_});

  target_.step(in);

  if (aw_hs) aw_done_ = true;
  if (w_hs) w_done_ = true;
  if (ar_hs) ar_done_ = true;
  if (b_hs && aw_done_ && w_done_) {
    axil_results.push_back(AxilResult{false, cur_.addr, 0, o.s_axil_bresp, cycle_});
    cur_active_ = false;
  }
  if (r_hs) {
    axil_results.push_back(AxilResult{true, cur_.addr, o.s_axil_rdata, o.s_axil_rresp, cycle_});
    cur_active_ = false;
  }
  ++cycle_;
}

void TopDriver::run(std::uint64_t cycles) {
  for (std::uint64_t i = 0; i < cycles; ++i) tick();
}

bool TopDriver::run_until(const std::function<bool()>& pred, std::uint64_t max_cycles) {
  for (std::uint64_t i = 0; i < max_cycles; ++i) {
    if (pred()) return true;
    tick();
  }
  return pred();
}

void TopDriver::post_write(std::uint32_t addr, std::uint32_t data, std::uint32_t strb) {
  axil_queue_.push_back(AxilOp{false, addr, data, strb});
}

void TopDriver::post_read(std::uint32_t addr) { axil_queue_.push_back(AxilOp{true, addr, 0, 0}); }

std::uint32_t TopDriver::write(std::uint32_t addr, std::uint32_t data, std::uint32_t strb) {
  const std::size_t n = axil_results.size();
  post_write(addr, data, strb);
  constexpr std::uint64_t kAxilTimeout = 1000000;
  std::uint64_t guard = 0;
  while (!(axil_idle() && axil_results.size() > n)) {
    tick();
    if (++guard > kAxilTimeout) throw std::runtime_error("AXI-Lite write timed out");
  }
  const std::uint32_t resp = axil_results.back().resp;
  axil_results.clear();
  return resp;
}

std::uint32_t TopDriver::read(std::uint32_t addr, std::uint32_t* resp) {
  const std::size_t n = axil_results.size();
  post_read(addr);
  constexpr std::uint64_t kAxilTimeout = 1000000;
  std::uint64_t guard = 0;
  while (!(axil_idle() && axil_results.size() > n)) {
    tick();
    if (++guard > kAxilTimeout) throw std::runtime_error("AXI-Lite read timed out");
  }
  const AxilResult r = axil_results.back();
  axil_results.clear();
  if (resp) *resp = r.resp;
  return r.data;
}

void TopDriver::queue_beats(const std::vector<StreamBeat>& beats) {
  beats_.insert(beats_.end(), beats.begin(), beats.end());
}

std::vector<std::uint32_t> run_record_frame(TopDriver& d, const std::uint8_t* pixels, int width,
                                            int height) {
  const std::size_t start = d.received.size();
  d.queue_beats(frame_beats(pixels, width, height));
  // Words are only appended while it runs: each is looked at once (the predicate runs every
  // clock of the drain).
  std::size_t seen = start;
  auto done = [&] {
    if (d.beats_pending() != 0) return false;
    for (; seen < d.received.size(); ++seen)
      if (d.received[seen].last) return true;
    return false;
  };
  const std::uint64_t limit = kRecordTimeoutBase + 64ull * static_cast<std::uint64_t>(width) *
                                                       static_cast<std::uint64_t>(height);
  if (!d.run_until(done, limit))
    throw std::runtime_error("no record within " + std::to_string(limit) + " clocks");
  std::vector<std::uint32_t> words;
  std::size_t i = start;
  for (; i < d.received.size(); ++i) {
    words.push_back(d.received[i].data);
    if (d.received[i].last) break;
  }
  // keep any later words (none in records mode with a frame at a time)
  d.received.erase(d.received.begin() + static_cast<std::ptrdiff_t>(start),
                   d.received.begin() + static_cast<std::ptrdiff_t>(i + 1));
  return words;
}

}  // namespace blinkspot::model
