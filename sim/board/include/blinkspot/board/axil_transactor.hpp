// axil_transactor.hpp: TLM-2.0 to AXI4-Lite. A target socket takes the host driver's register
// reads and writes (one 32-bit word each, blocking transport) and plays them on the pipeline's
// s_axil pins clock by clock: address and data together, bready/rready held high, one
// transaction at a time (docs/interfaces.md section 3). The response (OKAY / SLVERR) comes back
// as the payload's response status: SLVERR is TLM_GENERIC_ERROR_RESPONSE. Idle, its process
// sleeps on the request event rather than running every clock.
#pragma once

#include <tlm_utils/simple_target_socket.h>

#include <cstdint>
#include <systemc>
#include <tlm>

namespace blinkspot::board {

class axil_transactor : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"};
  sc_core::sc_out<std::uint32_t> awaddr{"awaddr"};
  sc_core::sc_out<bool> awvalid{"awvalid"};
  sc_core::sc_in<bool> awready{"awready"};
  sc_core::sc_out<std::uint32_t> wdata{"wdata"};
  sc_core::sc_out<std::uint32_t> wstrb{"wstrb"};
  sc_core::sc_out<bool> wvalid{"wvalid"};
  sc_core::sc_in<bool> wready{"wready"};
  sc_core::sc_in<std::uint32_t> bresp{"bresp"};
  sc_core::sc_in<bool> bvalid{"bvalid"};
  sc_core::sc_out<bool> bready{"bready"};
  sc_core::sc_out<std::uint32_t> araddr{"araddr"};
  sc_core::sc_out<bool> arvalid{"arvalid"};
  sc_core::sc_in<bool> arready{"arready"};
  sc_core::sc_in<std::uint32_t> rdata{"rdata"};
  sc_core::sc_in<std::uint32_t> rresp{"rresp"};
  sc_core::sc_in<bool> rvalid{"rvalid"};
  sc_core::sc_out<bool> rready{"rready"};
  tlm_utils::simple_target_socket<axil_transactor> socket{"socket"};

  explicit axil_transactor(sc_core::sc_module_name name);

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  void on_clock();

  enum class Phase { kIdle, kStart, kBusy };
  Phase phase_ = Phase::kIdle;
  bool is_read_ = false;
  std::uint32_t addr_ = 0;
  std::uint32_t data_ = 0;
  std::uint32_t resp_ = 0;
  bool addr_done_ = false;
  bool data_done_ = false;
  sc_core::sc_event start_;
  sc_core::sc_event done_;
};

}  // namespace blinkspot::board
