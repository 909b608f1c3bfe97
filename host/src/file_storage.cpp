#include "file_storage.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace blinkspot::host::detail {

cv::FileStorage open_file_storage(const std::string& path, const std::string& what) {
  // Checked first: OpenCV would also log its own error line for a missing file.
  if (std::FILE* probe = std::fopen(path.c_str(), "rb")) {
    std::fclose(probe);
  } else {
    throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  }
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": not a readable " + what + " (" + e.msg + ")");
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot open " + what);
  return fs;
}

}  // namespace blinkspot::host::detail
