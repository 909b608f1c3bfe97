#include "blinkspot/host/frame_source.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "blinkspot/host/output_file.hpp"

namespace blinkspot::host {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

std::string depth_text(int depth) {
  switch (depth) {
    case CV_8U:
      return "8-bit";
    case CV_8S:
      return "signed 8-bit";
    case CV_16U:
    case CV_16S:
      return "16-bit";
    case CV_32S:
      return "32-bit";
    case CV_32F:
      return "32-bit float";
    case CV_64F:
      return "64-bit float";
    default:
      return "non-8-bit";
  }
}

void check_same_size(const Frame& f, int width, int height) {
  if (f.width != width || f.height != height)
    throw FrameSourceError(f.origin + ": frame is " + size_text(f.width, f.height) +
                           " but the first frame is " + size_text(width, height) +
                           "; all frames of one run must have the same size");
}

class ImageSource final : public FrameSource {
 public:
  explicit ImageSource(std::vector<std::string> files) : files_(std::move(files)) {}
  bool next(Frame& f) override {
    if (pos_ >= files_.size()) return false;
    f = read_image(files_[pos_++]);
    if (pos_ == 1) {
      width_ = f.width;
      height_ = f.height;
    }
    check_same_size(f, width_, height_);
    return true;
  }
  std::size_t size() const override { return files_.size(); }

 private:
  std::vector<std::string> files_;
  std::size_t pos_ = 0;
  int width_ = 0;
  int height_ = 0;
};

class RawSource final : public FrameSource {
 public:
  RawSource(std::vector<std::string> files, int width, int height)
      : files_(std::move(files)), width_(width), height_(height) {
    const std::uintmax_t frame_bytes =
        static_cast<std::uintmax_t>(width) * static_cast<std::uintmax_t>(height);
    for (const std::string& f : files_) {
      std::error_code ec;
      const std::uintmax_t bytes = fs::file_size(f, ec);
      if (ec) throw FrameSourceError(f + ": cannot read: " + ec.message());
      if (bytes % frame_bytes != 0)
        throw FrameSourceError(
            f + ": " + std::to_string(bytes) + " bytes is not a whole number of " +
            size_text(width, height) + " frames (" + std::to_string(frame_bytes) +
            " bytes each): " + std::to_string(bytes / frame_bytes) + " frames and " +
            std::to_string(bytes % frame_bytes) + " bytes left over");
      counts_.push_back(static_cast<std::size_t>(bytes / frame_bytes));
      total_ += counts_.back();
    }
  }
  bool next(Frame& f) override {
    while (file_ < files_.size() && in_file_ >= counts_[file_]) {
      ++file_;
      in_file_ = 0;
      in_.close();
    }
    if (file_ >= files_.size()) return false;
    if (in_file_ == 0) {
      in_.open(files_[file_], std::ios::binary);
      if (!in_) throw FrameSourceError(files_[file_] + ": cannot open");
    }
    f.width = width_;
    f.height = height_;
    f.pixels.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
    in_.read(reinterpret_cast<char*>(f.pixels.data()),
             static_cast<std::streamsize>(f.pixels.size()));
    if (!in_)
      throw FrameSourceError(files_[file_] + ": read error at frame " + std::to_string(in_file_));
    f.origin = files_[file_] + " frame " + std::to_string(in_file_);
    ++in_file_;
    return true;
  }
  std::size_t size() const override { return total_; }

 private:
  std::vector<std::string> files_;
  std::vector<std::size_t> counts_;
  std::size_t total_ = 0;
  int width_;
  int height_;
  std::size_t file_ = 0;
  std::size_t in_file_ = 0;
  std::ifstream in_;
};

// Greyscale PGM (P2 plain, P5 binary) read here rather than by OpenCV, which would drop a
// second image of a multi-image file without a word, take P5 samples above maxval as they are
// and scale P2 samples to 0..255 (so the same picture would give different pixels in the two
// forms). Samples are taken as stored, in DN, like every other input: no scaling by maxval.
class PgmReader {
 public:
  PgmReader(const std::string& path, std::string bytes) : path_(path), b_(std::move(bytes)) {}

