// blinkspot patterns: writes the Q blink-spot projection patterns (seed Eq. 4.1-4.4) as 8-bit
// PNGs for a DLP projector, with a machine-readable description.
#include <sys/stat.h>

#include <cstdio>
#include <tuple>

#include "blinkspot/host/args.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/host/output_file.hpp"
#include "blinkspot/host/patterns.hpp"
#include "command.hpp"

namespace blinkspot::cli {
namespace {

int run_patterns(const std::vector<std::string>& argv) {
  using namespace blinkspot::host;
  Args args("blinkspot patterns --out DIR [--config FILE] [OPTIONS]",
            "Writes DIR/pattern_00.png ... pattern_<Q-1>.png (8-bit, 255 = lit), one per "
            "projector frame\nin projection order (start bit, row ID in odd-inverted Gray code, "
            "end bit), and\nDIR/patterns.json describing them. Options override the "
            "configuration file's pattern\nsection; defaults are the thesis's (16x16 spots, "
            "w_S = 2, w_L = 4, D_Xp = 7, D_Yp = 26,\n608x684 DLP LightCrafter).");
  args.option("out", "DIR", "output directory (created if missing)");
  args.option("config", "FILE", "host configuration (YAML or JSON, docs/interfaces.md 4.5)");
  args.option("spots", "LXxLY", "spot grid, up to 64x64");
  args.option("w-small", "N", "w_S: small spot half size (edge 2N+1)");
  args.option("w-large", "N", "w_L: large spot half size (edge 2N+1)");
  args.option("interval-x", "N", "D_Xp: dark gap between adjacent large spots along X");
  args.option("interval-y", "N", "D_Yp: dark gap between adjacent large spots along Y");
  args.option("first", "X,Y", "centre of spot (0,0) in projector pixels (default: centred)");
  args.option("projector", "WxH", "projector resolution, each side at most 8192");
  try {
    args.parse(argv);
    if (args.help_requested()) {
      std::fputs(args.help().c_str(), stdout);
      return kExitOk;
    }
    const std::string out = args.require("out");
    HostConfig cfg;
    // A bad value in the file is a bad file (exit 1); the command line's are usage errors.
    if (auto c = args.get("config")) cfg = load_checked_config(*c);
    PatternParams& p = cfg.pattern;
    if (auto v = args.get_pair("spots")) std::tie(p.spots_x, p.spots_y) = *v;
    if (auto v = args.get_int("w-small")) p.w_small = *v;
    if (auto v = args.get_int("w-large")) p.w_large = *v;
    if (auto v = args.get_int("interval-x")) p.interval_x = *v;
    if (auto v = args.get_int("interval-y")) p.interval_y = *v;
    if (auto v = args.get_pair("first")) {
      p.first_x = v->first;
      p.first_y = v->second;
    }
    if (auto v = args.get_pair("projector")) std::tie(p.projector_width, p.projector_height) = *v;
    try {
      validate(p);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("invalid pattern parameters: ") + e.what());
    }
    make_output_dir(out);
    const auto files = write_pattern_set(out, p);
    std::fprintf(stderr, "blinkspot patterns: %dx%d spots, Q = %d patterns, %zu files in %s\n",
                 p.spots_x, p.spots_y, pattern_count(p), files.size(), out.c_str());
    return kExitOk;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "blinkspot patterns: %s\n(see blinkspot patterns --help)\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blinkspot patterns: error: %s\n", e.what());
    return kExitFailure;
  }
}

}  // namespace

BLINKSPOT_COMMAND(patterns, "write the blink-spot projection patterns (PNG + JSON)", run_patterns);

}  // namespace blinkspot::cli
