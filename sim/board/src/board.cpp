// board.cpp: configuration checks, one run of the virtual board (elaborate, simulate, collect)
// and its isolation in a child process (board.hpp). SystemC keeps one simulation context per
// process and cannot start a second one after the first has ended, so run_board() forks; the
// child runs the board and sends the BoardResult back through a pipe in a plain binary form.
#include "blinkspot/board/board.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "blinkspot/board/board_top.hpp"
#include "blinkspot/board/frame_timing.hpp"
#include "blinkspot/fast_path.hpp"
#include "blinkspot/params.hpp"

namespace blinkspot::board {
namespace {

constexpr int kBytesPerWord = 4;
constexpr int kMaxFifoDepth = 1 << 24;  // words: 64 MiB of board memory
constexpr double kMaxStallMs = 1e4;

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

// --- Result serialization (child -> parent) ---------------------------------------------
class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    buf.insert(buf.end(), p, p + sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    pod(static_cast<std::uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    buf.insert(buf.end(), p, p + v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    buf.insert(buf.end(), s.begin(), s.end());
  }
  std::vector<std::uint8_t> buf;
};

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& b) : buf_(b) {}
  template <class T>
  void pod(T& v) {
    need(sizeof v);
    std::memcpy(&v, buf_.data() + pos_, sizeof v);
    pos_ += sizeof v;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    need(n * sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), buf_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    need(n);
    s.assign(reinterpret_cast<const char*>(buf_.data() + pos_), n);
    pos_ += n;
  }

