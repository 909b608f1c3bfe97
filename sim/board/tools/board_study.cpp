// board_study: the FIFO sizing study of docs/results/board.md (run by scripts/board_study.sh).
// For each frame rate, spot count and host stall length it finds the smallest board FIFO
// depth (32-bit words) with zero loss for the chosen DUT: one run with a FIFO too large to
// fill gives the high-water mark H (an upper bound); a binary search below H, assuming that a
// deeper FIFO never loses more, finds the minimum. Each run streams the fewest frames that
// cover the stall: one steady frame, the frames the stall overlaps, two frames of recovery.
// The stall starts with frame 1's first beat (every word of frame 1 is produced while the
// host sleeps). Then the latency distribution at the default settings on a rendered scene.
// Writes a Markdown fragment, a JSON file and PNG plots into OUTDIR.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "blinkspot/board/board.hpp"
#include "blinkspot/board/defaults.hpp"
#include "blinkspot/board/frame_input.hpp"
#include "blinkspot/board/report.hpp"
#include "blinkspot/host/args.hpp"
#include "blinkspot/host/output_file.hpp"
#include "blinkspot/scene/evaluate.hpp"

namespace {

using namespace blinkspot;
using board::BoardConfig;
using board::BoardResult;

constexpr int kRecoveryFrames = 2;
constexpr int kUnboundedFifo = 1 << 20;  // words: more than any stall here can fill
// The pipeline's own buffering below the board FIFO: its output FIFO (1024 words) and item FIFO
// (256 items of up to 5 words); the minimum lies at most this far below the high-water mark.
constexpr int kCoreBufferingWords = 1024 + 256 * 5 + 64;
constexpr double kOneStallPeriodMs = 1000.0;  // longer than any run: a single stall
constexpr double kUsPerSecond = 1e6;
// The latency run's second host: an OS that does not service the DMA for 100 us every 4.3 ms
// (no multiple of a frame period: the stalls fall on every phase of the frame).
constexpr double kJitterStallUs = 100.0;
constexpr double kJitterEveryMs = 4.3;

struct Point {
  double fps = 0;
  int spots_axis = 0;
  double stall_us = 0;
  int frames = 0;
  // Results.
  std::uint32_t high_water = 0;  // with the unbounded FIFO
  int min_depth = 0;
  int runs = 0;
  double seconds = 0;
  // At min_depth - 1 (if >= 1): how the loss showed.
  std::uint64_t below_truncated = 0, below_lost = 0;
  bool below_noticed = true;
  bool ok = true;
  std::string error;
};

// The board of every run: the study's camera head and DUT, the defaults otherwise.
struct Camera {
  board::DutKind dut = board::DutKind::kRtl;
  double pixel_clock_hz = board::defaults::kPixelClockHz;
  int line_blanking = board::defaults::kLineBlankingClocks;

  BoardConfig board() const {
    BoardConfig c;
    c.dut = dut;
    c.pixel_clock_hz = pixel_clock_hz;
    c.line_blanking = line_blanking;
    return c;
  }
};

BoardConfig point_config(const Point& p, const Camera& camera, int depth) {
  BoardConfig c = camera.board();
  c.fps = p.fps;
  c.frames = p.frames;
  c.fifo_depth = depth;
  if (p.stall_us > 0) {
    c.stall.kind = board::StallSpec::Kind::kPeriodic;
    c.stall.stall_us = p.stall_us;
    c.stall.every_ms = kOneStallPeriodMs;
    c.stall.phase_us = kUsPerSecond / p.fps;  // frame 1's first beat
  }
  return c;
}

void solve(Point& p, const Camera& camera) {
  board::HostSetup host;
  board::FrameSet set;
  set.frames.push_back(board::grid_frame(p.spots_axis, p.spots_axis, board::defaults::kGridWidth,
                                         board::defaults::kGridHeight));
  const double period_us = kUsPerSecond / p.fps;
  p.frames = 1 + static_cast<int>(std::ceil(p.stall_us / period_us)) + kRecoveryFrames;
  auto run = [&](int depth) {
    ++p.runs;
    BoardResult r = board::run_board(point_config(p, camera, depth), set, host);
    p.seconds += r.wall_seconds;
    if (!r.error.empty()) throw std::runtime_error(r.error);
    return r;
  };
  const BoardResult top = run(kUnboundedFifo);
  if (!top.zero_loss()) throw std::runtime_error("loss even with an unbounded FIFO");
  p.high_water = top.fifo_high_water;
  int lo = 0, hi = static_cast<int>(std::max<std::uint32_t>(1, top.fifo_high_water));
  // Invariant: hi has zero loss; lo loses (or is 0).
  const int guess = hi - kCoreBufferingWords;
  if (guess > 0) {
    if (run(guess).zero_loss())
      hi = guess;
    else
      lo = guess;
  }
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    if (run(mid).zero_loss())
      hi = mid;
    else
      lo = mid;
  }
  p.min_depth = hi;
  if (hi > 1) {
    const BoardResult below = run(hi - 1);
    p.below_truncated = below.frames_with(board::FrameFate::kTruncated);
    p.below_lost = below.frames_with(board::FrameFate::kLost);
    p.below_noticed = below.every_loss_noticed;
  }
}

