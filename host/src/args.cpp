#include "blinkspot/host/args.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace blinkspot::host {

int parse_int(const std::string& flag, const std::string& value, int lo, int hi) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  // (std::stoi skips leading white space; a value with any is refused like other stray text)
  const bool spaced = !value.empty() && std::isspace(static_cast<unsigned char>(value.front()));
  if (value.empty() || spaced || used != value.size() || n < lo || n > hi)
    throw UsageError(flag + " '" + value + "' is not an integer in " + std::to_string(lo) + ".." +
                     std::to_string(hi));
  return n;
}

double parse_number(const std::string& flag, const std::string& value, double lo, double hi) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  // A lower bound of the smallest positive double means "above 0"; %g keeps the bounds short
  // (1e+06, not 1000000.000000).
  auto g = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  const std::string range = lo > 0 && lo <= std::numeric_limits<double>::min()
                                ? "above 0 and at most " + g(hi)
                                : "in " + g(lo) + ".." + g(hi);
  const bool spaced = !value.empty() && std::isspace(static_cast<unsigned char>(value.front()));
  if (value.empty() || spaced || used != value.size() || !std::isfinite(x))
    throw UsageError(flag + " '" + value + "' is not a number (expected a number " + range + ")");
  if (x < lo || x > hi)
    throw UsageError(flag + " '" + value + "' is out of range: must be a number " + range);
  return x;
}

bool is_option(const std::string& arg) { return arg.size() >= 2 && arg.compare(0, 2, "--") == 0; }

Args::Args(std::string usage, std::string description)
    : usage_(std::move(usage)), description_(std::move(description)) {
  flag("help", "show this help and exit");
}

void Args::option(const std::string& name, const std::string& metavar, const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{metavar, help};
}

void Args::flag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{"", help};
}

void Args::parse(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h") {
      values_["help"] = "";
      continue;
    }
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "'");
    std::string name = a.substr(2), value;
    bool inline_value = false;
    const auto eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    const auto it = specs_.find(name);
    if (it == specs_.end()) throw UsageError("unknown option '--" + name + "'");
    if (it->second.metavar.empty()) {
      if (inline_value) throw UsageError("option '--" + name + "' takes no value");
    } else if (!inline_value) {
      if (i + 1 >= args.size() || is_option(args[i + 1]))
        throw UsageError("option '--" + name + "' needs a value" +
                         (i + 1 < args.size() ? " ('" + args[i + 1] + "' is an option)" : ""));
      value = args[++i];
    }
    values_[name] = value;
  }
}

std::string Args::help() const {
  std::string s = "usage: " + usage_ + "\n\n" + description_ + "\n\noptions:\n";
  for (const std::string& name : order_) {
    const Spec& sp = specs_.at(name);
    std::string left = "  --" + name + (sp.metavar.empty() ? "" : " " + sp.metavar);
    if (left.size() < 26)
      left.resize(26, ' ');
    else
      left += "\n" + std::string(26, ' ');
    s += left + sp.help + "\n";
  }
  return s;
}

std::optional<std::string> Args::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::require(const std::string& name) const {
  const auto v = get(name);
  if (!v || v->empty()) throw UsageError("missing required option '--" + name + "'");
  return *v;
}

std::optional<int> Args::get_int(const std::string& name) const {
  const auto v = get(name);
  if (!v) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long x = std::strtol(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || errno != 0 || x < -1000000000L || x > 1000000000L)
    throw UsageError("option '--" + name + "' needs an integer, got '" + *v + "'");
  return static_cast<int>(x);
}

std::optional<double> Args::get_double(const std::string& name) const {
  const auto v = get(name);
  if (!v) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || errno != 0 || !std::isfinite(x))
    throw UsageError("option '--" + name + "' needs a number, got '" + *v + "'");
  return x;
}

std::optional<std::pair<int, int>> Args::get_pair(const std::string& name) const {
  const auto v = get(name);
  if (!v) return std::nullopt;
  const auto sep = v->find_first_of("x,");
  auto bad = [&]() {
    return UsageError("option '--" + name + "' needs two integers as AxB or A,B, got '" + *v + "'");
  };
  if (sep == std::string::npos) throw bad();
  const std::string a = v->substr(0, sep), b = v->substr(sep + 1);
  char* e1 = nullptr;
  char* e2 = nullptr;
  const long x = std::strtol(a.c_str(), &e1, 10);
  const long y = std::strtol(b.c_str(), &e2, 10);
  if (a.empty() || b.empty() || *e1 != '\0' || *e2 != '\0' || std::labs(x) > 1000000 ||
      std::labs(y) > 1000000)
    throw bad();
  return std::make_pair(static_cast<int>(x), static_cast<int>(y));
}

}  // namespace blinkspot::host
