#include "blinkspot/model/bs_crc32.hpp"

#include "blinkspot/params.hpp"
#include "blinkspot/record.hpp"

namespace blinkspot::model {

bs_crc32::bs_crc32() { reset(); }

void bs_crc32::reset() {
  crc_q = kCrcInit;
  busy_q = false;
  data_q = 0;
}

void bs_crc32::step(const Inputs& in) {
  if (in.init && busy_q) ++restart_violations_;
  if (busy_q)
    crc_q = crc32_update_word(crc_q, 0) ^ data_q;
  else if (in.init)
    crc_q = kCrcInit;
  busy_q = in.en;
  if (in.en) data_q = crc32_update_word(0, in.data);
}

}  // namespace blinkspot::model
