#include "blinkspot/host/patterns.hpp"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "blinkspot/host/output_file.hpp"

namespace blinkspot::host {
namespace {

int popcount(std::uint32_t v) {
  int n = 0;
  for (; v; v &= v - 1) ++n;
  return n;
}

std::string spot_name(int xi, int eta) {
  std::ostringstream s;
  s << "(" << xi << ", " << eta << ")";
  return s.str();
}

}  // namespace

int id_bits(int spots_y) {
  int bits = 0;
  while ((1 << bits) < spots_y) ++bits;
  return bits;
}

int pattern_count(const PatternParams& p) { return id_bits(p.spots_y) + 2; }

std::uint32_t gray_encode(std::uint32_t value) { return value ^ (value >> 1); }

std::uint32_t gray_decode(std::uint32_t gray) {
  std::uint32_t v = gray;
  for (std::uint32_t shift = 1; shift < 32; shift <<= 1) v ^= v >> shift;
  return v;
}

std::uint32_t odd_inversion_mask(int bits) {
  const std::uint32_t all = bits >= 32 ? ~0u : ((1u << bits) - 1u);
  // The mask must decode (as a Gray word) to an even number: then a row and its inverted
  // partner share their parity and no odd row's word equals an even row's word. All ones does
  // that for even n only; dropping the LSB restores it for odd n (docs/host.md, P2).
  return (bits % 2 == 0) ? all : (all & ~1u);
}

std::uint32_t blink_word(int eta, int bits) {
  const std::uint32_t g = gray_encode(static_cast<std::uint32_t>(eta));
  return (eta % 2 == 0) ? g : (g ^ odd_inversion_mask(bits));
}

int decode_blink_word(std::uint32_t word, int bits, int spots_y) {
  if (bits < 32 && (word >> bits) != 0) return -1;
  // The mask has an even number of ones, so the word keeps the parity of the Gray code's
  // popcount, which is the parity of the row itself.
  const bool odd = popcount(word) % 2 == 1;
  const std::uint32_t g = odd ? (word ^ odd_inversion_mask(bits)) : word;
  const std::uint32_t eta = gray_decode(g);
  if ((eta % 2 == 1) != odd || eta >= static_cast<std::uint32_t>(spots_y)) return -1;
  return static_cast<int>(eta);
}

int blink_state(const PatternParams& p, int pattern, int eta) {
  const int q = pattern_count(p);
  if (pattern <= 0) return 0;
  if (pattern >= q - 1) return 1;
  const int bits = q - 2;
  // Pattern 1 carries the most significant bit (Eq. 4.19: weight 2^(Q-2-τ)).
  return static_cast<int>((blink_word(eta, bits) >> (bits - pattern)) & 1u);
}

int spot_half_size(const PatternParams& p, int pattern, int eta) {
  return (p.w_large - p.w_small) * blink_state(p, pattern, eta) + p.w_small;
}

cv::Point first_spot_center(const PatternParams& p) {
  const int span_x = (p.spots_x - 1) * p.pitch_x();
  const int span_y = (p.spots_y - 1) * p.pitch_y();
  return {p.first_x ? *p.first_x : (p.projector_width - 1 - span_x) / 2,
          p.first_y ? *p.first_y : (p.projector_height - 1 - span_y) / 2};
}

cv::Point2d spot_center(const PatternParams& p, int xi, int eta) {
  const cv::Point o = first_spot_center(p);
  return {static_cast<double>(o.x + p.pitch_x() * xi),
          static_cast<double>(o.y + p.pitch_y() * eta)};
}

void validate(const PatternParams& p) {
  auto fail = [](const std::string& m) { throw std::invalid_argument(m); };
  if (p.spots_x < 1 || p.spots_x > kMaxSpotsPerAxis)
    fail("L_X (spots_x) = " + std::to_string(p.spots_x) + " is outside 1.." +
         std::to_string(kMaxSpotsPerAxis));
  if (p.spots_y < 1 || p.spots_y > kMaxSpotsPerAxis)
    fail("L_Y (spots_y) = " + std::to_string(p.spots_y) + " is outside 1.." +
         std::to_string(kMaxSpotsPerAxis));
  if (p.w_small < 0) fail("w_S (w_small) = " + std::to_string(p.w_small) + " is negative");
  if (p.w_large <= p.w_small)
    fail("w_L (w_large) = " + std::to_string(p.w_large) +
         " must exceed w_S (w_small) = " + std::to_string(p.w_small) + ", or no spot would blink");
  if (p.projector_width < 1 || p.projector_height < 1)
    fail("projector size " + std::to_string(p.projector_width) + "x" +
         std::to_string(p.projector_height) + " is empty");
  if (p.projector_width > kMaxProjectorSide || p.projector_height > kMaxProjectorSide)
    fail("projector size " + std::to_string(p.projector_width) + "x" +
         std::to_string(p.projector_height) + " is too large: each side must be at most " +
         std::to_string(kMaxProjectorSide) + " pixels");
  // Two large spots whose edges touch are one region to the camera's 4-connected labeler,
  // so at least one dark projector pixel must separate them.
  if (p.spots_x > 1 && p.interval_x < 1)
    fail("spots " + spot_name(0, 0) + " and " + spot_name(1, 0) +
         " would overlap: D_Xp (interval_x) = " + std::to_string(p.interval_x) +
         " leaves no dark pixel between large spots (centre pitch " + std::to_string(p.pitch_x()) +
         " < edge 2 w_L + 1 + 1 = " + std::to_string(2 * p.w_large + 2) + ")");
  if (p.spots_y > 1 && p.interval_y < 1)
    fail("spots " + spot_name(0, 0) + " and " + spot_name(0, 1) +
         " would overlap: D_Yp (interval_y) = " + std::to_string(p.interval_y) +
         " leaves no dark pixel between large spots (centre pitch " + std::to_string(p.pitch_y()) +
         " < edge 2 w_L + 1 + 1 = " + std::to_string(2 * p.w_large + 2) + ")");
  const cv::Point2d first = spot_center(p, 0, 0);
  const cv::Point2d last = spot_center(p, p.spots_x - 1, p.spots_y - 1);
  auto outside = [&](const cv::Point2d& c) {
    return c.x - p.w_large < 0 || c.y - p.w_large < 0 || c.x + p.w_large > p.projector_width - 1 ||
           c.y + p.w_large > p.projector_height - 1;
  };
  if (outside(first) || outside(last)) {
    const bool f = outside(first);
    const cv::Point2d c = f ? first : last;
    fail("spot " + (f ? spot_name(0, 0) : spot_name(p.spots_x - 1, p.spots_y - 1)) +
         " centred at (" + std::to_string(static_cast<int>(c.x)) + ", " +
         std::to_string(static_cast<int>(c.y)) + ") with w_L = " + std::to_string(p.w_large) +
         " reaches outside the " + std::to_string(p.projector_width) + "x" +
         std::to_string(p.projector_height) + " projector image");
  }
}

cv::Mat render_pattern(const PatternParams& p, int pattern) {
  cv::Mat img(p.projector_height, p.projector_width, CV_8UC1, cv::Scalar(0));
  for (int eta = 0; eta < p.spots_y; ++eta) {
    const int w = spot_half_size(p, pattern, eta);
    for (int xi = 0; xi < p.spots_x; ++xi) {
      const cv::Point2d c = spot_center(p, xi, eta);
      const cv::Rect r(static_cast<int>(c.x) - w, static_cast<int>(c.y) - w, 2 * w + 1, 2 * w + 1);
      img(r & cv::Rect(0, 0, img.cols, img.rows)).setTo(255);
    }
  }
  return img;
}

std::vector<cv::Mat> render_patterns(const PatternParams& p) {
  validate(p);
  std::vector<cv::Mat> out;
  const int q = pattern_count(p);
  out.reserve(q);
  for (int i = 0; i < q; ++i) out.push_back(render_pattern(p, i));
  return out;
}

}  // namespace blinkspot::host

