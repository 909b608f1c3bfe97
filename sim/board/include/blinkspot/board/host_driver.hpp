// host_driver.hpp: the host's driver for the pipeline. A TLM-2.0 initiator on the register
// transactor (axil_transactor.hpp): after reset it checks ID, programs WIDTH, HEIGHT, THETA_B,
// THETA_L and CONTROL (records mode, enabled) before the camera's first frame; after the
// camera's last frame it polls FRAME_COUNT, RECORD_COUNT and DROPPED_RECORDS until every frame
// is accounted for (a record completed or dropped) and every completed record has reached the
// host (or a timeout says the board is stuck), lets the host finish its backlog, then reads
// every status counter, hands them to the consumer and stops the simulation.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <cstdint>
#include <systemc>
#include <tlm>

#include "blinkspot/board/camera_head.hpp"
#include "blinkspot/board/host_consumer.hpp"
#include "blinkspot/board/probe.hpp"

namespace blinkspot::board {

struct DriverSetup {
  int width = 0;
  int height = 0;
  int theta_b = 0;
  int theta_l = 0;
  std::uint64_t reset_clocks = 0;
  std::int64_t camera_start_ps = 0;  // the registers must be programmed before this
  double poll_us = 0;
  double timeout_ms = 0;
};

class host_driver : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"};
  tlm_utils::simple_initiator_socket<host_driver> socket{"socket"};

  host_driver(sc_core::sc_module_name name, const DriverSetup& setup, camera_head& camera,
              host_consumer& consumer, Probe& probe);

 private:
  void run();
  // One register access; throws on SLVERR.
  std::uint32_t read(std::uint32_t addr);
  void write(std::uint32_t addr, std::uint32_t value);
  void fail(const std::string& message);

  const DriverSetup setup_;
  camera_head& camera_;
  host_consumer& consumer_;
  Probe& probe_;
};

}  // namespace blinkspot::board
