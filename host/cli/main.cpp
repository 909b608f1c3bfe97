// The `blinkspot` command line: dispatches to the registered subcommands.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <opencv2/core/utils/logger.hpp>
#include <string>
#include <vector>

#include "command.hpp"

namespace blinkspot::cli {

std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> table;
  return table;
}

namespace {

void print_usage(std::FILE* to) {
  std::fprintf(to,
               "usage: blinkspot COMMAND [ARGS...]\n"
               "       blinkspot COMMAND --help\n\n"
               "blink-spot projection 3D measurement: pipeline, host software, simulator.\n\n"
               "commands:\n");
  for (const auto& [name, cmd] : commands())
    std::fprintf(to, "  %-12s %s\n", name.c_str(), cmd.summary.c_str());
}

// Flushes and closes standard output: a write that failed there (a full disk behind a
// redirection, a closed pipe) would otherwise be lost with exit status 0. Returns the exit
// status: `rc`, or kExitFailure with a message when standard output could not be written.
int finish(int rc) {
  errno = 0;
  const bool bad_flush = std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  const int flush_err = errno;
  errno = 0;
  const bool bad_close = std::fclose(stdout) != 0;
  const int err = bad_flush ? flush_err : errno;
  // (a command that failed has said why already; a second message would only repeat it)
  if ((!bad_flush && !bad_close) || rc != kExitOk) return rc;
  std::fprintf(stderr, "blinkspot: error: cannot write standard output: %s\n",
               err ? std::strerror(err) : "write error");
  return kExitFailure;
}

int run(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return kExitUsage;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return kExitOk;
  }
  if (name == "--version") {
    std::printf("blinkspot 1.0.0\n");
    return kExitOk;
  }
  auto it = commands().find(name);
  if (it == commands().end()) {
    std::fprintf(stderr, "blinkspot: unknown command '%s'\n\n", name.c_str());
    print_usage(stderr);
    return kExitUsage;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  try {
    return it->second.run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blinkspot %s: error: %s\n", name.c_str(), e.what());
    return kExitFailure;
  }
}

}  // namespace
}  // namespace blinkspot::cli

int main(int argc, char** argv) {
  // Only the tool's own messages: OpenCV's log lines ("[ WARN:0@0.003] ... findDecoder" for a
  // missing image) would come before, and repeat, the error the command prints itself.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  return blinkspot::cli::finish(blinkspot::cli::run(argc, argv));
}
