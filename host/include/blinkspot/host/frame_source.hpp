// frame_source.hpp: 8-bit greyscale frames from image files, folders of images, or files of
// concatenated raw frames; used by `blinkspot extract`, the scene simulator and the evaluation.
//
// Errors (unreadable file, colour or 16-bit image, a raw file that is not a whole number of
// frames, frames of different sizes) throw FrameSourceError with a message naming the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace blinkspot::host {

class FrameSourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One frame: row-major 8-bit pixels, width * height bytes, no padding.
struct Frame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
  std::string origin;  // "file.png", or "frames.raw frame 3"
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame into `f` (its buffer is reused); false at the end.
  virtual bool next(Frame& f) = 0;
  // Number of frames the source will give.
  virtual std::size_t size() const = 0;
};

// File extensions taken from folders of images (lower case, with the dot).
const std::vector<std::string>& image_extensions();

// Expands `inputs`: a file stays as it is, a folder becomes its regular files in name order
// (for images, those with an image extension; for raw, every file not starting with '.').
// Throws FrameSourceError if an input does not exist or a folder has no usable file.
std::vector<std::string> expand_inputs(const std::vector<std::string>& inputs, bool raw);

// Reads one image as 8-bit greyscale. Colour, alpha or 16-bit images are rejected.
Frame read_image(const std::string& path);
// Writes an 8-bit greyscale image (the format from the extension: .pgm, .png, ...).
void write_image(const std::string& path, const Frame& f);

// Frames from image files and folders of them, in the order given (folders in name order).
// Every frame must have the size of the first one.
std::unique_ptr<FrameSource> open_images(const std::vector<std::string>& inputs);

// Frames of width x height bytes from raw files (and folders of them). Checks up front that
// each file holds a whole number of frames.
std::unique_ptr<FrameSource> open_raw(const std::vector<std::string>& inputs, int width,
                                      int height);

// Parses "WIDTHxHEIGHT" (both positive); throws FrameSourceError otherwise.
void parse_size(const std::string& text, int& width, int& height);

}  // namespace blinkspot::host