std::string fmt(double v, int d) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", d, v);
  return b;
}

// The study's settings (board_study --help).
struct StudyOptions {
  std::string out;
  Camera camera;
  int jobs = 2;
  int latency_frames = 200;
  std::string scene = "cuboid";
  bool quick = false;
  // Frame rates of the sizing table; the latency run takes the last (the board's default
  // frame rate, 2000 fps, unless the list says otherwise).
  std::vector<double> fps = {500, board::defaults::kFps};
};

constexpr int kMaxJobs = 64;
constexpr int kMaxLatencyFrames = 100000;
constexpr double kMaxMhz = 2000.0;
constexpr int kMaxLineBlanking = 1 << 20;
constexpr double kMaxFps = 1e6;

// "500,2000" -> {500, 2000}; each in (0, kMaxFps].
std::vector<double> parse_fps_list(const std::string& value) {
  std::vector<double> list;
  std::stringstream in(value);
  std::string item;
  while (std::getline(in, item, ','))
    list.push_back(host::parse_number("--fps", item, std::numeric_limits<double>::min(), kMaxFps));
  if (list.empty()) throw host::UsageError("--fps needs at least one frame rate");
  return list;
}

// Throws host::UsageError on a bad argument; returns false for --help.
bool parse_options(int argc, char** argv, StudyOptions& o) {
  host::Args args("board_study OUTDIR [options]",
                  "The board FIFO sizing study and latency distribution of docs/results/board.md.");
  args.option("dut", "rtl|model", "the pipeline in the board (default rtl)");
  args.option("jobs", "N", "simulations at a time (default 2)");
  args.option("scene", "NAME", "scene of the latency run (default cuboid)");
  args.option("latency-frames", "N", "frames of the latency run (default 200)");
  args.option("pixel-clock-mhz", "F", "pipeline clock of every run (default 151.2)");
  args.option("line-blanking", "N", "clocks of blanking after each line (default 16)");
  args.option("fps", "LIST", "frame rates of the sizing table, comma-separated (default 500,2000)");
  args.flag("quick", "16 x 16 spots and stalls of 0 and 250 us only");
  // OUTDIR comes first (the tool's usage since it was written); the rest are options.
  std::vector<std::string> rest(argv + 1, argv + argc);
  if (!rest.empty() && !host::is_option(rest.front())) {
    o.out = rest.front();
    rest.erase(rest.begin());
  }
  args.parse(rest);
  if (args.help_requested()) {
    std::fputs(args.help().c_str(), stdout);
    return false;
  }
  if (o.out.empty()) throw host::UsageError("OUTDIR is missing");
  if (auto v = args.get("dut")) {
    if (*v != "rtl" && *v != "model") throw host::UsageError("--dut must be rtl or model");
    o.camera.dut = *v == "model" ? board::DutKind::kModel : board::DutKind::kRtl;
  }
  if (auto v = args.get("jobs")) o.jobs = host::parse_int("--jobs", *v, 1, kMaxJobs);
  if (auto v = args.get("scene")) o.scene = *v;
  if (auto v = args.get("latency-frames"))
    o.latency_frames = host::parse_int("--latency-frames", *v, 1, kMaxLatencyFrames);
  if (auto v = args.get("pixel-clock-mhz"))
    o.camera.pixel_clock_hz =
        host::parse_number("--pixel-clock-mhz", *v, std::numeric_limits<double>::min(), kMaxMhz) *
        1e6;
  if (auto v = args.get("line-blanking"))
    o.camera.line_blanking = host::parse_int("--line-blanking", *v, 0, kMaxLineBlanking);
  if (auto v = args.get("fps")) o.fps = parse_fps_list(*v);
  o.quick = args.has("quick");
  // Every frame rate must fit the clock before hours of simulation start, not fail in them.
  for (double f : o.fps) {
    BoardConfig c = o.camera.board();
    c.fps = f;
    const std::string problem =
        board::frame_rate_problem(c, board::defaults::kGridWidth, board::defaults::kGridHeight);
    if (!problem.empty()) throw host::UsageError(problem);
  }
  return true;
}

