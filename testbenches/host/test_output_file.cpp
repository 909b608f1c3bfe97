// Checked writes (output_file.hpp): a full disk is an error naming the file, never a silently
// cut-off file. /dev/full stands in for the full disk: every write to it fails with ENOSPC.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "../cli_run.hpp"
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

TEST_CASE("checked writes: good files are written whole, a missing folder is named") {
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

using blinkspot::test::kind_of;

TEST_CASE("replacing writes: a symlink is kept and its target rewritten, also a dangling one") {
  const std::string d = work_dir("symlink");
  write_file(d + "/target.csv", "old\n");
  fs::create_symlink("target.csv", d + "/link.csv");  // relative, as `ln -s` makes them
  write_file(d + "/link.csv", "new\n");
  CHECK(kind_of(d + "/link.csv") == 'l');
  CHECK(read_text(d + "/target.csv") == "new\n");
  OutputFile o(d + "/link.csv", OutputFile::Mode::replace);
  o.write("streamed\n");
  o.close();
  CHECK(kind_of(d + "/link.csv") == 'l');
  CHECK(read_text(d + "/target.csv") == "streamed\n");
  // A chain, and a dangling link: the final target is created, the links stay.
  fs::create_directories(d + "/sub");
  fs::create_symlink("sub/next", d + "/chain");
  fs::create_symlink(d + "/sub/final.bin", d + "/sub/next");
  write_file(d + "/chain", "x");
  CHECK(kind_of(d + "/chain") == 'l');
  CHECK(kind_of(d + "/sub/next") == 'l');
  CHECK(read_text(d + "/sub/final.bin") == "x");
  CHECK(replace_target(d + "/chain", nullptr) == d + "/sub/final.bin");
  for (const auto& e : fs::recursive_directory_iterator(d))
    CHECK(e.path().extension() != ".partial");
  fs::remove_all(d);
}

TEST_CASE("replacing writes: a failed or unclosed write keeps the earlier file, no .partial") {
  const std::string d = work_dir("keep");
  const std::string p = d + "/points.csv";
  write_file(p, "good\n");
  ::chmod(p.c_str(), 0640);
  {
    OutputFile o(p, OutputFile::Mode::replace);
    o.write("half a run");
    CHECK(read_text(p) == "good\n");  // not replaced while being written
    CHECK(kind_of(p + ".partial") == 'f');
  }  // destroyed unclosed: a failed run
  CHECK(read_text(p) == "good\n");
  CHECK(kind_of(p + ".partial") == '-');
  { PointCsvWriter w(p); }
  CHECK(read_text(p) == "good\n");
  write_file(p, "better\n");
  CHECK(read_text(p) == "better\n");
  struct stat st {};
  REQUIRE(::stat(p.c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0640);  // the replaced file's permissions are kept
  fs::remove_all(d);
}

TEST_CASE("replacing writes: a FIFO is written directly and stays a FIFO") {
  const std::string d = work_dir("fifo");
  const std::string p = d + "/out.fifo";
  REQUIRE(::mkfifo(p.c_str(), 0600) == 0);
  // A reader that does not block: the writer's open then does not block either, and the few
  // bytes fit the pipe's buffer, so no thread is needed and a regression cannot hang.
  const int fd = ::open(p.c_str(), O_RDONLY | O_NONBLOCK);
  REQUIRE(fd >= 0);
  bool direct = false;
  CHECK(replace_target(p, &direct) == p);
  CHECK(direct);
  write_file(p, "abc");
  OutputFile o(p, OutputFile::Mode::replace);
  o.write("def");
  o.close();
  char buf[16] = {};
  const ssize_t n = ::read(fd, buf, sizeof buf);
  ::close(fd);
  CHECK(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0) == "abcdef");
  CHECK(kind_of(p) == 'p');
  CHECK(kind_of(p + ".partial") == '-');
  // Behind a symlink (as /dev/stdout is): written through, both kept.
  fs::create_symlink(p, d + "/link");
  const int fd2 = ::open(p.c_str(), O_RDONLY | O_NONBLOCK);
  REQUIRE(fd2 >= 0);
  write_file(d + "/link", "ghi");
  const ssize_t n2 = ::read(fd2, buf, sizeof buf);
  ::close(fd2);
  CHECK(std::string(buf, n2 > 0 ? static_cast<std::size_t>(n2) : 0) == "ghi");
  CHECK(kind_of(d + "/link") == 'l');
  CHECK(kind_of(p) == 'p');
  fs::remove_all(d);
}

TEST_CASE("replacing writes: /dev/null stays a character device") {
  REQUIRE(kind_of("/dev/null") == 'c');
  // The destructive cases are above on a FIFO of our own; here only after the code path is
  // known to write directly, so a regression cannot replace the machine's /dev/null.
  bool direct = false;
  REQUIRE(replace_target("/dev/null", &direct) == "/dev/null");
  REQUIRE(direct);
  write_file("/dev/null", "nothing\n");
  OutputFile o("/dev/null", OutputFile::Mode::replace);
  o.write("nothing\n");
  o.close();
  CHECK(kind_of("/dev/null") == 'c');
  CHECK(kind_of("/dev/null.partial") == '-');
}

TEST_CASE("output directories: an existing file is named with the reason") {
  const std::string d = work_dir("dirs");
  write_file(d + "/README.md", "x");
  REQUIRE_THROWS_WITH(make_output_dir(d + "/README.md"),
                      Catch::Contains(d + "/README.md: cannot create output directory: exists "
                                          "and is not a directory"));
  REQUIRE_THROWS_WITH(make_output_dir(d + "/no/such"),
                      Catch::Contains("No such file or directory"));
  make_output_dir(d + "/new");
  make_output_dir(d + "/new");  // already one: fine
  CHECK(fs::is_directory(d + "/new"));
  fs::remove_all(d);
}

TEST_CASE("configuration and calibration: a directory is named as one, not an OpenCV assertion") {
  const std::string d = work_dir("storage_dir");
  REQUIRE_THROWS_WITH(load_config(d), Catch::Contains(d + ": is a directory") &&
                                          !Catch::Contains("215") && !Catch::Contains("buf"));
  REQUIRE_THROWS_WITH(read_calibration(d), Catch::Contains(d + ": is a directory"));
  fs::remove_all(d);
}
