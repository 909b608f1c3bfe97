// args.hpp: the small command-line parser the host's subcommands share: `--name value`,
// `--name=value` and bare `--flag`s, every option declared with its help text.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace blinkspot::host {

// Thrown for bad arguments; the message says which and the command exits with usage status.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One option value checked against a closed range, for commands that parse their own flags:
// a UsageError "FLAG 'VALUE' is not an integer (a number) in LO..HI" unless it is one.
int parse_int(const std::string& flag, const std::string& value, int lo, int hi);
double parse_number(const std::string& flag, const std::string& value, double lo, double hi);

// True for an argument that is an option ("--name", "--name=value"): it is never taken as the
// value of the option before it, so `--out --quiet` is "--out needs a value", not a folder
// named "--quiet". "-" (standard input/output) and negative numbers ("-3") are values.
bool is_option(const std::string& arg);

class Args {
 public:
  Args(std::string usage, std::string description);
  // An option taking a value (`metavar` names it in the help).
  void option(const std::string& name, const std::string& metavar, const std::string& help);
  void flag(const std::string& name, const std::string& help);
  // Throws UsageError on an unknown option, a missing value (also when the next argument is an
  // option: is_option) or a stray argument. `--name=VALUE` takes VALUE as it is.
  void parse(const std::vector<std::string>& args);

  bool help_requested() const { return has("help"); }
  std::string help() const;
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::optional<std::string> get(const std::string& name) const;
  std::string require(const std::string& name) const;  // UsageError if absent
  std::optional<int> get_int(const std::string& name) const;
  std::optional<double> get_double(const std::string& name) const;
  // "AxB" or "A,B" -> (A, B).
  std::optional<std::pair<int, int>> get_pair(const std::string& name) const;

 private:
  struct Spec {
    std::string metavar;  // empty: a flag
    std::string help;
  };
  std::string usage_, description_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::string> values_;
};

}  // namespace blinkspot::host
