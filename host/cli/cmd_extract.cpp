// blinkspot extract: runs the pipeline (fast path, cycle model or Verilated RTL) on 8-bit frames
// and writes their records (docs/interfaces.md 4.1) or the region CSV (4.2). User doc:
// docs/extract.md.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "blinkspot/engine.hpp"
#include "blinkspot/host/args.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/host/frame_source.hpp"
#include "blinkspot/host/output_file.hpp"
#include "blinkspot/params.hpp"
#include "blinkspot/record.hpp"
#include "command.hpp"

#if defined(HAVE_BLINKSPOT_RTL_ENGINE)
#include "blinkspot/cosim/rtl_engine.hpp"
#endif

namespace blinkspot::cli {
namespace {

constexpr const char* kUsage =
    "usage: blinkspot extract [--engine fast|model|rtl] [--theta-b N] [--theta-l N]\n"
    "                         [--raw WIDTHxHEIGHT] [--format records|csv] [--out FILE]\n"
    "                         [--config FILE] INPUT...\n"
    "\n"
    "Runs the blinkspot pipeline on 8-bit greyscale frames and writes one frame record per\n"
    "frame.\n"
    "\n"
    "  INPUT               8-bit grey images (PGM/PNM, PNG, TIFF, BMP), or folders of them\n"
    "                      (files named .pgm .pnm .png .tif .tiff .bmp, in name order); with\n"
    "                      --raw, files of concatenated raw 8-bit frames (or folders of them)\n"
    "  --engine E          fast (frame-level fast path, default), model (cycle-accurate C++\n"
    "                      model), rtl (Verilated RTL); all give byte-identical records\n"
    "  --theta-b N         binarization threshold 0..255: a pixel is set when I > N (default 50)\n"
    "  --theta-l N         cell activity threshold 1..16: set pixels per 4x4 cell (default 1)\n"
    "  --raw WxH           inputs are raw frames of W x H bytes\n"
    "  --format F          records: the record words as little-endian bytes (default);\n"
    "                      csv: frame,m00,m10,m01,cell_x0,cell_y0,cell_x1,cell_y1 per region\n"
    "  --out FILE          output file; '-' or none: standard output\n"
    "  --config FILE       host configuration (YAML or JSON, docs/interfaces.md 4.5): its\n"
    "                      pipeline.theta_b / pipeline.theta_l replace the defaults;\n"
    "                      --theta-b / --theta-l override them\n"
    "  -h, --help          this help\n"
    "\n"
    "Frames: width and height multiples of 4, width 16..2048, height 4..2048, all frames of a\n"
    "run the same size. frame_index counts the frames of the run from 0.\n"
    "Exit status: 0 ok, 1 bad input or I/O error, 2 bad arguments.\n";

// Progress: on a terminal, a line updated every kProgressPeriod; otherwise, for runs of more
// than kProgressEvery frames, one line every kProgressEvery frames.
constexpr std::size_t kProgressEvery = 1000;
constexpr auto kProgressPeriod = std::chrono::milliseconds(250);
// Longest CSV line: 8 numbers of at most 10 digits and their separators.
constexpr std::size_t kCsvLineMax = 96;

struct Options {
  std::string engine = "fast";
  int theta_b = kDefaultThetaB;
  int theta_l = kDefaultThetaL;
  bool raw = false;
  int raw_width = 0;
  int raw_height = 0;
  bool csv = false;
  std::string out = "-";
  std::string config;  // host configuration file (pipeline thresholds), empty: none
  bool theta_b_given = false;
  bool theta_l_given = false;
  std::vector<std::string> inputs;
};

using host::parse_int;
using host::UsageError;

// Returns false if --help was asked for.
bool parse(const std::vector<std::string>& args, Options& o) {
  bool options_done = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i];
    if (options_done || a.empty() || a[0] != '-' || a == "-") {
      o.inputs.push_back(a);
      continue;
    }
    if (a == "--") {
      options_done = true;
      continue;
    }
    if (a == "-h" || a == "--help") return false;
    std::string value;
    bool has_value = false;
    const std::size_t eq = a.find('=');
    if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      has_value = true;
    }
    const bool takes_value = a == "--engine" || a == "--theta-b" || a == "--theta-l" ||
                             a == "--raw" || a == "--format" || a == "--out" || a == "--config";
    if (!takes_value) throw UsageError("unknown option '" + args[i] + "'");
    if (!has_value) {
      if (i + 1 >= args.size() || host::is_option(args[i + 1]))
        throw UsageError(a + " needs a value" +
                         (i + 1 < args.size() ? " ('" + args[i + 1] + "' is an option)" : ""));
      value = args[++i];
    }
    if (a == "--engine") {
      if (value != "fast" && value != "model" && value != "rtl")
        throw UsageError("--engine '" + value + "' is not fast, model or rtl");
      o.engine = value;
    } else if (a == "--theta-b") {
      o.theta_b = parse_int(a, value, 0, std::numeric_limits<std::uint8_t>::max());
      o.theta_b_given = true;
    } else if (a == "--theta-l") {
      o.theta_l = parse_int(a, value, 1, kMaxThetaL);
      o.theta_l_given = true;
    } else if (a == "--config") {
      if (value.empty()) throw UsageError("--config needs a file name");
      o.config = value;
    } else if (a == "--raw") {
      try {
        host::parse_size(value, o.raw_width, o.raw_height);
        // the size itself before any file is read (a wrong size would otherwise show as a
        // file that is not a whole number of frames)
        check_engine_config(EngineConfig{o.raw_width, o.raw_height, kDefaultThetaB, kDefaultThetaL},
                            kLargestMaxWidth, kLargestMaxHeight);
      } catch (const host::FrameSourceError& e) {
        throw UsageError(std::string("--raw: ") + e.what());
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--raw ") + value + ": frame " + e.what());
      }
      o.raw = true;
    } else if (a == "--format") {
      if (value != "records" && value != "csv")
        throw UsageError("--format '" + value + "' is not records or csv");
      o.csv = value == "csv";
    } else {
      if (value.empty()) throw UsageError("--out needs a file name (or '-')");
      o.out = value;
    }
  }
  if (o.inputs.empty()) throw UsageError("no INPUT given");
  return true;
}

