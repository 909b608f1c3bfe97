// blinkspot scenes: lists the simulator's built-in scenes (docs/scene.md).
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"

#ifdef HAVE_BLINKSPOT_SCENE
#include "blinkspot/host/config.hpp"
#include "blinkspot/scene/patterns.hpp"
#include "blinkspot/scene/scene.hpp"
#endif

namespace blinkspot::cli {
namespace {

int run_scenes(const std::vector<std::string>& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::printf(
        "usage: blinkspot scenes [--config FILE]\n\nLists the built-in scenes that render and "
        "eval accept as --scene NAME.\nWith --config (docs/interfaces.md 4.5), each spot "
        "scene whose pattern differs from the\nconfiguration's pattern section is marked with "
        "the first difference (render and eval\nwould refuse that configuration for it).\n");
    return kExitOk;
  }
  std::string config_path;
  if (args.size() == 2 && args[0] == "--config") {
    config_path = args[1];
  } else if (!args.empty()) {
    std::fprintf(stderr, "blinkspot scenes: takes no arguments but --config FILE\n");
    return kExitUsage;
  }
#ifdef HAVE_BLINKSPOT_SCENE
  host::HostConfig config;
  if (!config_path.empty()) {
    config = host::load_checked_config(config_path);  // throws: main() names the command
  }
  for (const auto& [name, desc] : scene::builtin_scenes()) {
    std::string mark;
    if (!config_path.empty()) {
      const scene::Scene s = scene::resolve_scene(name);
      const std::string m =
          s.pattern.type == "gs" ? "" : scene::pattern_mismatch(s, config.pattern);
      if (!m.empty()) mark = "  [differs from " + config_path + ": " + m + "]";
    }
    std::printf("%-16s %s%s\n", name.c_str(), desc.c_str(), mark.c_str());
  }
  return kExitOk;
#else
  std::fprintf(stderr, "blinkspot scenes: built without the scene simulator (blinkspot_scene)\n");
  return kExitFailure;
#endif
}

}  // namespace
}  // namespace blinkspot::cli

BLINKSPOT_COMMAND(scenes, "list the simulator's built-in scenes", blinkspot::cli::run_scenes);
