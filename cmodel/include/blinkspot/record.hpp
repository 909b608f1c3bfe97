// record.hpp: the frame record of docs/interfaces.md section 2.1, shared by the cycle model,
// the fast path and the host. The RTL's twin is bs_record_builder + bs_crc32.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "blinkspot/params.hpp"

namespace blinkspot {

// One region entry (5 words).
struct Region {
  std::uint32_t m00 = 0;
  std::uint32_t m10 = 0;
  std::uint32_t m01 = 0;
  std::uint16_t cell_x0 = 0;
  std::uint16_t cell_y0 = 0;
  std::uint16_t cell_x1 = 0;
  std::uint16_t cell_y1 = 0;

  bool operator==(const Region& o) const {
    return m00 == o.m00 && m10 == o.m10 && m01 == o.m01 && cell_x0 == o.cell_x0 &&
           cell_y0 == o.cell_y0 && cell_x1 == o.cell_x1 && cell_y1 == o.cell_y1;
  }
  bool operator!=(const Region& o) const { return !(*this == o); }
};

// A decoded frame record. `crc` is the value carried by the trailer.
struct Record {
  std::uint32_t frame_index = 0;
  std::uint16_t width = 0;
  std::uint16_t height = 0;
  std::uint8_t version = kRecordVersion;
  std::uint8_t theta_b = 0;
  std::uint8_t theta_l = 0;
  std::vector<Region> regions;
  std::uint16_t flags = 0;
  std::uint16_t dropped_regions = 0;
  std::uint32_t crc = 0;

  bool complete() const { return flags == 0; }
};

// CRC-32 (zlib / IEEE 802.3) of `size` bytes, continuing from `crc` (pass kCrcInit first and
// XOR the result with kCrcXorout at the end; crc32_bytes does both for a whole buffer).
std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t size);
std::uint32_t crc32_bytes(const std::uint8_t* data, std::size_t size);
// The CRC register after one 32-bit little-endian word: what bs_crc32 computes per clock.
std::uint32_t crc32_update_word(std::uint32_t crc, std::uint32_t word);

// Word packing of the header, an entry and the trailer (without the CRC word).
void append_header_words(std::vector<std::uint32_t>& out, const Record& r);
void append_region_words(std::vector<std::uint32_t>& out, const Region& g);
// Appends T0..T2 and the CRC over every word of this record; `first` is the index in `out`
// of the record's H0.
void append_trailer_words(std::vector<std::uint32_t>& out, const Record& r, std::size_t first);

// The whole record as words (CRC computed here; r.crc is ignored).
std::vector<std::uint32_t> serialize_words(const Record& r);
// Words as little-endian bytes, appended to `out`.
void append_bytes(std::vector<std::uint8_t>& out, const std::vector<std::uint32_t>& words);

}  // namespace blinkspot