std::unique_ptr<Engine> make_engine(const std::string& name) {
  if (name == "fast") return make_fast_engine();
  if (name == "model") {
#if defined(HAVE_BLINKSPOT_MODEL_ENGINE)
    return make_model_engine(kLargestMaxWidth, kLargestMaxHeight, kDefaultMaxLabels);
#else
    throw std::runtime_error(
        "engine 'model' is not built into this blinkspot (cmodel/src/model_engine.cpp is "
        "missing)");
#endif
  }
#if defined(HAVE_BLINKSPOT_RTL_ENGINE)
  return cosim::make_rtl_engine();
#else
  throw std::runtime_error(
      "engine 'rtl' is not built into this blinkspot (configure with -DBLINKSPOT_WITH_RTL=ON)");
#endif
}

// Output file or stdout, with error checks (a file through host::OutputFile). A regular file is
// written under a temporary name beside it and renamed at close() (OutputFile::Mode::replace):
// a run that fails leaves no partial file and does not replace an earlier output of the same
// name; a device or FIFO (--out /dev/null) is written directly and a symlink is kept
// (docs/extract.md).
class Output {
 public:
  explicit Output(const std::string& path) : path_(path) {
    if (path == "-")
      path_ = "standard output";
    else
      file_ = host::OutputFile(path, host::OutputFile::Mode::replace);
  }
  void write(const void* data, std::size_t n) {
    if (file_.is_open()) {
      file_.write(data, n);
    } else if (n != 0 && std::fwrite(data, 1, n, stdout) != n) {
      throw std::runtime_error(host::write_error(path_, errno));
    }
  }
  void write(const std::string& s) { write(s.data(), s.size()); }
  void close() {
    if (file_.is_open()) {
      file_.close();  // (throws on a write error; the partial file is removed)
      return;
    }
    if (std::fflush(stdout) != 0 || std::ferror(stdout))
      throw std::runtime_error(host::write_error(path_, errno));
  }

 private:
  std::string path_;
  host::OutputFile file_;  // closed: standard output
};