 private:
  void need(std::uint64_t n) {
    if (pos_ + n > buf_.size()) throw std::runtime_error("board: truncated result from the child");
  }
  const std::vector<std::uint8_t>& buf_;
  std::size_t pos_ = 0;
};

template <class IO, class R>
void fields(IO& io, R& r) {
  io.pod(r.clock_period_ps);
  io.pod(r.clocks_per_frame);
  io.pod(r.frame_blanking);
  io.pod(r.clocks_simulated);
  io.pod(r.wall_seconds);
  io.pod(r.width);
  io.pod(r.height);
  io.vec(r.frames);
  io.pod(r.counters);
  io.pod(r.fifo_high_water);
  io.pod(r.fifo_trace_hash);
  io.pod(r.fifo_trace_changes);
  io.vec(r.fifo_trace);
  io.pod(r.tready_low_clocks);
  io.pod(r.dma_bursts);
  io.pod(r.dma_bytes);
  io.pod(r.words_hash);
  io.pod(r.words_received);
  io.vec(r.words);
  io.pod(r.host_records);
  io.pod(r.host_gap_frames);
  io.pod(r.host_truncated);
  io.pod(r.host_dropped_regions);
  io.pod(r.host_parse_errors);
  io.pod(r.host_points);
  io.pod(r.counters_consistent);
  io.pod(r.every_loss_noticed);
  io.str(r.error);
}

bool write_all(int fd, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

// The end-of-run judgement: what the registers say against what the host saw, and whether
// the host flagged every frame that did not arrive exactly.
void conclude(BoardResult& r) {
  const Counters& c = r.counters;
  r.counters_consistent = c.frame_count == r.frames.size() && c.record_count == r.host_records &&
                          c.dropped_records == r.host_gap_frames &&
                          c.dropped_regions == r.host_dropped_regions;
  bool all = r.counters_consistent && r.host_parse_errors == 0;
  for (const FrameMeasure& m : r.frames) {
    if (m.fate == FrameFate::kWrong) all = false;
    if ((m.fate == FrameFate::kLost || m.fate == FrameFate::kTruncated) && !m.host_noticed)
      all = false;
  }
  r.every_loss_noticed = all;
}

}  // namespace

const char* dut_name(DutKind k) { return k == DutKind::kRtl ? "rtl" : "model"; }

const char* fate_name(FrameFate f) {
  switch (f) {
    case FrameFate::kExact:
      return "exact";
    case FrameFate::kTruncated:
      return "truncated";
    case FrameFate::kLost:
      return "lost";
    case FrameFate::kWrong:
      return "wrong";
  }
  return "?";
}

std::uint64_t BoardResult::frames_with(FrameFate f) const {
  std::uint64_t n = 0;
  for (const FrameMeasure& m : frames) n += m.fate == f;
  return n;
}
std::uint64_t BoardResult::frames_exact() const { return frames_with(FrameFate::kExact); }
bool BoardResult::zero_loss() const {
  return error.empty() && frames_exact() == frames.size() && counters.dropped_records == 0 &&
         counters.dropped_regions == 0;
}

void validate(const BoardConfig& c) {
  validate_settings(c);
  require(c.exposure_us * c.fps <= 1e6, "the exposure must be between 0 and one frame period");
}

std::string frame_rate_problem(const BoardConfig& c, int width, int height) {
  try {
    frame_timing(width, height, c.fps, c.pixel_clock_hz, c.line_blanking);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void validate_settings(const BoardConfig& c) {
  require(c.pixel_clock_hz > 0 && std::isfinite(c.pixel_clock_hz), "the pixel clock must be > 0");
  require(c.fps > 0 && std::isfinite(c.fps), "the frame rate must be > 0");
  require(c.line_blanking >= 0, "line blanking must be >= 0 clocks");
  require(c.exposure_us >= 0, "the exposure must be >= 0");
  require(c.readout_delay_us >= 0, "the readout delay must be >= 0");
  require(c.frames >= 0, "the frame count must be >= 0");
  require(c.theta_b >= 0 && c.theta_b <= 255, "theta_b must be in 0..255");
  require(c.theta_l >= 1 && c.theta_l <= kMaxThetaL, "theta_l must be in 1..16");
  require(c.fifo_depth >= 1 && c.fifo_depth <= kMaxFifoDepth,
          "the FIFO depth must be 1.." + std::to_string(kMaxFifoDepth) + " words");
  require(c.dma_mbps > 0 && std::isfinite(c.dma_mbps), "the DMA bandwidth must be > 0 MB/s");
  require(c.dma_burst_bytes >= kBytesPerWord && c.dma_burst_bytes % kBytesPerWord == 0,
          "the DMA burst must be a positive multiple of 4 bytes");
  require(static_cast<std::uint32_t>(c.dma_burst_bytes) <= defaults::kHostRingBytes,
          "the DMA burst is larger than the host ring");
  require(c.dma_latency_us >= 0 && std::isfinite(c.dma_latency_us), "the DMA latency must be >= 0");
  require(c.host_ns_per_region >= 0 && c.host_ns_per_frame >= 0, "host compute times must be >= 0");
  require(c.drain_timeout_ms > 0, "the drain timeout must be > 0");
  if (c.stall.kind == StallSpec::Kind::kPeriodic) {
    require(c.stall.stall_us > 0 && c.stall.every_ms > 0, "stall length and period must be > 0");
    require(c.stall.every_ms <= kMaxStallMs, "the stall period is longer than 10 s");
    require(c.stall.stall_us < c.stall.every_ms * 1e3,
            "the stall must be shorter than its period (--stall-us < 1000 * --stall-every-ms)");
  }
  if (c.stall.kind == StallSpec::Kind::kTrace)
    require(!c.stall.windows.empty(), "the stall trace holds no window");
}

std::string frame_size_problem(int width, int height) {
  if (width > kDefaultMaxWidth || height > kDefaultMaxHeight || width < kMinWidth ||
      height < kMinHeight || width % kPixelsPerBeat != 0 || height % kCellSize != 0)
    return "frame size " + std::to_string(width) + "x" + std::to_string(height) +
           " is not taken by the board's pipeline build (multiples of 4, " +
           std::to_string(kMinWidth) + "x" + std::to_string(kMinHeight) + " .. " +
           std::to_string(kDefaultMaxWidth) + "x" + std::to_string(kDefaultMaxHeight) + ")";
  return "";
}

BoardResult run_board_here(const BoardConfig& cfg, const FrameSet& set, const HostSetup& host) {
  validate(cfg);
  if (set.frames.empty()) throw std::invalid_argument("no input frames");
  const host::Frame& f0 = set.frames.front();
  for (const host::Frame& f : set.frames)
    if (f.width != f0.width || f.height != f0.height)
      throw std::invalid_argument(f.origin + ": all frames must have the size of the first");
  const std::string size_problem = frame_size_problem(f0.width, f0.height);
  if (!size_problem.empty()) throw std::invalid_argument(f0.origin + ": " + size_problem);
  FrameTiming timing =
      frame_timing(f0.width, f0.height, cfg.fps, cfg.pixel_clock_hz, cfg.line_blanking);
  // SystemC's time resolution (the Verilated model's precision): the clock period is rounded
  // to whole picoseconds.
  timing.clock_period_ps = static_cast<double>(std::llround(timing.clock_period_ps));
  const int frame_count = cfg.frames > 0 ? cfg.frames : static_cast<int>(set.frames.size());

  // The fast path's records: what every frame's record must be when nothing is lost.
  std::vector<Record> expected;
  expected.reserve(set.frames.size());
  for (const host::Frame& f : set.frames)
    expected.push_back(fast::extract_frame(f.pixels.data(), f.width, f.height, f.width, cfg.theta_b,
                                           cfg.theta_l, 0));

  BoardResult result;
  result.clock_period_ps = timing.clock_period_ps;
  result.clocks_per_frame = timing.clocks_per_frame;
  result.frame_blanking = timing.frame_blanking;
  result.width = f0.width;
  result.height = f0.height;
  result.fifo_trace_hash = kFnvOffset;
  result.words_hash = kFnvOffset;
  Probe probe;
  probe.result = &result;
  probe.progress = cfg.progress;
  probe.frames.resize(static_cast<std::size_t>(frame_count));
  for (std::size_t k = 0; k < probe.frames.size(); ++k) {
    probe.frames[k].index = static_cast<std::uint32_t>(k);
    probe.frames[k].regions_expected =
        static_cast<std::uint32_t>(expected[k % expected.size()].regions.size());
  }

  ::setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
  sc_core::sc_set_time_resolution(1, sc_core::SC_PS);
  // The kernel's informational messages ("simulation stopped by user") are not ours to print.
  sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  const auto wall0 = std::chrono::steady_clock::now();
  {
    board_top top("board", cfg, timing, set.frames, frame_count, expected, host, probe);
    try {
      sc_core::sc_start();
    } catch (const std::exception& e) {
      if (result.error.empty()) result.error = std::string("simulation: ") + e.what();
    }
    result.clocks_simulated = static_cast<std::uint64_t>(
        static_cast<double>(sc_core::sc_time_stamp().value()) / timing.clock_period_ps);
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result.frames = probe.frames;
  conclude(result);
  return result;
}

BoardResult run_board(const BoardConfig& cfg, const FrameSet& set, const HostSetup& host) {
  // Bad settings are the caller's error, reported here rather than from the child.
  validate(cfg);
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(fds[0]);
    BoardResult r;
    try {
      r = run_board_here(cfg, set, host);
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    Writer w;
    fields(w, r);
    const bool ok = write_all(fds[1], w.buf.data(), w.buf.size());
    ::close(fds[1]);
    std::fflush(nullptr);
    ::_exit(ok ? 0 : 1);
  }
  ::close(fds[1]);
  std::vector<std::uint8_t> buf;
  std::uint8_t chunk[1 << 16];
  while (true) {
    const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    buf.insert(buf.end(), chunk, chunk + n);
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(
        "board: the simulation process died" +
        (WIFSIGNALED(status) ? std::string(" (signal ") + std::to_string(WTERMSIG(status)) + ")"
                             : std::string()));
  BoardResult r;
  Reader rd(buf);
  fields(rd, r);
  if (host.reconstruct) {
    r.host_results = host.have_calibration ? BoardResult::HostResults::kPoints
                                           : BoardResult::HostResults::kIdentifiedSpots;
    r.host_k_f = host.config.tracking.k_f;
  }
  return r;
}

}  // namespace blinkspot::board
