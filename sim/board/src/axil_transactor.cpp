// axil_transactor.cpp: the AXI4-Lite master side of the register transactor
// (axil_transactor.hpp). The handshakes are sampled on rising edges, where the pins hold what
// the pipeline sees at that edge.
#include "blinkspot/board/axil_transactor.hpp"

#include <cstring>

namespace blinkspot::board {
namespace {

constexpr std::uint32_t kAllBytes = 0xFu;
constexpr std::uint32_t kRespOkay = 0;

}  // namespace

axil_transactor::axil_transactor(sc_core::sc_module_name name) : sc_module(name) {
  SC_HAS_PROCESS(axil_transactor);
  socket.register_b_transport(this, &axil_transactor::b_transport);
  SC_METHOD(on_clock);
}

void axil_transactor::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
  wait(delay);
  delay = sc_core::SC_ZERO_TIME;
  if (gp.get_data_length() != sizeof(std::uint32_t) || phase_ != Phase::kIdle) {
    gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return;
  }
  is_read_ = gp.is_read();
  addr_ = static_cast<std::uint32_t>(gp.get_address());
  if (!is_read_) std::memcpy(&data_, gp.get_data_ptr(), sizeof data_);
  phase_ = Phase::kStart;
  start_.notify(sc_core::SC_ZERO_TIME);
  wait(done_);
  if (is_read_) std::memcpy(gp.get_data_ptr(), &data_, sizeof data_);
  gp.set_response_status(resp_ == kRespOkay ? tlm::TLM_OK_RESPONSE
                                            : tlm::TLM_GENERIC_ERROR_RESPONSE);
}

void axil_transactor::on_clock() {
  switch (phase_) {
    case Phase::kIdle:
      next_trigger(start_);
      return;
    case Phase::kStart:
      addr_done_ = false;
      data_done_ = is_read_;
      if (is_read_) {
        araddr.write(addr_);
        arvalid.write(true);
        rready.write(true);
      } else {
        awaddr.write(addr_);
        awvalid.write(true);
        wdata.write(data_);
        wstrb.write(kAllBytes);
        wvalid.write(true);
        bready.write(true);
      }
      phase_ = Phase::kBusy;
      next_trigger(clk.posedge_event());
      return;
    case Phase::kBusy:
      break;
  }
  next_trigger(clk.posedge_event());
  if (is_read_) {
    if (!addr_done_ && arready.read()) {
      addr_done_ = true;
      arvalid.write(false);
    }
    if (rvalid.read()) {
      data_ = rdata.read();
      resp_ = rresp.read();
      rready.write(false);
      phase_ = Phase::kIdle;
      done_.notify(sc_core::SC_ZERO_TIME);
      next_trigger(start_);
    }
    return;
  }
  if (!addr_done_ && awready.read()) {
    addr_done_ = true;
    awvalid.write(false);
  }
  if (!data_done_ && wready.read()) {
    data_done_ = true;
    wvalid.write(false);
  }
  if (bvalid.read()) {
    resp_ = bresp.read();
    bready.write(false);
    phase_ = Phase::kIdle;
    done_.notify(sc_core::SC_ZERO_TIME);
    next_trigger(start_);
  }
}

}  // namespace blinkspot::board
