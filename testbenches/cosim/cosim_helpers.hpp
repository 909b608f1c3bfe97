// cosim_helpers: frames, register programming, record parsing and expected records (from the
// fast path) for the lockstep co-simulation tests and the long regression.
#pragma once

#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "blinkspot/cosim/lockstep.hpp"
#include "blinkspot/fast_path.hpp"
#include "blinkspot/model/top_driver.hpp"
#include "blinkspot/params.hpp"
#include "blinkspot/record.hpp"

namespace blinkspot::cosim::test {

constexpr std::uint8_t kBlack = 0;
constexpr std::uint8_t kWhite = 255;
constexpr std::uint32_t kEnable = 1u;
constexpr int kModeShift = 1;  // CONTROL[2:1]

struct Frame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> px;
  Frame() = default;
  Frame(int w, int h, std::uint8_t v = kBlack)
      : width(w), height(h), px(static_cast<std::size_t>(w) * h, v) {}
  std::uint8_t& at(int x, int y) { return px[static_cast<std::size_t>(y) * width + x]; }
};

struct Config {
  int width = 64;
  int height = 32;
  int theta_b = 50;
  int theta_l = 1;
  int mode = kModeRecords;
  bool enable = true;
};

inline std::uint32_t control_value(const Config& c) {
  return (c.enable ? kEnable : 0u) | (static_cast<std::uint32_t>(c.mode) << kModeShift);
}

// Blocking writes of every configuration register; returns the OR of the responses.
inline std::uint32_t program(model::TopDriver& d, const Config& c) {
  std::uint32_t r = 0;
  r |= d.write(kRegWidth, static_cast<std::uint32_t>(c.width));
  r |= d.write(kRegHeight, static_cast<std::uint32_t>(c.height));
  r |= d.write(kRegThetaB, static_cast<std::uint32_t>(c.theta_b));
  r |= d.write(kRegThetaL, static_cast<std::uint32_t>(c.theta_l));
  r |= d.write(kRegControl, control_value(c));
  return r;
}

