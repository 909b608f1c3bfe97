// `blinkspot extract` end to end: the built binary on small generated files (PGM, PNG, raw),
// its CSV and records output against the fast path, and its error exits.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../cli_run.hpp"
#include "blinkspot/fast_path.hpp"
#include "blinkspot/record.hpp"

namespace fs = std::filesystem;
using namespace blinkspot;

namespace {

struct Result {
  int status = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A fresh folder per test case (CTest may run them in parallel).
std::string work_dir(const std::string& name) {
  const fs::path d = fs::path(EXTRACT_TEST_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

Result run(const std::string& dir, const std::string& args) {
  const std::string out = dir + "/stdout.bin", err = dir + "/stderr.txt";
  const std::string cmd = std::string("'") + BLINKSPOT_EXE + "' extract " + args + " >'" + out +
                          "' 2>'" + err + "' </dev/null";
  const int rc = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

// A frame with a few bright blobs.
cv::Mat spots(int w, int h, std::uint32_t seed) {
  std::mt19937 rng(seed);
  cv::Mat f(h, w, CV_8UC1);
  cv::randu(f, cv::Scalar(0), cv::Scalar(30));
  std::uniform_int_distribution<int> px(0, w - 1), py(0, h - 1), r(1, 5), v(60, 255);
  for (int k = 0; k < 6; ++k)
    cv::circle(f, cv::Point(px(rng), py(rng)), r(rng), cv::Scalar(v(rng)), cv::FILLED);
  return f;
}

Record fast_record(const cv::Mat& f, int theta_b, int theta_l, std::uint32_t index) {
  return fast::extract_frame(f.data, f.cols, f.rows, static_cast<std::ptrdiff_t>(f.step[0]),
                             theta_b, theta_l, index);
}

std::string csv_of(const std::vector<Record>& recs) {
  std::ostringstream s;
  s << "frame,m00,m10,m01,cell_x0,cell_y0,cell_x1,cell_y1\n";
  for (const Record& r : recs)
    for (const Region& g : r.regions)
      s << r.frame_index << ',' << g.m00 << ',' << g.m10 << ',' << g.m01 << ',' << g.cell_x0 << ','
        << g.cell_y0 << ',' << g.cell_x1 << ',' << g.cell_y1 << '\n';
  return s.str();
}

std::string bytes_of(const std::vector<Record>& recs) {
  std::vector<std::uint8_t> b;
  for (const Record& r : recs) append_bytes(b, serialize_words(r));
  return std::string(b.begin(), b.end());
}

void write_raw(const std::string& path, const std::vector<cv::Mat>& frames, std::size_t extra = 0) {
  std::ofstream o(path, std::ios::binary);
  for (const cv::Mat& f : frames)
    o.write(reinterpret_cast<const char*>(f.data), static_cast<std::streamsize>(f.total()));
  for (std::size_t i = 0; i < extra; ++i) o.put('\x7f');
}

}  // namespace

TEST_CASE("extract --format csv on a PGM: header and one line per region with exact values") {
  const std::string d = work_dir("csv_pgm");
  cv::Mat f(32, 64, CV_8UC1, cv::Scalar(0));
  f(cv::Rect(8, 8, 6, 4)).setTo(200);  // one region: cells (2,2)..(3,2)
  f.at<std::uint8_t>(31, 63) = 51;     // one pixel in the last cell
  REQUIRE(cv::imwrite(d + "/a.pgm", f));
  const Result r = run(d, "--format csv " + d + "/a.pgm");
  REQUIRE(r.status == 0);
  REQUIRE(r.out ==
          "frame,m00,m10,m01,cell_x0,cell_y0,cell_x1,cell_y1\n"
          "0,24,252,228,2,2,3,2\n"
          "0,1,63,31,15,7,15,7\n");
  REQUIRE(r.err.empty());
}

TEST_CASE("extract on a folder of PNGs takes them in name order and numbers frames from 0") {
  const std::string d = work_dir("png_folder");
  fs::create_directories(d + "/in");
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 3; ++k) frames.push_back(spots(96, 48, 10 + k));
  // Written out of order; name order is f0, f1, f2.
  REQUIRE(cv::imwrite(d + "/in/f2.png", frames[2]));
  REQUIRE(cv::imwrite(d + "/in/f0.png", frames[0]));
  REQUIRE(cv::imwrite(d + "/in/f1.png", frames[1]));
  std::ofstream(d + "/in/notes.txt") << "not an image\n";
  std::vector<Record> want;
  for (int k = 0; k < 3; ++k) want.push_back(fast_record(frames[k], 40, 2, k));
  const Result csv = run(d, "--theta-b 40 --theta-l 2 --format csv " + d + "/in");
  REQUIRE(csv.status == 0);
  REQUIRE(csv.out == csv_of(want));
  const Result rec = run(d, "--theta-b=40 --theta-l=2 --out " + d + "/r.bin " + d + "/in");
  REQUIRE(rec.status == 0);
  REQUIRE(rec.out.empty());
  REQUIRE(read_file(d + "/r.bin") == bytes_of(want));
}

TEST_CASE(
    "extract --format records writes the records as little-endian words, default thresholds") {
  const std::string d = work_dir("records");
  const cv::Mat f = spots(128, 64, 3);
  REQUIRE(cv::imwrite(d + "/x.pgm", f));
  const Result r = run(d, "--engine fast --format records --out - " + d + "/x.pgm");
  REQUIRE(r.status == 0);
  REQUIRE(r.out == bytes_of({fast_record(f, 50, 1, 0)}));
  // H3 holds theta_B 50 and theta_L 1.
  REQUIRE(static_cast<unsigned char>(r.out[13]) == 50);
  REQUIRE(static_cast<unsigned char>(r.out[14]) == 1);
}

TEST_CASE("extract --raw reads concatenated frames from several files") {
  const std::string d = work_dir("raw");
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 5; ++k) frames.push_back(spots(16, 8, 20 + k));
  write_raw(d + "/a.raw", {frames[0], frames[1], frames[2]});
  write_raw(d + "/b.raw", {frames[3], frames[4]});
  std::vector<Record> want;
  for (int k = 0; k < 5; ++k) want.push_back(fast_record(frames[k], 50, 1, k));
  const Result r = run(d, "--raw 16x8 --format csv " + d + "/a.raw " + d + "/b.raw");
  REQUIRE(r.status == 0);
  REQUIRE(r.out == csv_of(want));
  const Result e = run(d, "--raw 16x8 " + d + "/a.raw " + d + "/b.raw");
  REQUIRE(e.status == 0);
  REQUIRE(e.out == bytes_of(want));
}

TEST_CASE("extract --raw rejects a truncated file, saying how many bytes are left over") {
  const std::string d = work_dir("raw_trunc");
  write_raw(d + "/t.raw", {spots(16, 8, 1), spots(16, 8, 2)}, 5);
  const Result r = run(d, "--raw 16x8 " + d + "/t.raw");
  REQUIRE(r.status == 1);
  REQUIRE(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains("261 bytes") && Catch::Contains("5 bytes left over"));
}

TEST_CASE("extract rejects frame sizes that are not multiples of 4 or too large") {
  const std::string d = work_dir("bad_size");
  REQUIRE(cv::imwrite(d + "/w30.pgm", cv::Mat(20, 30, CV_8UC1, cv::Scalar(0))));
  Result r = run(d, d + "/w30.pgm");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("30x20") && Catch::Contains("width 30"));
  REQUIRE(cv::imwrite(d + "/h6.pgm", cv::Mat(6, 16, CV_8UC1, cv::Scalar(0))));
  r = run(d, d + "/h6.pgm");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("height 6"));
  REQUIRE(cv::imwrite(d + "/w12.pgm", cv::Mat(4, 12, CV_8UC1, cv::Scalar(0))));
  r = run(d, d + "/w12.pgm");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("width 12"));
  // A --raw size outside the limits is a bad argument (exit 2), named before any file is read:
  // not reported as a file that is not a whole number of frames.
  write_raw(d + "/big.raw", {cv::Mat(4, 2052, CV_8UC1, cv::Scalar(0))});
  r = run(d, "--raw 2052x4 " + d + "/big.raw");
  REQUIRE(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("width 2052") && Catch::Contains("16..2048"));
  write_raw(d + "/w30.raw", {cv::Mat(16, 30, CV_8UC1, cv::Scalar(0))});
  r = run(d, "--raw 30x16 " + d + "/w30.raw");
  REQUIRE(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("width 30") && !Catch::Contains("whole"));
}

