// host_consumer.cpp: the host application on the board (host_consumer.hpp).
#include "blinkspot/board/host_consumer.hpp"

#include <algorithm>
#include <cmath>

#include "blinkspot/host/calibration.hpp"

namespace blinkspot::board {
namespace {

constexpr double kPsPerNs = 1e3;

std::int64_t now_ps() { return static_cast<std::int64_t>(sc_core::sc_time_stamp().value()); }

// Every entry of `got` appears in `want`, in the same order.
bool is_subsequence(const std::vector<Region>& got, const std::vector<Region>& want) {
  std::size_t j = 0;
  for (const Region& g : got) {
    while (j < want.size() && want[j] != g) ++j;
    if (j == want.size()) return false;
    ++j;
  }
  return true;
}

}  // namespace

host_consumer::host_consumer(sc_core::sc_module_name name, host_memory& mem,
                             const StallModel& stalls, std::int64_t t0_ps, double ns_per_frame,
                             double ns_per_region, const std::vector<Record>& expected,
                             const HostSetup& setup, bool keep_words, Probe& probe)
    : sc_module(name),
      mem_(mem),
      stalls_(stalls),
      t0_ps_(t0_ps),
      ns_per_frame_(ns_per_frame),
      ns_per_region_(ns_per_region),
      expected_(expected),
      keep_words_(keep_words),
      probe_(probe),
      count_points_(setup.have_calibration) {
  if (setup.reconstruct) {
    if (setup.have_calibration)
      rec_ = std::make_unique<host::Reconstructor>(setup.config,
                                                   host::read_calibration(setup.calibration_path));
    else
      rec_ = std::make_unique<host::Reconstructor>(setup.config);
  }
  SC_HAS_PROCESS(host_consumer);
  SC_THREAD(run);
}

host_consumer::~host_consumer() = default;

bool host_consumer::idle() const { return !mem_.has_visible() && busy_until_ <= now_ps(); }

void host_consumer::run() {
  BoardResult& res = *probe_.result;
  Record r;
  while (true) {
    if (!mem_.has_visible()) wait(mem_.visible_event());
    // A stalled host reads nothing.
    const std::int64_t now = now_ps();
    const std::int64_t run_at = stalls_.run_time(now - t0_ps_) + t0_ps_;
    if (run_at > now) wait(sc_core::sc_time(static_cast<double>(run_at - now), sc_core::SC_PS));
    mem_.take(chunks_);
    while (!chunks_.empty()) {
      MemoryChunk c = std::move(chunks_.front());
      chunks_.pop_front();
      // Record words for the fingerprint (DMA bursts are whole words, but stay general).
      for (std::uint8_t b : c.bytes) {
        pending_word_ |= static_cast<std::uint32_t>(b) << (8 * pending_bytes_);
        if (++pending_bytes_ == sizeof(std::uint32_t)) {
          fnv_mix(res.words_hash, pending_word_);
          ++res.words_received;
          if (keep_words_) res.words.push_back(pending_word_);
          pending_word_ = 0;
          pending_bytes_ = 0;
        }
      }
      parser_.feed(c.bytes.data(), c.bytes.size());
      while (parser_.pop(r)) on_record(r, c.arrival_ps);
    }
    const std::int64_t t = now_ps();
    if (busy_until_ > t)
      wait(sc_core::sc_time(static_cast<double>(busy_until_ - t), sc_core::SC_PS));
  }
}

void host_consumer::judge(FrameMeasure& m, const Record& r) const {
  const Record& want = expected_[m.index % expected_.size()];
  const bool header_ok = r.width == want.width && r.height == want.height &&
                         r.theta_b == want.theta_b && r.theta_l == want.theta_l;
  if (header_ok && r.flags == 0 && r.dropped_regions == 0 && r.regions == want.regions) {
    m.fate = FrameFate::kExact;
  } else if (header_ok && r.flags != 0 && is_subsequence(r.regions, want.regions) &&
             r.regions.size() + r.dropped_regions >= want.regions.size()) {
    m.fate = FrameFate::kTruncated;
  } else {
    m.fate = FrameFate::kWrong;
  }
}

void host_consumer::on_record(const Record& r, std::int64_t arrival_ps) {
  BoardResult& res = *probe_.result;
  ++records_;
  ++res.host_records;
  if (r.frame_index >= probe_.frames.size()) {
    if (res.error.empty())
      res.error = "a record with frame_index " + std::to_string(r.frame_index) +
                  " arrived, beyond the frames the camera sent";
    return;
  }
  // Losses the host can see from the stream itself.
  const std::uint32_t expect = have_next_ ? next_index_ : 0;
  if (r.frame_index > expect) {
    res.host_gap_frames += r.frame_index - expect;
    for (std::uint32_t k = expect; k < r.frame_index; ++k) probe_.frames[k].host_noticed = true;
  }
  have_next_ = true;
  next_index_ = r.frame_index + 1;
  if (r.flags != 0) ++res.host_truncated;
  res.host_dropped_regions += r.dropped_regions;

  FrameMeasure& m = probe_.frames[r.frame_index];
  m.arrival_ps = arrival_ps;
  m.regions_received = static_cast<std::uint32_t>(r.regions.size());
  m.flags = r.flags;
  m.dropped_regions = r.dropped_regions;
  m.host_noticed = r.flags != 0 || r.dropped_regions != 0;
  judge(m, r);
  if (m.fate == FrameFate::kExact) m.host_noticed = true;

  // The host library's work on this record, and its modelled time.
  const double work_ns = ns_per_frame_ + ns_per_region_ * static_cast<double>(r.regions.size());
  const std::int64_t start = std::max(busy_until_, now_ps()) - t0_ps_;
  busy_until_ = stalls_.finish_time(start, std::llround(work_ns * kPsPerNs)) + t0_ps_;
  if (rec_) {
    results_.clear();
    rec_->push(r, results_);
    note_points(busy_until_);
  } else {
    m.points = static_cast<std::uint32_t>(r.regions.size());
    m.points_ps = busy_until_;
    res.host_points += m.points;
  }
}

// The reconstructor's finished frames (results_): their points and the time they are ready.
void host_consumer::note_points(std::int64_t ready_ps) {
  BoardResult& res = *probe_.result;
  for (const host::FrameResult& fr : results_) {
    if (fr.frame_index >= probe_.frames.size()) continue;
    FrameMeasure& done = probe_.frames[fr.frame_index];
    std::uint32_t pts = 0;
    for (const host::SpotResult& s : fr.spots) pts += count_points_ ? s.has_point : s.identified();
    done.points = pts;
    done.points_ps = ready_ps;
    res.host_points += pts;
  }
}

void host_consumer::finish(const Counters& c) {
  BoardResult& res = *probe_.result;
  parser_.finish();
  res.host_parse_errors = parser_.stats().errors;
  // Frames after the last record: the frame counter says they started.
  const std::uint32_t expect = have_next_ ? next_index_ : 0;
  if (c.frame_count > expect) {
    res.host_gap_frames += c.frame_count - expect;
    for (std::uint32_t k = expect; k < c.frame_count && k < probe_.frames.size(); ++k)
      probe_.frames[k].host_noticed = true;
  }
  if (rec_) {
    results_.clear();
    rec_->flush(results_);
    note_points(now_ps());
  }
}

}  // namespace blinkspot::board
