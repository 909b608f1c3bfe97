// bs_crc32: C++ twin of rtl/bs_crc32.v. CRC-32 of one 32-bit word per clock in two stages: the
// word's share crc32_update_word(0, word) is registered (data_q), and folded into the CRC
// register a clock later (busy). The update is linear, so the result is record.hpp's
// crc32_update_word(crc, word), the same function the fast path's trailer uses.
#pragma once

#include <cstdint>

namespace blinkspot::model {

class bs_crc32 {
 public:
  struct Inputs {
    bool init = false;  // restart from kCrcInit (with en: data is folded into it)
    bool en = false;    // fold data into the CRC (in crc one clock later)
    std::uint32_t data = 0;
  };
  struct Outputs {
    std::uint32_t crc = 0;  // not yet XORed with kCrcXorout
    bool busy = false;      // a word taken in the clock before is being folded
  };

  bs_crc32();
  Outputs outputs() const { return Outputs{crc_q, busy_q}; }
  void step(const Inputs& in);
  void reset();
  // Clocks in which a restart fell on a pending fold (which the RTL asserts never happens).
  std::uint64_t restart_violations() const { return restart_violations_; }

 private:
  std::uint32_t crc_q;
  bool busy_q;
  std::uint32_t data_q;
  std::uint64_t restart_violations_ = 0;
};

}  // namespace blinkspot::model
