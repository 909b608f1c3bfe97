// output_file.hpp: checked writes for every file the host and the simulator write.
//
// "Bad input gets a clear error and loses nothing": a full disk, a quota or an I/O error must
// not leave a cut-off file behind an exit status of 0. Every step (open, write, flush, close)
// is checked; a failure throws std::runtime_error naming the file and the system's reason
// ("out/patterns.json: cannot write: No space left on device"). A whole-file write goes through
// OutputFile::Mode::replace: one that fails leaves no partial file and an earlier file of that
// name as it was, so no truncated file can be mistaken for a good one. Devices, FIFOs and
// sockets (/dev/null, /dev/stdout) are written directly and never replaced by a file; a symlink
// is kept and its target rewritten.
#pragma once

#include <cstddef>
#include <cstdio>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace blinkspot::host {

// Writes `size` bytes to `path` (created or replaced, OutputFile::Mode::replace).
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
//
// With Mode::replace a regular file (existing or new) is written under FILE.partial and renamed
// over FILE only by a close() that succeeds: a run that fails (a write error, an exception, no
// close()) removes FILE.partial and leaves an earlier FILE as it was. A symlink stays a symlink:
// the partial file is written beside the link's final target (also a dangling link's) and
// renamed onto that target. A path that exists and is not a regular file (after following
// symlinks: /dev/null, /dev/stdout, a FIFO, a socket, a terminal), or a symlink chain through
// /proc (/dev/stdout redirected to a file), is written directly, as in Mode::truncate: it is
// never replaced by a file.
class OutputFile {
 public:
  enum class Mode {
    truncate,  // open the path itself ("wb")
    replace,   // regular files: FILE.partial, renamed over FILE by close()
  };
  OutputFile() = default;
  // Opens `path` for writing ("wb"); throws naming the file.
  explicit OutputFile(const std::string& path);
  OutputFile(const std::string& path, Mode mode);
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
  void discard_temp() noexcept;
  std::FILE* f_ = nullptr;
  std::string path_;
  std::string temp_;    // Mode::replace on a regular file: the file written until close()
  std::string target_;  // ... and the name it is renamed to (path_ or its symlinks' target)
};

// Where Mode::replace writes `path`: the path itself, or the final target of the symlink(s) it
// names (also when that target does not exist yet); `path` itself when it exists and is not a
// regular file (such a path is written directly, *direct set to true).
std::string replace_target(const std::string& path, bool* direct);

// Creates the output directory `path` unless it is one already (not its parents). Throws
// "PATH: cannot create output directory: REASON" ("exists and is not a directory", or the
// system's reason) otherwise.
void make_output_dir(const std::string& path);

// "PATH: cannot write: REASON" for errno value `err` (0: "write error").
std::string write_error(const std::string& path, int err);

}  // namespace blinkspot::host
