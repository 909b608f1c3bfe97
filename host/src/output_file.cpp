#include "blinkspot/host/output_file.hpp"

#include <fcntl.h>
#include <limits.h>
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

// Symlinks followed before giving up (as the kernel's ELOOP limit).
constexpr int kMaxSymlinkHops = 40;

}  // namespace

std::string write_error(const std::string& path, int err) {
  return path + ": cannot write: " + (err ? std::strerror(err) : "write error");
}

std::string replace_target(const std::string& path, bool* direct) {
  if (direct) *direct = false;
  struct stat st {};
  // A device, FIFO, socket or directory, also behind symlinks (/dev/stdout): written in place.
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (direct) *direct = true;
    return path;
  }
  std::string p = path;
  for (int hop = 0; hop < kMaxSymlinkHops; ++hop) {
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    // /dev/stdout -> /proc/self/fd/1 -> an open file of the caller's: written in place (a
    // rename would leave the caller's descriptor on the old, unlinked file).
    if (p.rfind("/proc/", 0) == 0) break;
    char buf[PATH_MAX];
    const ssize_t n = ::readlink(p.c_str(), buf, sizeof buf);
    if (n <= 0 || static_cast<std::size_t>(n) >= sizeof buf) break;
    const std::string link(buf, static_cast<std::size_t>(n));
    const std::size_t slash = p.find_last_of('/');
    p = link[0] == '/' || slash == std::string::npos ? link : p.substr(0, slash + 1) + link;
  }
  // A symlink loop, an unreadable link or a /proc link: opening the path itself (it reports why).
  if (direct) *direct = true;
  return path;
}

void make_output_dir(const std::string& path) {
  const int made = ::mkdir(path.c_str(), 0777);
  const int err = errno;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return;
  const std::string why = made != 0 && err == EEXIST ? "exists and is not a directory"
                          : made != 0                ? std::strerror(err)
                                                     : "not a directory after mkdir";
  throw std::runtime_error(path + ": cannot create output directory: " + why);
}

OutputFile::OutputFile(const std::string& path) : OutputFile(path, Mode::truncate) {}

OutputFile::OutputFile(const std::string& path, Mode mode) : path_(path) {
  bool direct = true;
  const std::string target = mode == Mode::replace ? replace_target(path, &direct) : path;
  if (direct) {
    f_ = std::fopen(path.c_str(), "wb");
    if (!f_) throw std::runtime_error(write_error(path, errno));
    return;
  }
  struct stat st {};
  const bool existed = ::stat(target.c_str(), &st) == 0;
  const std::string temp = target + ".partial";
  // O_NOFOLLOW: a symlink left under the temporary name is not written through.
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) throw std::runtime_error(write_error(path, errno));
  if (existed) (void)::fchmod(fd, st.st_mode & 07777);  // the replaced file's permissions
  f_ = ::fdopen(fd, "wb");
  if (!f_) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    throw std::runtime_error(write_error(path, err));
  }
  temp_ = temp;
  target_ = target;
}

OutputFile::~OutputFile() {
  if (f_) std::fclose(f_);
  discard_temp();
}

OutputFile::OutputFile(OutputFile&& o) noexcept
    : f_(o.f_),
      path_(std::move(o.path_)),
      temp_(std::move(o.temp_)),
      target_(std::move(o.target_)) {
  o.f_ = nullptr;
  o.temp_.clear();
}

OutputFile& OutputFile::operator=(OutputFile&& o) noexcept {
  if (this != &o) {
    if (f_) std::fclose(f_);
    discard_temp();
    f_ = o.f_;
    path_ = std::move(o.path_);
    temp_ = std::move(o.temp_);
    target_ = std::move(o.target_);
    o.f_ = nullptr;
    o.temp_.clear();
  }
  return *this;
}

void OutputFile::discard_temp() noexcept {
  if (temp_.empty()) return;
  struct stat st {};
  if (::lstat(temp_.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::unlink(temp_.c_str());
  temp_.clear();
}

void OutputFile::fail(int err) {
  if (f_) std::fclose(f_);
  f_ = nullptr;
  discard_temp();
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
  if (std::fclose(f) != 0) {
    const int err = errno;
    discard_temp();
    throw std::runtime_error(write_error(path_, err));
  }
  if (temp_.empty()) return;
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    const int err = errno;
    discard_temp();
    throw std::runtime_error(path_ + ": cannot replace it: " + std::strerror(err));
  }
  temp_.clear();
}

void write_file(const std::string& path, const void* data, std::size_t size) {
  OutputFile f(path, OutputFile::Mode::replace);
  f.write(data, size);
  f.close();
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
