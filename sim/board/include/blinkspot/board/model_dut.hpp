// model_dut.hpp: the pipeline's C++ cycle model (blinkspot::model::blinkspot_top, cmodel/) as
// an sc_module with exactly the ports of the Verilated blinkspot_top (`verilator --sc`), so that
// the board binds either DUT with the same code (dut_pins.hpp). Every rising edge it reads the
// input pins (the values before the edge, as the RTL's flip-flops do), steps the model once and
// drives the output pins from the model's registers.
#pragma once

#include <cstdint>
#include <systemc>

#include "blinkspot/model/blinkspot_top.hpp"

namespace blinkspot::board {

class model_dut : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"};
  sc_core::sc_in<bool> rst_n{"rst_n"};
  sc_core::sc_in<std::uint32_t> s_axis_tdata{"s_axis_tdata"};
  sc_core::sc_in<bool> s_axis_tvalid{"s_axis_tvalid"};
  sc_core::sc_out<bool> s_axis_tready{"s_axis_tready"};
  sc_core::sc_in<bool> s_axis_tuser{"s_axis_tuser"};
  sc_core::sc_in<bool> s_axis_tlast{"s_axis_tlast"};
  sc_core::sc_out<std::uint32_t> m_axis_tdata{"m_axis_tdata"};
  sc_core::sc_out<bool> m_axis_tvalid{"m_axis_tvalid"};
  sc_core::sc_in<bool> m_axis_tready{"m_axis_tready"};
  sc_core::sc_out<bool> m_axis_tlast{"m_axis_tlast"};
  sc_core::sc_out<bool> m_axis_tuser{"m_axis_tuser"};
  sc_core::sc_in<std::uint32_t> s_axil_awaddr{"s_axil_awaddr"};
  sc_core::sc_in<bool> s_axil_awvalid{"s_axil_awvalid"};
  sc_core::sc_out<bool> s_axil_awready{"s_axil_awready"};
  sc_core::sc_in<std::uint32_t> s_axil_wdata{"s_axil_wdata"};
  sc_core::sc_in<std::uint32_t> s_axil_wstrb{"s_axil_wstrb"};
  sc_core::sc_in<bool> s_axil_wvalid{"s_axil_wvalid"};
  sc_core::sc_out<bool> s_axil_wready{"s_axil_wready"};
  sc_core::sc_out<std::uint32_t> s_axil_bresp{"s_axil_bresp"};
  sc_core::sc_out<bool> s_axil_bvalid{"s_axil_bvalid"};
  sc_core::sc_in<bool> s_axil_bready{"s_axil_bready"};
  sc_core::sc_in<std::uint32_t> s_axil_araddr{"s_axil_araddr"};
  sc_core::sc_in<bool> s_axil_arvalid{"s_axil_arvalid"};
  sc_core::sc_out<bool> s_axil_arready{"s_axil_arready"};
  sc_core::sc_out<std::uint32_t> s_axil_rdata{"s_axil_rdata"};
  sc_core::sc_out<std::uint32_t> s_axil_rresp{"s_axil_rresp"};
  sc_core::sc_out<bool> s_axil_rvalid{"s_axil_rvalid"};
  sc_core::sc_in<bool> s_axil_rready{"s_axil_rready"};

  explicit model_dut(sc_core::sc_module_name name,
                     const model::TopParams& params = model::TopParams{});

 private:
  void on_clock();
  void drive();

  model::blinkspot_top top_;
  bool first_ = true;
};

}  // namespace blinkspot::board
