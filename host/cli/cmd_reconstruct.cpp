// blinkspot reconstruct: records -> tracked, identified spots -> 3D points (seed section
// 4.2.1 (3)), written as the point CSV of docs/interfaces.md 4.3, PLY clouds and overlays.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <opencv2/imgcodecs.hpp>

#include "blinkspot/host/args.hpp"
#include "blinkspot/host/calibration.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/host/output.hpp"
#include "blinkspot/host/output_file.hpp"
#include "blinkspot/host/reconstruct.hpp"
#include "blinkspot/host/record_reader.hpp"
#include "command.hpp"

namespace blinkspot::cli {
namespace {

using namespace blinkspot::host;
using Clock = std::chrono::steady_clock;

// Reader errors (and, separately, warnings and missing overlay frames) beyond this many are
// counted, not printed.
constexpr std::uint64_t kPrintedErrors = 20;
// The widest zero-padded frame number of a --frames pattern ("{frame:020}").
constexpr int kMaxFrameWidth = 20;
constexpr double kProgressSeconds = 0.5;

// Throws UsageError unless a --frames pattern holds exactly one frame field, "{frame}" or
// "{frame:0W}" with a width W <= kMaxFrameWidth (one or two digits), and no other brace.
void check_frame_pattern(const std::string& pattern) {
  const std::string bad = "--frames '" + pattern + "': ";
  const auto open = pattern.find('{');
  const auto close = pattern.find('}');
  if (open == std::string::npos && close == std::string::npos)
    throw UsageError(bad +
                     "no frame field: the pattern needs exactly one {frame} or {frame:0W} "
                     "(every overlay would use the same image)");
  if (open == std::string::npos || close == std::string::npos || close < open)
    throw UsageError(bad + "unbalanced braces: the frame field is {frame} or {frame:0W}");
  if (pattern.find_first_of("{}", close + 1) != std::string::npos ||
      pattern.find('{', open + 1) < close)
    throw UsageError(bad + "more than one field: the pattern needs exactly one {frame} or " +
                     "{frame:0W}");
  const std::string field = pattern.substr(open + 1, close - open - 1);
  if (field == "frame") return;
  const std::string digits = field.rfind("frame:0", 0) == 0 ? field.substr(7) : "";
  bool ok = !digits.empty() && digits.size() <= 2;
  for (char c : digits) ok = ok && c >= '0' && c <= '9';
  if (!ok || std::atoi(digits.c_str()) > kMaxFrameWidth)
    throw UsageError(bad +
                     "the frame field must be {frame} or {frame:0W} with a width W of 0 ... " +
                     std::to_string(kMaxFrameWidth) + " digits, not {" + field + "}");
}

// "{frame}" -> 123, "{frame:06}" -> 000123 (the pattern passed check_frame_pattern).
std::string frame_path(const std::string& pattern, std::uint32_t frame) {
  const auto open = pattern.find('{');
  const auto close = pattern.find('}', open);
  if (open == std::string::npos || close == std::string::npos) return pattern;
  const std::string field = pattern.substr(open + 1, close - open - 1);
  const int width = field.size() > 7 ? std::atoi(field.c_str() + 7) : 0;
  std::string n = std::to_string(frame);
  if (static_cast<int>(n.size()) < width)
    n.insert(0, static_cast<std::size_t>(width) - n.size(), '0');
  return pattern.substr(0, open) + n + pattern.substr(close + 1);
}

int run_reconstruct(const std::vector<std::string>& argv) {
  Args args("blinkspot reconstruct --records FILE --calib FILE [--config FILE] --out DIR",
            "Reads frame records (docs/interfaces.md 2.1; from `blinkspot extract` or a board's "
            "FIFO dump,\n'-' for standard input), tracks the blink spots, decodes their IDs "
            "and triangulates them.\nWrites DIR/points.csv (frame,xi,eta,x_c,y_c,size,x,y,z,"
            "residual), DIR/points.ply (all frames)\nor DIR/ply/frame_N.ply, and with --overlay "
            "DIR/overlay/frame_N.png.");
  args.option("records", "FILE", "records file, or - for standard input");
  args.option("calib", "FILE", "calibration, OpenCV FileStorage YAML (docs/interfaces.md 4.4)");
  args.option("config", "FILE", "host configuration, YAML or JSON (docs/interfaces.md 4.5)");
  args.option("out", "DIR", "output directory (created if missing)");
  args.option("ply", "MODE", "merged | per-frame | none (overrides output.ply)");
  args.flag("no-csv", "do not write points.csv");
  args.flag("overlay", "write overlay PNGs with each spot's ID");
  args.option("frames", "PATTERN",
              "camera frames for the overlays, e.g. frames/{frame:06}.png (default: black)");
  args.option("k-f", "N", "K_f future frames of the mode filter (0: causal; overrides config)");
  args.flag("strict",
            "exit with status 1 if the records stream had any error, or a record's image size "
            "is not the calibration's");
  args.flag("quiet", "no progress or summary on standard error (errors and warnings still are)");
  try {
    args.parse(argv);
    if (args.help_requested()) {
      std::fputs(args.help().c_str(), stdout);
      return kExitOk;
    }
    const std::string records_path = args.require("records");
    const std::string calib_path = args.require("calib");
    const std::string out = args.require("out");
    const auto frames_pattern = args.get("frames");
    if (frames_pattern) check_frame_pattern(*frames_pattern);
    // A bad value in the --config file is a bad file (exit 1, as for every command); the
    // command line's overrides are checked after, as arguments (exit 2).
    HostConfig cfg;
    if (auto c = args.get("config")) cfg = load_checked_config(*c);
    if (auto v = args.get("ply")) cfg.output.ply = *v;
    if (args.has("no-csv")) cfg.output.csv = false;
    if (args.has("overlay")) cfg.output.overlay = true;
    if (auto v = args.get_int("k-f")) cfg.tracking.k_f = *v;
    try {
      validate(cfg);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    if (frames_pattern && !cfg.output.overlay)
      throw UsageError(
          "--frames is for the overlays: give --overlay (or output.overlay: true "
          "in --config) too");
    // --quiet silences progress and the normal summary only: errors and warnings are printed.
    const bool quiet = args.has("quiet");
    const bool strict = args.has("strict");

    const Calibration calib = read_calibration(calib_path);
    Reconstructor rec(cfg, calib);
    const std::string shown_path = records_path == "-" ? "standard input" : records_path;
    const bool tty = ::isatty(STDERR_FILENO) != 0;
    // A message interrupting a progress line (no newline on a terminal) starts a line of its own.
    const char* const lead = tty && !quiet ? "\n" : "";
    auto printer = [&shown_path, lead](const char* kind, std::uint64_t& printed) {
      return [&shown_path, lead, kind, &printed](const ReadError& e) {
        if (printed < kPrintedErrors)
          std::fprintf(stderr, "%sblinkspot reconstruct: %s%s: byte %llu: %s\n", lead, kind,
                       shown_path.c_str(), static_cast<unsigned long long>(e.offset),
                       e.message.c_str());
        else if (printed == kPrintedErrors)
          std::fprintf(stderr, "blinkspot reconstruct: further stream %s are only counted\n",
                       *kind ? "warnings" : "errors");
        ++printed;
      };
    };
    std::uint64_t printed_errors = 0, printed_warnings = 0;
    RecordReader reader(records_path, printer("", printed_errors),
                        printer("warning: ", printed_warnings));

    make_output_dir(out);
    std::unique_ptr<PointCsvWriter> csv;
    if (cfg.output.csv) csv = std::make_unique<PointCsvWriter>(out + "/points.csv");
    if (cfg.output.ply == "per-frame") make_output_dir(out + "/ply");
    if (cfg.output.overlay) make_output_dir(out + "/overlay");
    std::vector<PlyPoint> merged, frame_points;
    std::deque<Record> waiting;  // records whose frames are still pending (overlays)
    bool theta_warned = false;
    // Records whose image size is not the calibration's camera_image_size (their points are
    // wrong); reported once per size that differs from the last one reported.
    std::uint64_t size_mismatches = 0;
    cv::Size mismatch_reported;
    // Overlay frames whose camera image is missing, unreadable or of the wrong size.
    std::uint64_t missing_images = 0;
    auto camera_image = [&](std::uint32_t frame, cv::Size size) {
      const std::string path = frame_path(*frames_pattern, frame);
      std::string why;
      cv::Mat img;
      struct stat st;
      if (::stat(path.c_str(), &st) != 0)
        why = "no such file";
      else if (!S_ISREG(st.st_mode))
        why = "not a regular file";
      else if ((img = cv::imread(path, cv::IMREAD_GRAYSCALE)).empty())
        why = "not a readable image";
      else if (img.size() != size)
        why = "size " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
              ", the record's is " + std::to_string(size.width) + "x" + std::to_string(size.height);
      if (why.empty()) return img;
      if (missing_images < kPrintedErrors)
        std::fprintf(stderr,
                     "blinkspot reconstruct: warning: frame %u: camera image %s: %s; its "
                     "overlay is drawn on black\n",
                     frame, path.c_str(), why.c_str());
      else if (missing_images == kPrintedErrors)
        std::fprintf(stderr,
                     "blinkspot reconstruct: further missing camera images are only counted\n");
      ++missing_images;
      return cv::Mat();
    };

    auto emit = [&](std::vector<FrameResult>& frames) {
      for (FrameResult& f : frames) {
        if (csv) csv->write(f);
        if (cfg.output.ply == "merged") append_ply_points(f, merged);
        if (cfg.output.ply == "per-frame") {
          frame_points.clear();
          append_ply_points(f, frame_points);
          write_ply(out + "/ply/frame_" + std::to_string(f.frame_index) + ".ply", frame_points);
        }
        if (cfg.output.overlay) {
          while (!waiting.empty() && waiting.front().frame_index != f.frame_index)
            waiting.pop_front();
          const Record* r = waiting.empty() ? nullptr : &waiting.front();
          const cv::Size size = r ? cv::Size(r->width, r->height) : calib.camera_size;
          cv::Mat img;
          if (frames_pattern) img = camera_image(f.frame_index, size);
          const std::string path = out + "/overlay/frame_" + std::to_string(f.frame_index) + ".png";
          host::write_image_file(path, draw_overlay(img, size, f, r));
          if (r) waiting.pop_front();
        }
      }
      rec.recycle(frames);  // their memory serves the next frames
    };

    auto last_progress = Clock::now();
    const auto started = last_progress;
    auto progress = [&](bool final_line) {
      if (quiet) return;
      const auto& st = rec.stats();
      const double secs = std::chrono::duration<double>(Clock::now() - started).count();
      char pct[32] = "";
      if (reader.size() > 0)
        std::snprintf(
            pct, sizeof pct, " (%.0f%%)",
            100.0 * static_cast<double>(reader.stats().bytes) / static_cast<double>(reader.size()));
      std::fprintf(stderr, "%sblinkspot reconstruct: %llu frames%s, %llu points, %.1f s%s",
                   tty ? "\r" : "", static_cast<unsigned long long>(st.frames), pct,
                   static_cast<unsigned long long>(st.points), secs,
                   (tty && !final_line) ? "" : "\n");
    };

    std::vector<FrameResult> ready;
    Record r;
    while (reader.next(r)) {
      const cv::Size record_size(r.width, r.height);
      if (record_size != calib.camera_size) {
        if (record_size != mismatch_reported)
          std::fprintf(stderr,
                       "blinkspot reconstruct: %s: frame %u: the records' image size is %dx%d "
                       "but the calibration's camera_image_size (%s) is %dx%d; the 3D points of "
                       "these frames are wrong\n",
                       strict ? "error" : "warning", r.frame_index, record_size.width,
                       record_size.height, calib_path.c_str(), calib.camera_size.width,
                       calib.camera_size.height);
        mismatch_reported = record_size;
        ++size_mismatches;
      }
      if (!theta_warned && (r.theta_b != cfg.theta_b || r.theta_l != cfg.theta_l)) {
        std::fprintf(stderr,
                     "blinkspot reconstruct: warning: records were made with theta_b = %d, "
                     "theta_l = %d; the configuration says %d, %d\n",
                     r.theta_b, r.theta_l, cfg.theta_b, cfg.theta_l);
        theta_warned = true;
      }
      if (cfg.output.overlay) waiting.push_back(r);
      rec.push(r, ready);
      emit(ready);
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >
          (tty ? kProgressSeconds : 10 * kProgressSeconds)) {
        progress(false);
        last_progress = now;
      }
    }
    rec.flush(ready);
    emit(ready);
    // points.csv (written as points.csv.partial) and points.ply replace an earlier run's only
    // when the input held a valid record: a run that fails on its input keeps earlier results.
    const bool no_record = reader.stats().records == 0;
    if (!no_record) {
      if (csv) csv->close();
      if (cfg.output.ply == "merged") write_ply(out + "/points.ply", merged);
    }

    const auto& st = rec.stats();
    const auto& rs = reader.stats();
    if (!quiet) {
      progress(true);
      std::fprintf(
          stderr,
          "blinkspot reconstruct: %llu records (%llu incomplete), %llu regions, %llu "
          "identified (%.1f%%), %llu points; %llu frames dropped\n",
          static_cast<unsigned long long>(rs.records),
          static_cast<unsigned long long>(rs.incomplete),
          static_cast<unsigned long long>(st.regions),
          static_cast<unsigned long long>(st.identified),
          st.regions ? 100.0 * static_cast<double>(st.identified) / static_cast<double>(st.regions)
                     : 0.0,
          static_cast<unsigned long long>(st.points),
          static_cast<unsigned long long>(st.dropped_frames));
    }
    // The stream's problems: always printed when there are any (also with --quiet).
    const bool troubled =
        rs.errors > 0 || rs.warnings > 0 || size_mismatches > 0 || missing_images > 0;
    if (!quiet || troubled) {
      std::string more;
      auto part = [&more](std::uint64_t n, const char* what) {
        if (n > 0) more += "; " + std::to_string(n) + " " + what;
      };
      part(rs.index_restarts, "frame_index restarts (new streams)");
      part(rs.size_changes, "image size changes");
      part(size_mismatches, "records not of the calibration's image size");
      part(missing_images, "overlay frames without a camera image");
      std::fprintf(stderr,
                   "blinkspot reconstruct: stream: %llu errors, %llu bytes skipped, %llu "
                   "warnings%s\n",
                   static_cast<unsigned long long>(rs.errors),
                   static_cast<unsigned long long>(rs.skipped_bytes),
                   static_cast<unsigned long long>(rs.warnings), more.c_str());
    }
    if (no_record) {
      std::fprintf(stderr,
                   "blinkspot reconstruct: error: %s holds no valid record; nothing in %s was "
                   "replaced\n",
                   shown_path.c_str(), out.c_str());
      return kExitFailure;
    }
    if (strict && (rs.errors > 0 || size_mismatches > 0)) {
      std::fprintf(stderr,
                   "blinkspot reconstruct: error: --strict: %llu stream errors, %llu records not "
                   "of the calibration's image size\n",
                   static_cast<unsigned long long>(rs.errors),
                   static_cast<unsigned long long>(size_mismatches));
      return kExitFailure;
    }
    return kExitOk;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "blinkspot reconstruct: %s\n(see blinkspot reconstruct --help)\n",
                 e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blinkspot reconstruct: error: %s\n", e.what());
    return kExitFailure;
  }
}

}  // namespace

BLINKSPOT_COMMAND(reconstruct, "records -> identified spots -> 3D points (CSV, PLY, overlays)",
                  run_reconstruct);

}  // namespace blinkspot::cli