  // False when the file is no 8-bit greyscale PGM (maxval above 255: left to the caller's
  // depth check).
  bool read(Frame& f) {
    const bool plain = b_[1] == '2';
    pos_ = 2;
    const long w = header_number("width"), h = header_number("height");
    const long maxval = header_number("maxval");
    if (w < 1 || h < 1)
      fail("image size " + std::to_string(w) + "x" + std::to_string(h) + " is empty");
    if (maxval < 1 || maxval > 65535) fail("maxval " + std::to_string(maxval) + " is not 1..65535");
    if (maxval > 255) return false;
    constexpr long kMaxSide = 1 << 16;
    if (w > kMaxSide || h > kMaxSide)
      fail("image size " + std::to_string(w) + "x" + std::to_string(h) + " is too large");
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    f.width = static_cast<int>(w);
    f.height = static_cast<int>(h);
    f.pixels.resize(n);
    if (plain) {
      for (std::size_t i = 0; i < n; ++i) {
        skip_space();
        const std::size_t at = pos_;
        long v = 0;
        if (!number(v))
          fail("ends after " + std::to_string(i) + " of its " + std::to_string(n) + " pixels" +
               (at < b_.size() ? std::string(" (unexpected character)") : std::string()));
        check_sample(v, maxval, i, f.width);
        f.pixels[i] = static_cast<std::uint8_t>(v);
      }
    } else {
      // One whitespace character ends the header; the pixels follow.
      if (pos_ < b_.size() && !std::isspace(static_cast<unsigned char>(b_[pos_])))
        fail("header's maxval is not followed by whitespace");
      ++pos_;
      if (b_.size() < pos_ || b_.size() - pos_ < n)
        fail("is truncated: " + std::to_string(b_.size() > pos_ ? b_.size() - pos_ : 0) +
             " bytes of pixels, the " + std::to_string(w) + "x" + std::to_string(h) +
             " image needs " + std::to_string(n));
      for (std::size_t i = 0; i < n; ++i) {
        const auto v = static_cast<unsigned char>(b_[pos_ + i]);
        check_sample(v, maxval, i, f.width);
        f.pixels[i] = v;
      }
      pos_ += n;
    }
    // Anything after the image: a second image (Netpbm allows several per file), or garbage.
    skip_space();
    if (pos_ < b_.size()) {
      if (b_.size() - pos_ >= 2 && b_[pos_] == 'P' &&
          std::isdigit(static_cast<unsigned char>(b_[pos_ + 1])))
        fail("holds more than one image (the next starts at byte " + std::to_string(pos_) +
             "); only one image per file is read: split it into one file per frame (e.g. "
             "pamsplit) or convert it to a raw recording (--raw)");
      fail("has " + std::to_string(b_.size() - pos_) + " bytes after its " + std::to_string(w) +
           "x" + std::to_string(h) + " image");
    }
    return true;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw FrameSourceError(path_ + ": PGM file " + what);
  }
  void skip_space() {
    while (pos_ < b_.size() && std::isspace(static_cast<unsigned char>(b_[pos_]))) ++pos_;
  }
  bool number(long& v) {
    const std::size_t start = pos_;
    v = 0;
    while (pos_ < b_.size() && std::isdigit(static_cast<unsigned char>(b_[pos_])) &&
           pos_ - start < 9)
      v = v * 10 + (b_[pos_++] - '0');
    return pos_ > start &&
           (pos_ >= b_.size() || !std::isdigit(static_cast<unsigned char>(b_[pos_])));
  }
  long header_number(const char* what) {
    // Whitespace and '#' comments (to the end of the line) may separate the header's fields.
    while (true) {
      skip_space();
      if (pos_ < b_.size() && b_[pos_] == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
        continue;
      }
      break;
    }
    long v = 0;
    if (!number(v)) fail(std::string("header has no valid ") + what);
    return v;
  }
  void check_sample(long v, long maxval, std::size_t i, int width) const {
    if (v <= maxval) return;
    const std::size_t x = i % static_cast<std::size_t>(width),
                      y = i / static_cast<std::size_t>(width);
    fail("has pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") = " + std::to_string(v) +
         ", above its maxval " + std::to_string(maxval) + " (a corrupt or mislabelled file)");
  }

  std::string path_;
  std::string b_;
  std::size_t pos_ = 0;
};

