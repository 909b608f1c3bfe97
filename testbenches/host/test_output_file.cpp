// Checked writes (output_file.hpp): a full disk is an error naming the file, never a silently
// cut-off file. /dev/full stands in for the full disk: every write to it fails with ENOSPC.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "blinkspot/host/calibration.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/host/output.hpp"
#include "blinkspot/host/output_file.hpp"
#include "blinkspot/host/patterns.hpp"

using namespace blinkspot::host;
namespace fs = std::filesystem;

namespace {

// A fresh folder; `full` names a file in it that is a symlink to /dev/full.
std::string work_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("blinkspot_output_file_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string full_file(const std::string& dir, const std::string& name) {
  const std::string p = dir + "/" + name;
  fs::create_symlink("/dev/full", p);
  return p;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

const auto kNoSpace = Catch::Contains("No space left on device");

}  // namespace

TEST_CASE("checked writes: a full disk is an error naming the file and the system's reason") {
  const std::string d = work_dir("basic");
  const std::string f = full_file(d, "x.bin");
  REQUIRE_THROWS_WITH(write_file(f, std::string(10, 'a')), Catch::Contains(f) && kNoSpace);
  const cv::Mat img(64, 64, CV_8UC1, cv::Scalar(7));
  const std::string png = full_file(d, "x.png");
  REQUIRE_THROWS_WITH(write_image_file(png, img), Catch::Contains(png) && kNoSpace);
  const std::string json = full_file(d, "x.json");
  REQUIRE_THROWS_WITH(write_file_storage(json, [](cv::FileStorage& s) { s << "a" << 1; }),
                      Catch::Contains(json) && kNoSpace);
  // Streamed: small writes sit in the buffer; close() reports the failed flush.
  const std::string csv = full_file(d, "x.csv");
  OutputFile o(csv);
  o.printf("%d\n", 1);
  REQUIRE_THROWS_WITH(o.close(), Catch::Contains(csv) && kNoSpace);
  fs::remove_all(d);
}

TEST_CASE("checked writes: good files are written whole; a missing folder is named") {
  const std::string d = work_dir("good");
  write_file(d + "/a.txt", "hello\n");
  REQUIRE(read_text(d + "/a.txt") == "hello\n");
  const cv::Mat img(8, 16, CV_8UC1, cv::Scalar(200));
  write_image_file(d + "/a.png", img);
  const cv::Mat back = cv::imread(d + "/a.png", cv::IMREAD_UNCHANGED);
  REQUIRE(back.size() == img.size());
  REQUIRE(cv::countNonZero(back != img) == 0);
  write_file_storage(d + "/a.json", [](cv::FileStorage& s) { s << "answer" << 42; });
  REQUIRE_THAT(read_text(d + "/a.json"), Catch::Contains("\"answer\": 42"));
  REQUIRE_THROWS_WITH(
      write_file(d + "/no/such/dir/a.txt", "x"),
      Catch::Contains("no/such/dir/a.txt") && Catch::Contains("No such file or directory"));
  REQUIRE_THROWS_WITH(write_image_file(d + "/noext", img), Catch::Contains("noext"));
  fs::remove_all(d);
}

TEST_CASE("point CSV, PLY, configuration and calibration on a full disk throw naming the file") {
  const std::string d = work_dir("writers");
  const std::string csv = full_file(d, "points.csv");
  {
    PointCsvWriter w(csv);
    FrameResult fr;
    REQUIRE_THROWS_WITH(w.close(), Catch::Contains(csv) && kNoSpace);
  }
  const std::string ply = full_file(d, "points.ply");
  REQUIRE_THROWS_WITH(write_ply(ply, {}), Catch::Contains(ply) && kNoSpace);
  const std::string yaml = full_file(d, "config.yaml");
  REQUIRE_THROWS_WITH(save_config(yaml, HostConfig()), Catch::Contains(yaml) && kNoSpace);
  const std::string calib = full_file(d, "calib.yaml");
  REQUIRE_THROWS_WITH(write_calibration(calib, Calibration()), Catch::Contains(calib) && kNoSpace);
  fs::remove_all(d);
}

TEST_CASE("pattern set on a full disk: the error names the file that failed, not the next") {
  const std::string d = work_dir("patterns");
  PatternParams p;
  p.spots_x = p.spots_y = 9;
  full_file(d, "pattern_03.png");
  REQUIRE_THROWS_WITH(write_pattern_set(d, p), Catch::Contains(d + "/pattern_03.png") && kNoSpace);
  fs::remove(d + "/pattern_03.png");
  full_file(d, "patterns.json");
  REQUIRE_THROWS_WITH(write_pattern_set(d, p), Catch::Contains(d + "/patterns.json") && kNoSpace);
  fs::remove(d + "/patterns.json");
  const auto files = write_pattern_set(d, p);
  REQUIRE(files.size() == 7);
  REQUIRE_THAT(read_text(d + "/patterns.json"), Catch::Contains("\"pattern_count\": 6"));
  fs::remove_all(d);
}
