// command.hpp: how a `blinkspot` subcommand registers itself.
//
// Each subcommand lives in its own cmd_<name>.cpp and says
//   BLINKSPOT_COMMAND(extract, "run the pipeline on images", run_extract);
// where run_extract(const std::vector<std::string>& args) returns the exit status.
// The files are compiled straight into the executable, so the registrations are kept.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace blinkspot::cli {

using CommandFn = std::function<int(const std::vector<std::string>& args)>;

struct Command {
  std::string summary;
  CommandFn run;
};

// Name -> command, sorted for --help.
std::map<std::string, Command>& commands();

struct Registrar {
  Registrar(const std::string& name, const std::string& summary, CommandFn fn) {
    commands()[name] = Command{summary, std::move(fn)};
  }
};

// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // the job ran and failed (bad data, I/O error)
inline constexpr int kExitUsage = 2;    // bad arguments

}  // namespace blinkspot::cli

#define BLINKSPOT_COMMAND(name, summary, fn) \
  static ::blinkspot::cli::Registrar blinkspot_registrar_##name(#name, summary, fn)