// The region lines of one record (words as produced by an engine: exactly one record).
void append_csv(std::string& csv, const std::vector<std::uint32_t>& w, const std::string& origin) {
  const std::size_t n = w.size();
  if (n < static_cast<std::size_t>(kHeaderWords + kTrailerWords) || w[0] != kSyncHeader ||
      (n - kHeaderWords - kTrailerWords) % kRegionWords != 0 ||
      w[n - kTrailerWords] != kSyncTrailer)
    throw std::runtime_error(origin + ": the engine's output is not one frame record");
  const std::uint32_t frame = w[1];
  // R3/R4 hold two 16-bit fields each.
  constexpr std::uint32_t kHalfMask = std::numeric_limits<std::uint16_t>::max();
  constexpr int kHalfShift = std::numeric_limits<std::uint16_t>::digits;
  char line[kCsvLineMax];
  for (std::size_t e = kHeaderWords; e + kTrailerWords < n; e += kRegionWords) {
    const int len = std::snprintf(line, sizeof line, "%u,%u,%u,%u,%u,%u,%u,%u\n", frame, w[e],
                                  w[e + 1], w[e + 2], w[e + 3] & kHalfMask, w[e + 3] >> kHalfShift,
                                  w[e + 4] & kHalfMask, w[e + 4] >> kHalfShift);
    csv.append(line, static_cast<std::size_t>(len));
  }
}

int run_extract(const std::vector<std::string>& args) {
  Options o;
  try {
    if (!parse(args, o)) {
      std::fputs(kUsage, stdout);
      return kExitOk;
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "blinkspot extract: %s\n(see 'blinkspot extract --help')\n", e.what());
    return kExitUsage;
  }
  if (!o.config.empty()) {
    // The file's thresholds stand in for the defaults; the command line's win over the file.
    const host::HostConfig hc = host::load_checked_config(o.config);  // throws: see main()
    if (!o.theta_b_given) o.theta_b = hc.theta_b;
    if (!o.theta_l_given) o.theta_l = hc.theta_l;
  }
  try {
    std::unique_ptr<Engine> engine = make_engine(o.engine);
    std::unique_ptr<host::FrameSource> src =
        o.raw ? host::open_raw(o.inputs, o.raw_width, o.raw_height) : host::open_images(o.inputs);
    const std::size_t total = src->size();
    host::Frame frame;
    if (total == 0 || !src->next(frame)) throw std::runtime_error("the inputs hold no frames");
    EngineConfig cfg;
    cfg.width = frame.width;
    cfg.height = frame.height;
    cfg.theta_b = o.theta_b;
    cfg.theta_l = o.theta_l;
    if (frame.width > engine->max_width() || frame.height > engine->max_height())
      throw std::runtime_error(frame.origin + ": frame size " + std::to_string(frame.width) + "x" +
                               std::to_string(frame.height) + " is larger than the " +
                               engine->name() + " engine's maximum " +
                               std::to_string(engine->max_width()) + "x" +
                               std::to_string(engine->max_height()));
    try {
      engine->configure(cfg);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(frame.origin + ": frame size " + std::to_string(frame.width) + "x" +
                               std::to_string(frame.height) + " not taken: " + e.what());
    }

    Output out(o.out);
    if (o.csv) out.write("frame,m00,m10,m01,cell_x0,cell_y0,cell_x1,cell_y1\n");
    const bool tty = isatty(fileno(stderr)) != 0;
    const bool progress = tty || total > kProgressEvery;
    auto last = std::chrono::steady_clock::now();
    std::vector<std::uint32_t> words;
    std::vector<std::uint8_t> bytes;
    std::string csv;
    std::size_t done = 0;
    do {
      words.clear();
      engine->process_frame(frame.pixels.data(), words);
      if (o.csv) {
        csv.clear();
        append_csv(csv, words, frame.origin);
        out.write(csv);
      } else {
        bytes.clear();
        append_bytes(bytes, words);
        out.write(bytes.data(), bytes.size());
      }
      ++done;
      if (progress) {
        const auto now = std::chrono::steady_clock::now();
        if (tty && (now - last >= kProgressPeriod || done == total)) {
          std::fprintf(stderr, "\rextract: %zu/%zu frames", done, total);
          last = now;
        } else if (!tty && (done % kProgressEvery == 0 || done == total)) {
          std::fprintf(stderr, "extract: %zu/%zu frames\n", done, total);
        }
      }
    } while (src->next(frame));
    if (progress && tty) std::fputc('\n', stderr);
    out.close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blinkspot extract: error: %s\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

BLINKSPOT_COMMAND(extract, "run the pipeline on 8-bit frames, write records or region CSV",
                  run_extract);

}  // namespace blinkspot::cli
