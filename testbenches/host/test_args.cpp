// The shared command-line parser (host/include/blinkspot/host/args.hpp).
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "blinkspot/host/args.hpp"

using namespace blinkspot::host;

namespace {

Args make_args() {
  Args a("test --out DIR", "test");
  a.option("out", "DIR", "output");
  a.option("k-f", "N", "a number");
  a.flag("quiet", "quiet");
  return a;
}

}  // namespace

TEST_CASE("args: an option whose value is missing does not swallow the next option") {
  Args a = make_args();
  REQUIRE_THROWS_AS(a.parse({"--out", "--quiet"}), UsageError);
  Args b = make_args();
  REQUIRE_THROWS_WITH(b.parse({"--out", "--quiet"}),
                      Catch::Contains("'--out' needs a value") && Catch::Contains("--quiet"));
  Args c = make_args();
  REQUIRE_THROWS_WITH(c.parse({"--out", "--k-f=3"}), Catch::Contains("'--out' needs a value"));
  Args d = make_args();
  REQUIRE_THROWS_WITH(d.parse({"--quiet", "--out"}), Catch::Contains("'--out' needs a value"));
}

TEST_CASE("args: '-' and negative numbers are values, and --name=VALUE takes VALUE as given") {
  Args a = make_args();
  a.parse({"--out", "-", "--k-f", "-3", "--quiet"});
  REQUIRE(a.get("out") == std::string("-"));
  REQUIRE(a.get_int("k-f") == -3);
  REQUIRE(a.has("quiet"));
  Args b = make_args();
  b.parse({"--out", "-x", "--k-f=-1"});
  REQUIRE(b.get("out") == std::string("-x"));
  REQUIRE(b.get_int("k-f") == -1);
  Args c = make_args();
  c.parse({"--out=--odd-name"});  // explicit: the user wrote it as the value
  REQUIRE(c.get("out") == std::string("--odd-name"));
}

TEST_CASE("args: is_option tells options from values") {
  REQUIRE(is_option("--out"));
  REQUIRE(is_option("--out=x"));
  REQUIRE(is_option("--"));
  REQUIRE_FALSE(is_option("-"));
  REQUIRE_FALSE(is_option("-3"));
  REQUIRE_FALSE(is_option("-0.5"));
  REQUIRE_FALSE(is_option("out"));
  REQUIRE_FALSE(is_option(""));
}
