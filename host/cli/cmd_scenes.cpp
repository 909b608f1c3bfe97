// blinkspot scenes: lists the simulator's built-in scenes (docs/scene.md).
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"

#ifdef HAVE_BLINKSPOT_SCENE
#include "blinkspot/scene/scene.hpp"
#endif

namespace blinkspot::cli {
namespace {

int run_scenes(const std::vector<std::string>& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::printf(
        "usage: blinkspot scenes\n\nLists the built-in scenes that render and eval "
        "accept as --scene NAME.\n");
    return kExitOk;
  }
  if (!args.empty()) {
    std::fprintf(stderr, "blinkspot scenes: takes no arguments\n");
    return kExitUsage;
  }
#ifdef HAVE_BLINKSPOT_SCENE
  for (const auto& [name, desc] : scene::builtin_scenes())
    std::printf("%-16s %s\n", name.c_str(), desc.c_str());
  return kExitOk;
#else
  std::fprintf(stderr, "blinkspot scenes: built without the scene simulator (blinkspot_scene)\n");
  return kExitFailure;
#endif
}

}  // namespace
}  // namespace blinkspot::cli

BLINKSPOT_COMMAND(scenes, "list the simulator's built-in scenes", blinkspot::cli::run_scenes);
