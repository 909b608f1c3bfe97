// bs_sdp_ram: C++ twin of rtl/bs_sdp_ram.v. One write port, one registered read port;
// a read of the address written in the same cycle returns the old word.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace blinkspot::model {

template <typename Word>
class bs_sdp_ram {
 public:
  struct Inputs {
    bool we = false;
    std::size_t waddr = 0;
    Word wdata{};
    bool re = false;
    std::size_t raddr = 0;
  };

  explicit bs_sdp_ram(int addr_width) : mem_q(std::size_t{1} << addr_width, Word{}) {}

  // rdata_o: the registered read data.
  const Word& rdata() const { return rdata_q; }

  // One rising edge: the read sees the memory before this edge's write.
  void step(const Inputs& in) {
    if (in.re) rdata_q = mem_q[in.raddr & (mem_q.size() - 1)];
    if (in.we) mem_q[in.waddr & (mem_q.size() - 1)] = in.wdata;
  }

  std::size_t size() const { return mem_q.size(); }
  // Direct access for tests and for the model's own debugging; never used by the clock loop.
  const Word& peek(std::size_t a) const { return mem_q[a]; }

 private:
  std::vector<Word> mem_q;
  Word rdata_q{};
};

}  // namespace blinkspot::model