// Random bright blobs (rectangles and discs) on a dark, slightly noisy background.
inline Frame random_spots(std::mt19937_64& rng, int w, int h, int spots) {
  Frame f(w, h);
  std::uniform_int_distribution<int> noise(0, 40);
  for (auto& p : f.px) p = static_cast<std::uint8_t>(noise(rng));
  for (int s = 0; s < spots; ++s) {
    const int cx = std::uniform_int_distribution<int>(0, w - 1)(rng);
    const int cy = std::uniform_int_distribution<int>(0, h - 1)(rng);
    const int r = std::uniform_int_distribution<int>(0, 6)(rng);
    const int v = std::uniform_int_distribution<int>(60, 255)(rng);
    for (int y = cy - r; y <= cy + r; ++y)
      for (int x = cx - r; x <= cx + r; ++x)
        if (x >= 0 && y >= 0 && x < w && y < h &&
            (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
          f.at(x, y) = static_cast<std::uint8_t>(v);
  }
  return f;
}

// Each pixel set with probability `density`.
inline Frame random_noise(std::mt19937_64& rng, int w, int h, double density) {
  Frame f(w, h);
  std::bernoulli_distribution b(density);
  for (auto& p : f.px) p = b(rng) ? kWhite : kBlack;
  return f;
}

// Cells (cx + cy) even fully set: (w/4)(h/4)/2 isolated regions.
inline Frame cell_checkerboard(int w, int h) {
  Frame f(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (((x / kCellSize) + (y / kCellSize)) % 2 == 0) f.at(x, y) = kWhite;
  return f;
}

// The frame's record by the fast path.
inline std::vector<std::uint32_t> expected_words(const Frame& f, const Config& c,
                                                 std::uint32_t frame_index) {
  std::vector<std::uint32_t> w;
  fast::extract_frame_words(f.px.data(), f.width, f.height, f.width, c.theta_b, c.theta_l,
                            frame_index, w);
  return w;
}
inline Record expected_record(const Frame& f, const Config& c, std::uint32_t frame_index) {
  return fast::extract_frame(f.px.data(), f.width, f.height, f.width, c.theta_b, c.theta_l,
                             frame_index);
}

// Splits received words into records (ending at tlast).
inline std::vector<std::vector<std::uint32_t>> split_records(
    const std::vector<model::OutWord>& words) {
  std::vector<std::vector<std::uint32_t>> out(1);
  for (const auto& w : words) {
    out.back().push_back(w.data);
    if (w.last) out.emplace_back();
  }
  if (out.back().empty()) out.pop_back();
  return out;
}

// Decodes a record's words (checks sync words, sizes and CRC); empty error when valid.
inline std::string parse_record(const std::vector<std::uint32_t>& w, Record& r) {
  if (w.size() < static_cast<std::size_t>(kHeaderWords + kTrailerWords)) return "record too short";
  if ((w.size() - kHeaderWords - kTrailerWords) % kRegionWords != 0) return "bad record size";
  if (w[0] != kSyncHeader) return "no header sync";
  const std::size_t t = w.size() - kTrailerWords;
  if (w[t] != kSyncTrailer) return "no trailer sync";
  std::uint32_t crc = kCrcInit;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) crc = crc32_update_word(crc, w[i]);
  if ((crc ^ kCrcXorout) != w.back()) return "bad CRC";
  r = Record{};
  r.frame_index = w[1];
  r.width = static_cast<std::uint16_t>(w[2] & 0xFFFFu);
  r.height = static_cast<std::uint16_t>(w[2] >> 16);
  r.version = static_cast<std::uint8_t>(w[3] & 0xFFu);
  r.theta_b = static_cast<std::uint8_t>((w[3] >> 8) & 0xFFu);
  r.theta_l = static_cast<std::uint8_t>((w[3] >> 16) & 0x1Fu);
  for (std::size_t i = kHeaderWords; i < t; i += kRegionWords) {
    Region g;
    g.m00 = w[i];
    g.m10 = w[i + 1];
    g.m01 = w[i + 2];
    g.cell_x0 = static_cast<std::uint16_t>(w[i + 3] & 0xFFFFu);
    g.cell_y0 = static_cast<std::uint16_t>(w[i + 3] >> 16);
    g.cell_x1 = static_cast<std::uint16_t>(w[i + 4] & 0xFFFFu);
    g.cell_y1 = static_cast<std::uint16_t>(w[i + 4] >> 16);
    r.regions.push_back(g);
  }
  if (w[t + 1] != r.regions.size()) return "region_count differs from the entries";
  r.flags = static_cast<std::uint16_t>(w[t + 2] & 0xFFFFu);
  r.dropped_regions = static_cast<std::uint16_t>(w[t + 2] >> 16);
  r.crc = w.back();
  return "";
}

inline std::string hex(std::uint32_t v) {
  std::ostringstream os;
  os << "0x" << std::hex << v;
  return os.str();
}

// Compares word vectors; empty when equal.
inline std::string diff_words(const std::vector<std::uint32_t>& got,
                              const std::vector<std::uint32_t>& want) {
  if (got == want) return "";
  std::ostringstream os;
  os << "record differs: " << got.size() << " words, expected " << want.size();
  for (std::size_t i = 0; i < std::max(got.size(), want.size()); ++i) {
    const bool a = i < got.size(), b = i < want.size();
    if (!a || !b || got[i] != want[i]) {
      os << "; first difference at word " << i << ": " << (a ? hex(got[i]) : "none") << " vs "
         << (b ? hex(want[i]) : "none");
      break;
    }
  }
  return os.str();
}

// Runs until every queued beat is sent and `n` records (tlast words) have arrived after
// received index `from`, or the limit.
inline bool wait_records(model::TopDriver& d, std::size_t from, std::size_t n,
                         std::uint64_t limit = 2000000) {
  return d.run_until(
      [&] {
        if (d.beats_pending() != 0) return false;
        std::size_t k = 0;
        for (std::size_t i = from; i < d.received.size(); ++i) k += d.received[i].last ? 1 : 0;
        return k >= n;
      },
      limit);
}

// Ends any sink stall and runs until nothing more comes out (idle clocks in a row with no word;
// the sink's tready follows d.timing).
inline void drain(model::TopDriver& d, std::uint64_t idle = 3000) {
  d.end_stall();
  std::size_t n = d.received.size();
  std::uint64_t quiet = 0;
  while (quiet < idle || d.beats_pending() != 0 || !d.axil_idle()) {
    d.tick();
    if (d.received.size() != n) {
      n = d.received.size();
      quiet = 0;
    } else {
      ++quiet;
    }
  }
}

}  // namespace blinkspot::cosim::test
