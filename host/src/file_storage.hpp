// file_storage.hpp: opening an OpenCV FileStorage (YAML or JSON) for reading with errors that
// name the file, shared by the calibration and configuration readers.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace blinkspot::host::detail {

// Opens `path` for reading. Throws std::runtime_error naming the file: when it cannot be
// opened (with the system's reason), or when OpenCV cannot parse it as `what` (for example
// "OpenCV FileStorage file").
cv::FileStorage open_file_storage(const std::string& path, const std::string& what);

}  // namespace blinkspot::host::detail