// Shortest exact-enough form of a clock in MHz: 151.2, 128.
std::string fmt_g(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  StudyOptions o;
  try {
    if (!parse_options(argc, argv, o)) return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "board_study: %s (see --help)\n", e.what());
    return 2;
  }
  const std::string& out = o.out;
  // The output folder is made and tried before the simulations, not found missing after them.
  try {
    std::filesystem::create_directories(out);
    host::write_file(out + "/camera.txt", "");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "board_study: OUTDIR %s: %s\n", out.c_str(), e.what());
    return 1;
  }
  const Camera& camera = o.camera;
  const board::DutKind dut = camera.dut;
  const int jobs = o.jobs, latency_frames = o.latency_frames;
  const std::string& scene = o.scene;
  const bool quick = o.quick;
  const std::vector<double>& fps = o.fps;
  const std::vector<int> axes = quick ? std::vector<int>{16} : std::vector<int>{16, 32, 64};
  const std::vector<double> stalls =
      quick ? std::vector<double>{0, 250} : std::vector<double>{0, 100, 250, 500, 750, 1000};
  std::vector<Point> points;
  for (double f : fps)
    for (int a : axes)
      for (double s : stalls) {
        Point p;
        p.fps = f;
        p.spots_axis = a;
        p.stall_us = s;
        points.push_back(p);
      }

  // Longest first so that two workers finish together.
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    const double cx =
        (points[x].stall_us + 3 * kUsPerSecond / points[x].fps) * points[x].spots_axis;
    const double cy =
        (points[y].stall_us + 3 * kUsPerSecond / points[y].fps) * points[y].spots_axis;
    return cx > cy;
  });
  std::atomic<std::size_t> next{0};
  std::mutex io;
  auto worker = [&]() {
    while (true) {
      const std::size_t k = next++;
      if (k >= order.size()) return;
      Point& p = points[order[k]];
      try {
        solve(p, camera);
      } catch (const std::exception& e) {
        p.ok = false;
        p.error = e.what();
      }
      std::lock_guard<std::mutex> lock(io);
      std::fprintf(stderr,
                   "board_study: %4.0f fps %4d spots stall %6.0f us: min depth %d words "
                   "(high-water %u, %d runs, %.1f s)%s%s\n",
                   p.fps, p.spots_axis * p.spots_axis, p.stall_us, p.min_depth, p.high_water,
                   p.runs, p.seconds, p.ok ? "" : " ERROR ", p.error.c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  // Markdown table: one row per (fps, spots), one column per stall.
  std::ostringstream md;
  md << "| fps | spots | words/frame |";
  for (double s : stalls) md << " stall " << fmt(s, 0) << " µs |";
  md << "\n| --- | --- | --- |";
  for (std::size_t i = 0; i < stalls.size(); ++i) md << " --- |";
  md << "\n";
  for (double f : fps)
    for (int a : axes) {
      md << "| " << fmt(f, 0) << " | " << a * a << " | " << 8 + 5 * a * a << " |";
      for (double s : stalls)
        for (const Point& p : points)
          if (p.fps == f && p.spots_axis == a && p.stall_us == s)
            md << " " << (p.ok ? std::to_string(p.min_depth) : std::string("error")) << " |";
      md << "\n";
    }
  std::ostringstream detail;
  detail << "| fps | spots | stall µs | frames | high-water (unbounded FIFO) | min depth | "
            "at min − 1: truncated / lost records | host noticed | runs | simulated s |\n"
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  bool all_ok = true;
  for (const Point& p : points) {
    all_ok &= p.ok;
    detail << "| " << fmt(p.fps, 0) << " | " << p.spots_axis * p.spots_axis << " | "
           << fmt(p.stall_us, 0) << " | " << p.frames << " | " << p.high_water << " | "
           << p.min_depth << " | "
           << (p.min_depth > 1
                   ? std::to_string(p.below_truncated) + " / " + std::to_string(p.below_lost)
                   : std::string("—"))
           << " | " << (p.min_depth > 1 ? (p.below_noticed ? "yes" : "NO") : "—") << " | " << p.runs
           << " | " << fmt(p.seconds, 1) << " |\n";
  }
  host::write_file(out + "/sizing_table.md", md.str());
  host::write_file(out + "/sizing_detail.md", detail.str());

  // Plot: minimum depth against stall length.
  std::vector<scene::PlotSeries> series;
  const cv::Scalar colours[] = {{200, 80, 0}, {0, 140, 0}, {0, 0, 200}};
  for (double f : fps)
    for (std::size_t ai = 0; ai < axes.size(); ++ai) {
      scene::PlotSeries s;
      // Short enough for the plot's legend column: "<spots> @ <fps> fps".
      s.name = std::to_string(axes[ai] * axes[ai]) + " @ " + fmt(f, 0) + " fps";
      s.colour = colours[ai % 3];
      s.dashed = f == fps.front();
      for (double st : stalls)
        for (const Point& p : points)
          if (p.fps == f && p.spots_axis == axes[ai] && p.stall_us == st && p.ok)
            s.points.push_back({st, static_cast<double>(p.min_depth)});
      series.push_back(s);
    }
  scene::write_plot(
      out + "/board_fifo_depth.png",
      std::string("Minimum board FIFO depth for zero loss (") + board::dut_name(dut) + " DUT)",
      "host stall (us); legend: spots per frame @ frame rate", "board FIFO depth (32-bit words)",
      series);

  // Latency at the default settings on a rendered scene.
  board::InputSpec in;
  in.input = scene;
  in.frames = latency_frames;
  board::HostSetup host;
  const board::FrameSet set = board::load_frames(in, host);
  // The default board, then the same with an OS that stalls the host now and then.
  BoardConfig c = camera.board();
  c.fps = fps.back();
  BoardConfig cj = c;
  cj.stall.kind = board::StallSpec::Kind::kPeriodic;
  cj.stall.stall_us = kJitterStallUs;
  cj.stall.every_ms = kJitterEveryMs;
  const BoardResult r = board::run_board(c, set, host);
  const BoardResult rj = board::run_board(cj, set, host);
  host::write_file(out + "/latency_summary.txt", board::summary_text(c, r, set.description) + "\n" +
                                                     board::summary_text(cj, rj, set.description));
  board::write_frames_csv(out + "/latency_frames.csv", r);
  board::write_frames_csv(out + "/latency_frames_stall.csv", rj);
  board::write_json(out + "/latency.json", c, r, set.description);
  board::write_json(out + "/latency_stall.json", cj, rj, set.description);
  std::ostringstream lat;
  lat << "| host | latency from end of exposure to | frames | min | median | p90 | p99 | max |\n"
         "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto* run : {&r, &rj})
    for (bool points : {false, true}) {
      const board::LatencyStats s = board::latency_stats(*run, points);
      lat << "| " << (run == &r ? c.stall.describe() : cj.stall.describe()) << " | "
          << (points ? "3D points ready" : "record in host memory") << " | " << s.count << " | "
          << fmt(s.min_us, 1) << " µs | " << fmt(s.median_us, 1) << " µs | " << fmt(s.p90_us, 1)
          << " µs | " << fmt(s.p99_us, 1) << " µs | " << fmt(s.max_us, 1) << " µs |\n";
    }
  host::write_file(out + "/latency_table.md", lat.str());
  // Latency per frame beside the thesis's one frame of output delay.
  std::vector<scene::PlotSeries> ls(5);
  ls[0].name = "record, steady";
  ls[0].colour = {200, 80, 0};
  ls[1].name = "points, steady";
  ls[1].colour = {0, 0, 200};
  ls[2].name = "record, stalls";
  ls[2].colour = {200, 80, 0};
  ls[2].dashed = true;
  ls[3].name = "points, stalls";
  ls[3].colour = {0, 0, 200};
  ls[3].dashed = true;
  ls[4].name = "thesis: 1 frame";
  ls[4].colour = {0, 0, 0};
  for (auto& x : ls) x.markers = false;
  for (int k = 0; k < 2; ++k) {
    const BoardResult& run = k == 0 ? r : rj;
    for (const board::FrameMeasure& m : run.frames) {
      if (m.arrival_ps < 0) continue;
      ls[2 * k].points.push_back(
          {double(m.index), static_cast<double>(m.arrival_ps - m.exposure_end_ps) / 1e6});
      if (m.points_ps >= 0)
        ls[2 * k + 1].points.push_back(
            {double(m.index), static_cast<double>(m.points_ps - m.exposure_end_ps) / 1e6});
    }
  }
  // The thesis reads a frame's results out during the next frame: its readout plus one period.
  const double readout_us =
      static_cast<double>(r.clocks_per_frame - r.frame_blanking) * r.clock_period_ps / 1e6;
  const double thesis_us = readout_us + kUsPerSecond / c.fps;
  ls[4].points = {{0.0, thesis_us}, {double(r.frames.size() - 1), thesis_us}};
  scene::write_plot(out + "/board_latency.png",
                    "Latency per frame, default board, " + set.description, "frame",
                    "from end of exposure (us)", ls);
  // The camera head the runs used, for scripts/board_study.sh's prose.
  std::ostringstream cam;
  cam << fmt_g(camera.pixel_clock_hz / 1e6) << " " << camera.line_blanking << " ";
  for (std::size_t i = 0; i < fps.size(); ++i) cam << (i ? "," : "") << fmt(fps[i], 0);
  host::write_file(out + "/camera.txt", cam.str() + "\n");
  host::write_file(out + "/latency_readout_us.txt",
                   fmt(readout_us, 1) + " " + fmt(thesis_us, 1) + "\n");
  const bool lat_ok = r.error.empty() && rj.error.empty();
  std::fprintf(stderr, "board_study: done%s\n", all_ok && lat_ok ? "" : " (with errors)");
  return all_ok && lat_ok ? 0 : 1;
}