TEST_CASE("extract rejects frames of different sizes in one run") {
  const std::string d = work_dir("mixed");
  REQUIRE(cv::imwrite(d + "/a.pgm", cv::Mat(16, 32, CV_8UC1, cv::Scalar(0))));
  REQUIRE(cv::imwrite(d + "/b.pgm", cv::Mat(16, 16, CV_8UC1, cv::Scalar(0))));
  const Result r = run(d, d + "/a.pgm " + d + "/b.pgm");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("same size") && Catch::Contains("b.pgm"));
}

TEST_CASE("extract rejects colour and 16-bit images with a clear message") {
  const std::string d = work_dir("not8bit");
  REQUIRE(cv::imwrite(d + "/c.png", cv::Mat(16, 16, CV_8UC3, cv::Scalar(1, 2, 3))));
  Result r = run(d, d + "/c.png");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("3 channels"));
  REQUIRE(cv::imwrite(d + "/w.png", cv::Mat(16, 16, CV_16UC1, cv::Scalar(1000))));
  r = run(d, d + "/w.png");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("16-bit"));
}

TEST_CASE("extract rejects a PGM file holding two images: only one image per file is read") {
  const std::string d = work_dir("pgm_two");
  const cv::Mat f = spots(16, 8, 3);
  std::string one = "P5\n16 8\n255\n";
  one.append(reinterpret_cast<const char*>(f.data), f.total());
  std::ofstream(d + "/two.pgm", std::ios::binary) << one << one;
  const Result r = run(d, "'" + d + "/two.pgm'");
  REQUIRE(r.status == 1);
  REQUIRE_THAT(r.err, Catch::Contains("two.pgm") && Catch::Contains("more than one image") &&
                          Catch::Contains("only one image per file"));
  REQUIRE(r.out.empty());
  // The same image alone is read, and garbage after it is an error too.
  std::ofstream(d + "/one.pgm", std::ios::binary) << one;
  REQUIRE(run(d, "--format csv '" + d + "/one.pgm'").status == 0);
  std::ofstream(d + "/tail.pgm", std::ios::binary) << one << "xyz";
  const Result t = run(d, "'" + d + "/tail.pgm'");
  REQUIRE(t.status == 1);
  REQUIRE_THAT(t.err, Catch::Contains("3 bytes after its 16x8 image"));
}

