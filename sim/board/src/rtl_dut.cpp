// rtl_dut.cpp: instantiates the Verilated RTL and binds it to the board's pins (rtl_dut.hpp).
#include "blinkspot/board/rtl_dut.hpp"

// Verilator's own headers are not -Wextra clean.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include "Vbs_board_top.h"
#pragma GCC diagnostic pop

namespace blinkspot::board {

std::unique_ptr<sc_core::sc_module> make_rtl_dut(const char* name,
                                                 sc_core::sc_signal_in_if<bool>& clk,
                                                 DutPins& pins) {
  auto dut = std::make_unique<Vbs_board_top>(name);
  bind_dut(*dut, clk, pins);
  return dut;
}

}  // namespace blinkspot::board
