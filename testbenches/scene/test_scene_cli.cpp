// `blinkspot render` and `blinkspot eval` end to end: the built binary on tiny runs (a few
// frames of the built-in cuboid): argument parsing, exit statuses, output files.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "../cli_run.hpp"

namespace {

const std::string kWork = SCENE_CLI_TEST_DIR;

// Runs `blinkspot ARGS` in the work folder; returns its exit status, stdout+stderr in `out`.
int run_cli(const std::string& args, std::string& out) {
  return blinkspot::test::run_command(BLINKSPOT_EXE, args, out, kWork);
}

using blinkspot::test::slurp;

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

std::string fresh_dir(const std::string& name) {
  const std::string d = kWork + "/" + name;
  std::system(("rm -rf '" + d + "'").c_str());
  return d;
}

}  // namespace

TEST_CASE("eval --detail-csv is one file for the whole run with method and speed columns") {
  const std::string csv = kWork + "/detail.csv";
  std::string out;
  REQUIRE(run_cli("eval --scene cuboid --frames 10 --methods msp,gs --speeds 0,0.2 --quiet "
                  "--detail-csv " +
                      csv,
                  out) == 0);
  const std::string c = slurp(csv);
  INFO(out << c.substr(0, 400));
  // The old columns in their order, method and speed appended.
  REQUIRE(c.rfind("frame,xi,eta,x_c,y_c,z,z_true,status,size,method,speed\n", 0) == 0);
  // Both speeds of MSP are there (the file was once reopened per run: only the last survived).
  CHECK(c.find(",msp,0\n") != std::string::npos);
  CHECK(c.find(",msp,0.2\n") != std::string::npos);
  // GS scores pixels, not spots: no rows (docs/scene.md).
  CHECK(c.find(",gs,") == std::string::npos);
}

TEST_CASE("render refuses a folder holding an earlier render, --overwrite removes only its files") {
  const std::string d = fresh_dir("render_twice");
  std::string out;
  REQUIRE(run_cli("render --scene cuboid --frames 3 --quiet --out " + d, out) == 0);
  REQUIRE(exists(d + "/frame_000002.png"));
  std::ofstream(d + "/notes.txt") << "mine\n";
  REQUIRE(run_cli("render --scene cuboid --frames 2 --quiet --out " + d, out) == 1);
  CHECK_THAT(out,
             Catch::Contains("already holds render outputs") && Catch::Contains("--overwrite"));
  CHECK(exists(d + "/frame_000002.png"));  // nothing touched
  REQUIRE(run_cli("render --scene cuboid --frames 2 --quiet --overwrite --out " + d, out) == 0);
  CHECK(exists(d + "/frame_000001.png"));
  CHECK(!exists(d + "/frame_000002.png"));  // the old third frame is gone
  CHECK(exists(d + "/notes.txt"));          // not render's: kept
  const std::string spots = slurp(d + "/spots.csv");
  CHECK(spots.find("\n2,") == std::string::npos);  // spots.csv of the new run only
}

TEST_CASE("render and eval: a flag missing its value is a usage error, --name=value works") {
  std::string out;
  fresh_dir("--quiet");
  CHECK(run_cli("render --scene cuboid --out --quiet --frames 2", out) == 2);
  CHECK_THAT(out, Catch::Contains("--out") && Catch::Contains("needs a value"));
  CHECK(!exists(kWork + "/--quiet"));
  CHECK(run_cli("eval --scene cuboid --frames 2 --methods msp --json --quiet", out) == 2);
  CHECK_THAT(out, Catch::Contains("--json") && Catch::Contains("needs a value"));
  CHECK_THAT(out, !Catch::Contains("msp "));  // nothing ran
  const std::string d = fresh_dir("render_eq");
  CHECK(run_cli("render --scene=cuboid --frames=1 --quiet --out=" + d, out) == 0);
  CHECK(exists(d + "/frame_000000.png"));
  CHECK(run_cli("eval --scene=cuboid --methods=msp --frames=2 --quiet", out) == 0);
  CHECK_THAT(out, Catch::Contains("msp "));
  CHECK(run_cli("render --help", out) == 0);
  CHECK_THAT(out, Catch::Contains("--overwrite") && Catch::Contains("--config"));
  CHECK(run_cli("eval --help", out) == 0);
  CHECK_THAT(out, Catch::Contains("--detail-csv") && Catch::Contains("--track-png"));
}

TEST_CASE("render and eval: bad option values exit 2, bad files exit 1") {
  std::string out;
  CHECK(run_cli("render --scene cuboid --out x --pattern xyz", out) == 2);
  CHECK_THAT(out, Catch::Contains("--pattern 'xyz'"));
  CHECK(run_cli("eval --scene cuboid --engine gpu", out) == 2);
  CHECK_THAT(out, Catch::Contains("--engine 'gpu'"));
  CHECK(run_cli("render --scene cuboid --out x --frobnicate", out) == 2);
  CHECK(run_cli("eval --scene cuboid --methods xyz", out) == 2);
  CHECK(run_cli("render --scene /nonexistent/scene.yaml --out x", out) == 1);
  CHECK(run_cli("eval --scene /nonexistent/scene.yaml", out) == 1);
}

TEST_CASE(
    "eval: BSP without a scored frame, --track-png without bsp, a plot without extension "
    "are usage errors before the run") {
  std::string out;
  CHECK(run_cli("eval --scene cuboid --frames 5 --methods bsp --quiet", out) == 2);
  CHECK_THAT(out, Catch::Contains("2Q") && Catch::Contains("--frames"));
  CHECK(run_cli("eval --scene cuboid --frames 5 --methods gs --quiet", out) == 2);
  CHECK_THAT(out, Catch::Contains("Gray-code cycle"));
  std::remove((kWork + "/t.png").c_str());
  CHECK(run_cli("eval --scene cuboid --frames 2 --methods msp --track-png t.png", out) == 2);
  CHECK_THAT(out, Catch::Contains("--track-png") && Catch::Contains("bsp"));
  CHECK(!exists(kWork + "/t.png"));
  CHECK(run_cli("eval --scene cuboid --frames 2 --methods msp --profile-png profile", out) == 2);
  CHECK_THAT(out, Catch::Contains("no file extension"));
  CHECK_THAT(out, !Catch::Contains("msp "));  // checked before the run
}

TEST_CASE("render and eval write no carriage-return progress bars into a log") {
  std::string out;
  const std::string d = fresh_dir("render_log");
  REQUIRE(run_cli("render --scene cuboid --frames 3 --out " + d, out) == 0);
  CHECK(out.find('\r') == std::string::npos);
  REQUIRE(run_cli("eval --scene cuboid --frames 3 --methods msp", out) == 0);
  CHECK(out.find('\r') == std::string::npos);
}