TEST_CASE("extract rejects PGM pixels above the file's maxval, binary and plain") {
  const std::string d = work_dir("pgm_maxval");
  std::string p5 = "P5\n16 4\n100\n";
  p5 += std::string(63, '\x10');
  p5 += '\xc8';  // 200 > 100
  std::ofstream(d + "/p5.pgm", std::ios::binary) << p5;
  const Result r = run(d, "'" + d + "/p5.pgm'");
  REQUIRE(r.status == 1);
  REQUIRE_THAT(r.err, Catch::Contains("p5.pgm") && Catch::Contains("pixel (15, 3) = 200") &&
                          Catch::Contains("maxval 100"));
  std::string p2 = "P2\n# plain\n16 4\n100\n";
  for (int i = 0; i < 64; ++i) p2 += i == 5 ? "200 " : "50 ";
  std::ofstream(d + "/p2.pgm") << p2;
  const Result q = run(d, "'" + d + "/p2.pgm'");
  REQUIRE(q.status == 1);
  REQUIRE_THAT(q.err, Catch::Contains("pixel (5, 0) = 200"));
  // Within maxval a plain PGM's samples are taken as stored (DN, not scaled to 255), the same
  // as the binary form of the same picture.
  cv::Mat f(4, 16, CV_8UC1, cv::Scalar(0));
  f(cv::Rect(4, 0, 3, 3)).setTo(90);
  std::string plain = "P2\n16 4\n100\n", binary = "P5\n16 4\n100\n";
  for (int i = 0; i < 64; ++i) plain += std::to_string(f.data[i]) + "\n";
  binary.append(reinterpret_cast<const char*>(f.data), f.total());
  std::ofstream(d + "/ok2.pgm") << plain;
  std::ofstream(d + "/ok5.pgm", std::ios::binary) << binary;
  const Result a = run(d, "--format csv '" + d + "/ok2.pgm'");
  const Result b = run(d, "--format csv '" + d + "/ok5.pgm'");
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  REQUIRE(a.out == csv_of({fast_record(f, 50, 1, 0)}));
  REQUIRE(b.out == a.out);
}

