#include "blinkspot/model/bs_crc32.hpp"

#include "blinkspot/params.hpp"
#include "blinkspot/record.hpp"

namespace blinkspot::model {

bs_crc32::bs_crc32() : crc_q(kCrcInit) {}

void bs_crc32::reset() { crc_q = kCrcInit; }

void bs_crc32::step(const Inputs& in) {
  const std::uint32_t base = in.init ? kCrcInit : crc_q;
  if (in.en)
    crc_q = crc32_update_word(base, in.data);
  else if (in.init)
    crc_q = kCrcInit;
}

}  // namespace blinkspot::model
