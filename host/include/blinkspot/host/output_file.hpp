// output_file.hpp: checked writes for every file the host and the simulator write.
//
// "Bad input gets a clear error and loses nothing": a full disk, a quota or an I/O error must
// not leave a cut-off file behind an exit status of 0. Every step (open, write, flush, close)
// is checked; a failure throws std::runtime_error naming the file and the system's reason
// ("out/patterns.json: cannot write: No space left on device"). A whole-file write that fails
// removes what it had written of a regular file, so no truncated file can be mistaken for a
// good one.
#pragma once

#include <cstddef>
#include <cstdio>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace blinkspot::host {

// Writes `size` bytes to `path` (created or truncated).
void write_file(const std::string& path, const void* data, std::size_t size);
void write_file(const std::string& path, const std::string& bytes);

// Encodes `image` in memory with cv::imencode (the format from the path's extension: .png,
// .pgm, ...; `params` as for cv::imwrite), then writes it with write_file. An image OpenCV
// cannot encode is an error naming the file too.
void write_image_file(const std::string& path, const cv::Mat& image,
                      const std::vector<int>& params = {});

// Fills an OpenCV FileStorage in memory and writes it with write_file. The format follows the
// path as cv::FileStorage would: .json -> JSON, .xml -> XML, anything else YAML; or give
// cv::FileStorage::FORMAT_JSON etc. as `format`.
void write_file_storage(const std::string& path, const std::function<void(cv::FileStorage&)>& fill,
                        int format = -1);

// A file written piece by piece (CSV rows, binary records). Each write is checked; close()
// flushes and closes and is checked. Not closing (an exception on the way) closes quietly.
class OutputFile {
 public:
  OutputFile() = default;
  // Opens `path` for writing ("wb"); throws naming the file.
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  OutputFile(OutputFile&& o) noexcept;
  OutputFile& operator=(OutputFile&& o) noexcept;

  void write(const void* data, std::size_t size);
  void write(const std::string& text) { write(text.data(), text.size()); }
  // printf-style; checked like write().
  void printf(const char* format, ...) __attribute__((format(printf, 2, 3)));
  void close();
  bool is_open() const { return f_ != nullptr; }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(int err);
  std::FILE* f_ = nullptr;
  std::string path_;
};

// "PATH: cannot write: REASON" for errno value `err` (0: "write error").
std::string write_error(const std::string& path, int err);

}  // namespace blinkspot::host