TEST_CASE("extract fails on missing or unreadable inputs and empty folders") {
  const std::string d = work_dir("missing");
  Result r = run(d, d + "/nope.pgm");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("nope.pgm"));
  std::ofstream(d + "/junk.pgm") << "this is not a PGM";
  r = run(d, d + "/junk.pgm");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("junk.pgm"));
  fs::create_directories(d + "/empty");
  r = run(d, d + "/empty");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("no image files"));
  std::ofstream(d + "/zero.raw").close();
  r = run(d, "--raw 16x4 " + d + "/zero.raw");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("no frames"));
}

TEST_CASE("extract rejects bad flags with exit status 2") {
  const std::string d = work_dir("flags");
  REQUIRE(cv::imwrite(d + "/a.pgm", cv::Mat(16, 16, CV_8UC1, cv::Scalar(0))));
  const std::string in = " " + d + "/a.pgm";
  for (const std::string& args :
       {std::string("--theta-b 256"), std::string("--theta-b -1"), std::string("--theta-b x"),
        std::string("--theta-l 0"), std::string("--theta-l 17"), std::string("--format xml"),
        std::string("--engine gpu"), std::string("--bogus"), std::string("--raw 16"),
        std::string("--raw 0x4"), std::string("--theta-l ' 3'"), std::string("--out"),
        std::string("--theta-b")}) {
    INFO(args);
    const Result r = run(d, args + (args == "--out" || args == "--theta-b" ? "" : in));
    REQUIRE(r.status == 2);
    REQUIRE(r.out.empty());
    REQUIRE_FALSE(r.err.empty());
  }
  const Result none = run(d, "");
  REQUIRE(none.status == 2);
  CHECK_THAT(none.err, Catch::Contains("no INPUT"));
}

TEST_CASE("extract --help prints the usage and exits 0") {
  const std::string d = work_dir("help");
  const Result r = run(d, "--help");
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("--engine fast|model|rtl") && Catch::Contains("--raw"));
}

TEST_CASE("extract --engine model and rtl give the fast path's bytes, or say they are not built") {
  const std::string d = work_dir("engines");
  std::vector<cv::Mat> frames;
  std::vector<Record> recs;
  for (int k = 0; k < 4; ++k) {
    frames.push_back(spots(96, 48, 30 + k));
    recs.push_back(fast_record(frames.back(), 45, 2, k));
  }
  write_raw(d + "/a.raw", frames);
  const std::string want = bytes_of(recs);
  for (const std::string engine : {"model", "rtl"}) {
    INFO(engine);
    const Result r =
        run(d, "--engine " + engine + " --theta-b 45 --theta-l 2 --raw 96x48 " + d + "/a.raw");
#if defined(HAVE_BLINKSPOT_MODEL_ENGINE)
    const bool model_built = true;
#else
    const bool model_built = false;
#endif
#if defined(HAVE_BLINKSPOT_RTL_ENGINE)
    const bool rtl_built = true;
#else
    const bool rtl_built = false;
#endif
    if (engine == "model" ? model_built : rtl_built) {
      REQUIRE(r.status == 0);
      REQUIRE(r.out == want);
    } else {
      REQUIRE(r.status == 1);
      CHECK_THAT(r.err, Catch::Contains("not built"));
    }
  }
}

