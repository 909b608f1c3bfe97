// bs_data_selector: C++ twin of rtl/bs_data_selector.v. The one writer of the output FIFO:
// record words or image beats (raw / binary), never interleaved (docs/interfaces.md 2.2).
#pragma once

#include <cstdint>

#include "blinkspot/model/bs_binarize.hpp"

namespace blinkspot::model {

class bs_data_selector {
 public:
  struct Inputs {
    TaggedBeat beat;  // from bs_binarize
    bool img_abort = false;
    bool rec_valid = false;
    std::uint32_t rec_data = 0;
    bool rec_last = false;
    bool rec_busy = false;
    bool lab_busy = false;
    std::uint32_t fifo_free = 0;
  };
  struct Outputs {
    bool out_valid = false;
    std::uint32_t out_data = 0;
    bool out_last = false;
    bool out_user = false;
    bool rec_ready = false;
    bool hold = false;
    bool img_drop = false;
  };

  bs_data_selector() { reset(); }
  void reset();
  Outputs outputs() const;
  void step(const Inputs& in);

 private:
  bool img_active_q = false;
  bool out_valid_q = false;
  std::uint32_t out_data_q = 0;
  bool out_last_q = false;
  bool out_user_q = false;
  bool rec_ready_q = true;
  bool img_drop_q = false;
};

}  // namespace blinkspot::model
