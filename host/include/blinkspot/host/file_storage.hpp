// file_storage.hpp: reading an OpenCV FileStorage (YAML or JSON) with errors that name the file,
// shared by the calibration, configuration and scene readers.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace blinkspot::host {

// Opens `path` for reading. Throws std::runtime_error naming the file: when it cannot be
// opened (with the system's reason), when OpenCV cannot parse it as `what` (for example
// "OpenCV FileStorage file"), or when a key repeats (check_unique_keys).
cv::FileStorage open_file_storage(const std::string& path, const std::string& what);

// Throws std::runtime_error "FILE: key 'a.b' appears twice" when any map under `root` holds a
// key more than once. OpenCV accepts such files and lookups return the first occurrence, so a
// repeated section or key would be silently ignored: a setting the user wrote would be lost.
void check_unique_keys(const cv::FileNode& root, const std::string& path);

}  // namespace blinkspot::host