TEST_CASE("extract takes theta_b and theta_l from --config, and the command line wins over it") {
  const std::string d = work_dir("config");
  const cv::Mat f = spots(96, 48, 7);
  REQUIRE(cv::imwrite(d + "/a.png", f));
  std::ofstream(d + "/c.yaml") << "%YAML:1.0\npipeline:\n  theta_b: 90\n  theta_l: 3\n";
  Result r = run(d, "--config " + d + "/c.yaml " + d + "/a.png");
  REQUIRE(r.status == 0);
  REQUIRE(r.out == bytes_of({fast_record(f, 90, 3, 0)}));
  r = run(d, "--theta-l 2 --config=" + d + "/c.yaml " + d + "/a.png");
  REQUIRE(r.status == 0);
  REQUIRE(r.out == bytes_of({fast_record(f, 90, 2, 0)}));
  r = run(d, "--config " + d + "/c.yaml --theta-b 40 " + d + "/a.png");
  REQUIRE(r.status == 0);
  REQUIRE(r.out == bytes_of({fast_record(f, 40, 3, 0)}));
  // The whole file is checked: a bad key anywhere, or a missing file, stops the run (exit 1).
  std::ofstream(d + "/bad.yaml") << "%YAML:1.0\ntracking:\n  theta_dd: 3\n";
  r = run(d, "--config " + d + "/bad.yaml " + d + "/a.png");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("theta_dd"));
  REQUIRE(r.out.empty());
  r = run(d, "--config " + d + "/missing.yaml " + d + "/a.png");
  REQUIRE(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("missing.yaml"));
}

TEST_CASE("a failed extract run leaves no partial --out file and keeps the earlier output") {
  const std::string d = work_dir("partial");
  const cv::Mat f = spots(96, 48, 3);
  REQUIRE(cv::imwrite(d + "/a.png", f));
  REQUIRE(cv::imwrite(d + "/b.png", cv::Mat(48, 30, CV_8UC1, cv::Scalar(0))));  // bad width
  Result r = run(d, "--out " + d + "/o.bin " + d + "/a.png");
  REQUIRE(r.status == 0);
  const std::string good = read_file(d + "/o.bin");
  REQUIRE(good == bytes_of({fast_record(f, 50, 1, 0)}));
  r = run(d, "--out " + d + "/o.bin " + d + "/a.png " + d + "/b.png");
  REQUIRE(r.status == 1);
  CHECK(read_file(d + "/o.bin") == good);
  CHECK_FALSE(fs::exists(d + "/o.bin.partial"));
  r = run(d, "--out " + d + "/new.bin " + d + "/a.png " + d + "/b.png");
  REQUIRE(r.status == 1);
  CHECK_FALSE(fs::exists(d + "/new.bin"));
  CHECK_FALSE(fs::exists(d + "/new.bin.partial"));
}

using blinkspot::test::kind_of;