namespace blinkspot::host {

std::vector<std::string> write_pattern_set(const std::string& dir, const PatternParams& p) {
  const std::vector<cv::Mat> images = render_patterns(p);
  const int q = static_cast<int>(images.size());
  const int bits = q - 2;
  std::vector<std::string> files;
  for (int i = 0; i < q; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "pattern_%02d.png", i);
    const std::string path = dir + "/" + name;
    write_image_file(path, images[static_cast<std::size_t>(i)]);
    files.push_back(path);
  }
  const std::string desc = dir + "/patterns.json";
  const cv::Point first = first_spot_center(p);
  write_file_storage(
      desc,
      [&](cv::FileStorage& fs) {
        fs << "format"
           << "blinkspot-patterns-1";
        fs << "pattern_count" << q << "id_bits" << bits;
        fs << "projector_width" << p.projector_width << "projector_height" << p.projector_height;
        fs << "spots_x" << p.spots_x << "spots_y" << p.spots_y;
        fs << "w_small" << p.w_small << "w_large" << p.w_large;
        fs << "interval_x" << p.interval_x << "interval_y" << p.interval_y;
        fs << "pitch_x" << p.pitch_x() << "pitch_y" << p.pitch_y();
        fs << "first_x" << first.x << "first_y" << first.y;
        fs << "odd_inversion_mask" << static_cast<int>(odd_inversion_mask(bits));
        fs << "lit_value" << 255 << "dark_value" << 0;
        fs << "images"
           << "[";
        for (int i = 0; i < q; ++i) {
          fs << "{";
          char name[32];
          std::snprintf(name, sizeof name, "pattern_%02d.png", i);
          fs << "file" << name << "index" << i;
          fs << "role" << (i == 0 ? "start" : (i == q - 1 ? "end" : "id"));
          // Pattern i carries bit (bits - i) of the blink word, the MSB first.
          fs << "bit" << (i == 0 || i == q - 1 ? -1 : bits - i);
          fs << "}";
        }
        fs << "]";
        fs << "spots"
           << "[";
        for (int eta = 0; eta < p.spots_y; ++eta) {
          for (int xi = 0; xi < p.spots_x; ++xi) {
            const cv::Point2d c = spot_center(p, xi, eta);
            fs << "{:"
               << "xi" << xi << "eta" << eta << "x" << static_cast<int>(c.x) << "y"
               << static_cast<int>(c.y) << "word" << static_cast<int>(blink_word(eta, bits)) << "}";
          }
        }
        fs << "]";
      },
      cv::FileStorage::FORMAT_JSON);
  files.push_back(desc);
  return files;
}

}  // namespace blinkspot::host
