#include "blinkspot/host/file_storage.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>
#include <stdexcept>

namespace blinkspot::host {

namespace {

void check_unique_keys_under(const cv::FileNode& node, const std::string& where,
                             const std::string& path) {
  if (node.isMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const cv::FileNode child = *it;
      const std::string key = where.empty() ? child.name() : where + "." + child.name();
      if (!seen.insert(child.name()).second)
        throw std::runtime_error(path + ": key '" + key + "' appears twice");
      check_unique_keys_under(child, key, path);
    }
  } else if (node.isSeq()) {
    std::size_t i = 0;
    for (auto it = node.begin(); it != node.end(); ++it, ++i)
      check_unique_keys_under(*it, where + "[" + std::to_string(i) + "]", path);
  }
}

}  // namespace

void check_unique_keys(const cv::FileNode& root, const std::string& path) {
  check_unique_keys_under(root, "", path);
}

cv::FileStorage open_file_storage(const std::string& path, const std::string& what) {
  // Checked first: OpenCV would also log its own error line for a missing file, and fail an
  // internal assertion ("buf in function 'open'") on a directory.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw std::runtime_error(path + ": is a directory, not a " + what);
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
  check_unique_keys(fs.root(), path);
  return fs;
}

}  // namespace blinkspot::host
