// cli_run.hpp: running the built `blinkspot` command from a test, shared by the command-line
// tests. Output goes through a file, so standard error is not a terminal (as in a CI log).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace blinkspot::test {

// The whole file as a string ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `EXE ARGS` (in `workdir` when given, created if missing); returns its exit status (-1 if
// it did not exit normally), its standard output and error together in `out`.
inline int run_command(const std::string& exe, const std::string& args, std::string& out,
                       const std::string& workdir = "") {
  const std::string dir = workdir.empty() ? std::string("/tmp") : workdir;
  std::system(("mkdir -p '" + dir + "'").c_str());
  const std::string log = dir + "/cli_" + std::to_string(::getpid()) + ".log";
  const std::string cd = workdir.empty() ? std::string() : "cd '" + workdir + "' && ";
  const int st = std::system((cd + exe + " " + args + " >" + log + " 2>&1").c_str());
  out = slurp(log);
  std::remove(log.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace blinkspot::test
