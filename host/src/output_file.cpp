#include "blinkspot/host/output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace blinkspot::host {
namespace {

std::string extension_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Removes a partly written regular file (not a device, pipe or symlink target such as
// /dev/full or a terminal).
void remove_partial(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::unlink(path.c_str());
}

}  // namespace

std::string write_error(const std::string& path, int err) {
  return path + ": cannot write: " + (err ? std::strerror(err) : "write error");
}

OutputFile::OutputFile(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) throw std::runtime_error(write_error(path, errno));
}

OutputFile::~OutputFile() {
  if (f_) std::fclose(f_);
}

OutputFile::OutputFile(OutputFile&& o) noexcept : f_(o.f_), path_(std::move(o.path_)) {
  o.f_ = nullptr;
}

OutputFile& OutputFile::operator=(OutputFile&& o) noexcept {
  if (this != &o) {
    if (f_) std::fclose(f_);
    f_ = o.f_;
    path_ = std::move(o.path_);
    o.f_ = nullptr;
  }
  return *this;
}

void OutputFile::fail(int err) {
  if (f_) std::fclose(f_);
  f_ = nullptr;
  throw std::runtime_error(write_error(path_, err));
}

void OutputFile::write(const void* data, std::size_t size) {
  if (!f_) throw std::runtime_error(path_ + ": write after close");
  errno = 0;
  if (size != 0 && std::fwrite(data, 1, size, f_) != size) fail(errno);
}

void OutputFile::printf(const char* format, ...) {
  if (!f_) throw std::runtime_error(path_ + ": write after close");
  errno = 0;
  va_list ap;
  va_start(ap, format);
  const int n = std::vfprintf(f_, format, ap);
  va_end(ap);
  if (n < 0 || std::ferror(f_)) fail(errno);
}

void OutputFile::close() {
  if (!f_) return;
  errno = 0;
  if (std::fflush(f_) != 0 || std::ferror(f_)) fail(errno);
  std::FILE* f = f_;
  f_ = nullptr;
  errno = 0;
  if (std::fclose(f) != 0) throw std::runtime_error(write_error(path_, errno));
}

void write_file(const std::string& path, const void* data, std::size_t size) {
  try {
    OutputFile f(path);
    f.write(data, size);
    f.close();
  } catch (...) {
    remove_partial(path);
    throw;
  }
}

void write_file(const std::string& path, const std::string& bytes) {
  write_file(path, bytes.data(), bytes.size());
}

void write_image_file(const std::string& path, const cv::Mat& image,
                      const std::vector<int>& params) {
  const std::string ext = extension_of(path);
  if (ext.empty())
    throw std::runtime_error(path + ": cannot write image: no file extension to choose a format");
  std::vector<std::uint8_t> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(ext, image, bytes, params);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot encode image: " + e.msg);
  }
  if (!ok) throw std::runtime_error(path + ": cannot encode image as " + ext);
  write_file(path, bytes.data(), bytes.size());
}

void write_file_storage(const std::string& path, const std::function<void(cv::FileStorage&)>& fill,
                        int format) {
  if (format < 0) {
    const std::string ext = extension_of(path);
    format = ext == ".json"  ? cv::FileStorage::FORMAT_JSON
             : ext == ".xml" ? cv::FileStorage::FORMAT_XML
                             : cv::FileStorage::FORMAT_YAML;
  }
  std::string text;
  try {
    cv::FileStorage fs(".txt", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | format);
    if (!fs.isOpened()) throw std::runtime_error(path + ": cannot start writing");
    fill(fs);
    text = fs.releaseAndGetString();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write: " + e.msg);
  }
  write_file(path, text);
}

}  // namespace blinkspot::host
