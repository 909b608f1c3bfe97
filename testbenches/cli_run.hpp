// cli_run.hpp: helpers shared by the command-line and output-file tests: running the built
// `blinkspot` command (output through a file, so standard error is not a terminal, as in a CI
// log), reading a file whole, and telling what a path is.
#pragma once

#include <sys/stat.h>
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

// What a path is, by lstat: 'l' symlink, 'f' regular, 'p' FIFO, 'c' character device, '-' none.
inline char kind_of(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return '-';
  return S_ISLNK(st.st_mode)    ? 'l'
         : S_ISREG(st.st_mode)  ? 'f'
         : S_ISFIFO(st.st_mode) ? 'p'
         : S_ISCHR(st.st_mode)  ? 'c'
                                : '?';
}

}  // namespace blinkspot::test
