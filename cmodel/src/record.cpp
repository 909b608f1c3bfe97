#include "blinkspot/record.hpp"

#include <array>

namespace blinkspot {
namespace {

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ kCrcPolyRefl : (c >> 1);
    t[i] = c;
  }
  return t;
}

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = make_crc_table();
  return table;
}

}  // namespace

std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t size) {
  const auto& t = crc_table();
  for (std::size_t i = 0; i < size; ++i) crc = t[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return crc;
}

std::uint32_t crc32_bytes(const std::uint8_t* data, std::size_t size) {
  return crc32_update(kCrcInit, data, size) ^ kCrcXorout;
}

std::uint32_t crc32_update_word(std::uint32_t crc, std::uint32_t word) {
  const std::uint8_t b[4] = {static_cast<std::uint8_t>(word), static_cast<std::uint8_t>(word >> 8),
                             static_cast<std::uint8_t>(word >> 16),
                             static_cast<std::uint8_t>(word >> 24)};
  return crc32_update(crc, b, 4);
}

void append_header_words(std::vector<std::uint32_t>& out, const Record& r) {
  constexpr int kThetaBShift = kRecordVersionBits;          // H3[15:8]
  constexpr int kThetaLShift = kThetaBShift + kThetaBBits;  // H3[20:16]
  constexpr std::uint32_t kThetaLMask = (1u << kThetaLBits) - 1u;
  out.push_back(kSyncHeader);
  out.push_back(r.frame_index);
  out.push_back(static_cast<std::uint32_t>(r.width) |
                (static_cast<std::uint32_t>(r.height) << kHalfWordBits));
  out.push_back(static_cast<std::uint32_t>(r.version) |
                (static_cast<std::uint32_t>(r.theta_b) << kThetaBShift) |
                ((static_cast<std::uint32_t>(r.theta_l) & kThetaLMask) << kThetaLShift));
}

void append_region_words(std::vector<std::uint32_t>& out, const Region& g) {
  out.push_back(g.m00);
  out.push_back(g.m10);
  out.push_back(g.m01);
  out.push_back(static_cast<std::uint32_t>(g.cell_x0) |
                (static_cast<std::uint32_t>(g.cell_y0) << kHalfWordBits));
  out.push_back(static_cast<std::uint32_t>(g.cell_x1) |
                (static_cast<std::uint32_t>(g.cell_y1) << kHalfWordBits));
}

void append_trailer_words(std::vector<std::uint32_t>& out, const Record& r, std::size_t first) {
  out.push_back(kSyncTrailer);
  out.push_back(static_cast<std::uint32_t>(r.regions.size()));
  out.push_back(static_cast<std::uint32_t>(r.flags) |
                (static_cast<std::uint32_t>(r.dropped_regions) << kHalfWordBits));
  std::uint32_t crc = kCrcInit;
  for (std::size_t i = first; i < out.size(); ++i) crc = crc32_update_word(crc, out[i]);
  out.push_back(crc ^ kCrcXorout);
}

std::vector<std::uint32_t> serialize_words(const Record& r) {
  std::vector<std::uint32_t> w;
  w.reserve(kHeaderWords + kTrailerWords + kRegionWords * r.regions.size());
  append_header_words(w, r);
  for (const Region& g : r.regions) append_region_words(w, g);
  append_trailer_words(w, r, 0);
  return w;
}

void append_bytes(std::vector<std::uint8_t>& out, const std::vector<std::uint32_t>& words) {
  out.reserve(out.size() + 4 * words.size());
  for (std::uint32_t v : words) {
    out.push_back(static_cast<std::uint8_t>(v));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
    out.push_back(static_cast<std::uint8_t>(v >> 16));
    out.push_back(static_cast<std::uint8_t>(v >> 24));
  }
}

}  // namespace blinkspot