// Reads `path` as a PGM when it starts with P2/P5; false (f untouched) otherwise.
bool read_pgm(const std::string& path, Frame& f) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;  // OpenCV reports it
  char magic[2] = {0, 0};
  in.read(magic, 2);
  if (in.gcount() != 2 || magic[0] != 'P' || (magic[1] != '2' && magic[1] != '5')) return false;
  in.seekg(0);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FrameSourceError(path + ": read error");
  PgmReader r(path, std::move(bytes));
  if (!r.read(f)) return false;
  f.origin = path;
  return true;
}

}  // namespace

const std::vector<std::string>& image_extensions() {
  static const std::vector<std::string> ext = {".pgm", ".pnm", ".png", ".tif", ".tiff", ".bmp"};
  return ext;
}

std::vector<std::string> expand_inputs(const std::vector<std::string>& inputs, bool raw) {
  std::vector<std::string> out;
  for (const std::string& in : inputs) {
    std::error_code ec;
    const fs::file_status st = fs::status(in, ec);
    if (ec || !fs::exists(st)) throw FrameSourceError(in + ": no such file or folder");
    if (!fs::is_directory(st)) {
      out.push_back(in);
      continue;
    }
    std::vector<std::string> files;
    for (const fs::directory_entry& e : fs::directory_iterator(in)) {
      if (!e.is_regular_file()) continue;
      const std::string name = e.path().filename().string();
      if (name.empty() || name[0] == '.') continue;
      const std::string ext = lower(e.path().extension().string());
      const auto& exts = image_extensions();
      if (!raw && std::find(exts.begin(), exts.end(), ext) == exts.end()) continue;
      files.push_back(e.path().string());
    }
    if (files.empty())
      throw FrameSourceError(in + ": folder has no " +
                             (raw ? std::string("files") : std::string("image files")));
    std::sort(files.begin(), files.end());
    out.insert(out.end(), files.begin(), files.end());
  }
  return out;
}

Frame read_image(const std::string& path) {
  {
    Frame f;
    if (read_pgm(path, f)) return f;
  }
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw FrameSourceError(path + ": cannot read image: " + e.what());
  }
  if (m.empty()) throw FrameSourceError(path + ": cannot read image (missing or not an image)");
  if (m.channels() != 1)
    throw FrameSourceError(path + ": image has " + std::to_string(m.channels()) +
                           " channels (colour or alpha); only 8-bit greyscale images are taken");
  if (m.depth() != CV_8U)
    throw FrameSourceError(path + ": image is " + depth_text(m.depth()) +
                           "; only 8-bit greyscale images are taken");
  Frame f;
  f.width = m.cols;
  f.height = m.rows;
  f.pixels.resize(static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.rows));
  for (int y = 0; y < m.rows; ++y)
    std::memcpy(f.pixels.data() + static_cast<std::size_t>(y) * m.cols, m.ptr(y),
                static_cast<std::size_t>(m.cols));
  f.origin = path;
  return f;
}

void write_image(const std::string& path, const Frame& f) {
  const cv::Mat m(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.pixels.data()));
  try {
    write_image_file(path, m);
  } catch (const std::runtime_error& e) {
    throw FrameSourceError(e.what());
  }
}

std::unique_ptr<FrameSource> open_images(const std::vector<std::string>& inputs) {
  return std::make_unique<ImageSource>(expand_inputs(inputs, false));
}

std::unique_ptr<FrameSource> open_raw(const std::vector<std::string>& inputs, int width,
                                      int height) {
  if (width <= 0 || height <= 0)
    throw FrameSourceError("raw frame size " + size_text(width, height) + " is not positive");
  return std::make_unique<RawSource>(expand_inputs(inputs, true), width, height);
}

void parse_size(const std::string& text, int& width, int& height) {
  const std::size_t x = text.find_first_of("xX");
  constexpr std::size_t kMaxDigits = 6;  // far beyond any frame size; keeps stoi in range
  auto number = [&](const std::string& s, int& v) {
    if (s.empty() || s.size() > kMaxDigits ||
        !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
      return false;
    v = std::stoi(s);
    return v > 0;
  };
  if (x == std::string::npos || !number(text.substr(0, x), width) ||
      !number(text.substr(x + 1), height))
    throw FrameSourceError("size '" + text + "' is not WIDTHxHEIGHT (e.g. 512x512)");
}

}  // namespace blinkspot::host
