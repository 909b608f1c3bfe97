// rtl_dut.hpp: the pipeline's Verilated RTL (`verilator --sc`, class Vbs_board_top, built from
// rtl/blinkspot_top.v by sim/board/CMakeLists.txt) as the board's DUT. Only rtl_dut.cpp sees the
// Verilated header (it pulls all of SystemC into the global namespace); the rest of the board
// gets an sc_module bound to the board's pins.
#pragma once

#include <memory>
#include <systemc>

#include "blinkspot/board/dut_pins.hpp"

namespace blinkspot::board {

std::unique_ptr<sc_core::sc_module> make_rtl_dut(const char* name,
                                                 sc_core::sc_signal_in_if<bool>& clk,
                                                 DutPins& pins);

}  // namespace blinkspot::board
