// bs_crc32: C++ twin of rtl/bs_crc32.v. CRC-32 of one 32-bit word per clock; the update is
// record.hpp's crc32_update_word, the same function the fast path's trailer uses.
#pragma once

#include <cstdint>

namespace blinkspot::model {

class bs_crc32 {
 public:
  struct Inputs {
    bool init = false;  // start from kCrcInit
    bool en = false;    // fold data into the CRC
    std::uint32_t data = 0;
  };
  struct Outputs {
    std::uint32_t crc = 0;  // not yet XORed with kCrcXorout
  };

  bs_crc32();
  Outputs outputs() const { return Outputs{crc_q}; }
  void step(const Inputs& in);
  void reset();

 private:
  std::uint32_t crc_q;
};

}  // namespace blinkspot::model