TEST_CASE("extract --out a symlink keeps the link and replaces its target's contents") {
  const std::string d = work_dir("symlink");
  const cv::Mat f = spots(96, 48, 5);
  REQUIRE(cv::imwrite(d + "/a.png", f));
  { std::ofstream(d + "/target.bin") << "old"; }
  fs::create_symlink("target.bin", d + "/link.bin");
  fs::create_symlink("sub/new.bin", d + "/dangling.bin");
  fs::create_directories(d + "/sub");
  Result r = run(d, "--out " + d + "/link.bin " + d + "/a.png");
  REQUIRE(r.status == 0);
  CHECK(kind_of(d + "/link.bin") == 'l');
  CHECK(read_file(d + "/target.bin") == bytes_of({fast_record(f, 50, 1, 0)}));
  r = run(d, "--out " + d + "/dangling.bin " + d + "/a.png");
  REQUIRE(r.status == 0);
  CHECK(kind_of(d + "/dangling.bin") == 'l');
  CHECK(read_file(d + "/sub/new.bin") == bytes_of({fast_record(f, 50, 1, 0)}));
  CHECK(kind_of(d + "/link.bin.partial") == '-');
  CHECK(kind_of(d + "/target.bin.partial") == '-');
}

TEST_CASE("extract --out a FIFO writes into it, and --out /dev/null leaves a character device") {
  const std::string d = work_dir("fifo");
  const cv::Mat f = spots(96, 48, 6);
  REQUIRE(cv::imwrite(d + "/a.png", f));
  const std::string fifo = d + "/out.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // A non-blocking reader: extract's open does not wait for one, and its few hundred bytes fit
  // the pipe's buffer, so a regression fails here instead of hanging.
  const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  REQUIRE(fd >= 0);
  Result r = run(d, "--out " + fifo + " " + d + "/a.png");
  std::string got(4096, '\0');
  const ssize_t n = ::read(fd, &got[0], got.size());
  ::close(fd);
  got.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  REQUIRE(r.status == 0);
  REQUIRE(kind_of(fifo) == 'p');  // not replaced by a regular file
  REQUIRE(got == bytes_of({fast_record(f, 50, 1, 0)}));
  CHECK(kind_of(fifo + ".partial") == '-');
  // Only now that a FIFO is known to be written in place: the real /dev/null (scripts/demo.sh).
  REQUIRE(kind_of("/dev/null") == 'c');
  r = run(d, "--out /dev/null " + d + "/a.png");
  CHECK(r.status == 0);
  CHECK(kind_of("/dev/null") == 'c');
  CHECK(kind_of("/dev/null.partial") == '-');
}

TEST_CASE("extract: an option with its value missing does not take the next option as it") {
  const std::string d = work_dir("missing_value");
  REQUIRE(cv::imwrite(d + "/a.png", spots(96, 48, 7)));
  const Result r = run(d, "--out --format csv " + d + "/a.png");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--out needs a value"));
  CHECK_FALSE(fs::exists("--format"));
}

TEST_CASE("extract --help names every image format the reader takes") {
  const Result r = run(work_dir("help"), "--help");
  REQUIRE(r.status == 0);
  for (const char* f : {"PGM", "PNG", "TIFF", "BMP"}) CHECK_THAT(r.out, Catch::Contains(f));
}

TEST_CASE("extract --out /dev/stdout into a file writes that file, not a new one renamed over it") {
  const std::string d = work_dir("devstdout");
  const cv::Mat f = spots(96, 48, 8);
  REQUIRE(cv::imwrite(d + "/a.png", f));
  const std::string o = d + "/o.bin";
  { std::ofstream(o) << "old"; }
  struct stat before {};
  REQUIRE(::stat(o.c_str(), &before) == 0);
  // /dev/stdout -> /proc/self/fd/1 -> o.bin: the caller's open file is written in place (a
  // rename would leave the shell's descriptor on an unlinked file).
  const std::string cmd = std::string("'") + BLINKSPOT_EXE + "' extract --out /dev/stdout '" + d +
                          "/a.png' > '" + o + "' 2>/dev/null";
  REQUIRE(std::system(cmd.c_str()) == 0);
  struct stat after {};
  REQUIRE(::stat(o.c_str(), &after) == 0);
  CHECK(after.st_ino == before.st_ino);
  CHECK(read_file(o) == bytes_of({fast_record(f, 50, 1, 0)}));
  CHECK(kind_of(o + ".partial") == '-');
}
