// bs_fifo: C++ twin of rtl/bs_fifo.v. Synchronous FIFO on a bs_sdp_ram with two prefetch
// registers (the RAM's read register "mid" and the first-word-fall-through output register).
// count/free count the words in the RAM only; room2 is the RTL's room2_o register (free >= 2,
// computed a clock ahead from the counts). Word is the stored type (any copyable value).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "blinkspot/model/bs_sdp_ram.hpp"

namespace blinkspot::model {

template <typename Word>
class bs_fifo {
 public:
  struct Inputs {
    bool push = false;
    Word push_data{};
    bool pop = false;  // consumer ready
  };
  struct Outputs {
    bool out_valid = false;
    Word out_data{};
    std::uint32_t count = 0;
    std::uint32_t free = 0;
    bool room2 = false;  // free >= 2 (a register)
    bool nonempty = false;
  };

  explicit bs_fifo(int depth) : depth_(static_cast<std::uint32_t>(depth)), ram_(log2(depth)) {
    reset();
  }

  void reset() {
    wptr_q = rptr_q = 0;
    mid_valid_q = false;
    out_valid_q = false;
    out_data_q = Word{};
    count_q = 0;
    free_q = depth_;
    room2_q = true;  // depth >= 4
  }

  Outputs outputs() const {
    Outputs o;
    o.out_valid = out_valid_q;
    o.out_data = out_data_q;
    o.count = count_q;
    o.free = free_q;
    o.room2 = room2_q;
    o.nonempty = count_q != 0 || mid_valid_q || out_valid_q;
    return o;
  }

  void step(const Inputs& in) {
    const bool pop = out_valid_q && in.pop;
    const bool move = mid_valid_q && (!out_valid_q || pop);
    const bool re = count_q != 0 && (!mid_valid_q || move);
    const bool we = in.push && count_q != depth_;  // the RTL: count_o's top bit
    if (in.push && !we) ++lost_pushes_;
    const std::uint32_t count_d = count_q + (we ? 1 : 0) - (re ? 1 : 0);
    const Word ram_rdata = ram_.rdata();
    typename bs_sdp_ram<Word>::Inputs ri;
    ri.we = we;
    ri.waddr = wptr_q;
    ri.wdata = in.push_data;
    ri.re = re;
    ri.raddr = rptr_q;
    ram_.step(ri);
    const std::uint32_t mask = depth_ - 1;
    if (we) wptr_q = (wptr_q + 1) & mask;
    if (re) rptr_q = (rptr_q + 1) & mask;
    if (re)
      mid_valid_q = true;
    else if (move)
      mid_valid_q = false;
    if (move) {
      out_valid_q = true;
      out_data_q = ram_rdata;
    } else if (pop) {
      out_valid_q = false;
    }
    // room2's next value from the registers: after a word in, free >= 3; after a word out,
    // free >= 1; else unchanged
    if (we && !re)
      room2_q = free_q >= 3;
    else if (re && !we)
      room2_q = free_q >= 1;
    count_q = count_d;
    free_q = depth_ - count_d;
  }

  std::uint32_t depth() const { return depth_; }
  // Instrumentation (not in the RTL): pushes into a full RAM, which the producers must never
  // make (the FORMAL assertion of rtl/bs_fifo.v); the co-simulation checks that it stays 0.
  std::uint64_t lost_pushes() const { return lost_pushes_; }

 private:
  static int log2(int depth) {
    int aw = 0;
    while ((1 << aw) < depth) ++aw;
    if (depth < 4 || (1 << aw) != depth)
      throw std::invalid_argument("bs_fifo: DEPTH must be a power of two >= 4");
    return aw;
  }

  std::uint32_t depth_;
  bs_sdp_ram<Word> ram_;
  std::uint32_t wptr_q = 0;
  std::uint32_t rptr_q = 0;
  bool mid_valid_q = false;
  bool out_valid_q = false;
  Word out_data_q{};
  std::uint32_t count_q = 0;
  std::uint32_t free_q = 0;
  bool room2_q = false;
  std::uint64_t lost_pushes_ = 0;
};

}  // namespace blinkspot::model
