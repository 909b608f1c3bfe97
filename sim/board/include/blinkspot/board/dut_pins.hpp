// dut_pins.hpp: the board's wires to the pipeline's pins (blinkspot_top's ports, with the
// types `verilator --sc` gives them: bool for 1 bit, uint32_t for 2..32 bits), and the one
// function that binds any DUT with those port names to them: the Verilated RTL and the cycle
// model's sc_module are bound by the same code, so they cannot be wired differently.
#pragma once

#include <cstdint>
#include <systemc>

namespace blinkspot::board {

struct DutPins {
  sc_core::sc_signal<bool> rst_n{"rst_n"};
  sc_core::sc_signal<std::uint32_t> s_axis_tdata{"s_axis_tdata"};
  sc_core::sc_signal<bool> s_axis_tvalid{"s_axis_tvalid"};
  sc_core::sc_signal<bool> s_axis_tready{"s_axis_tready"};
  sc_core::sc_signal<bool> s_axis_tuser{"s_axis_tuser"};
  sc_core::sc_signal<bool> s_axis_tlast{"s_axis_tlast"};
  sc_core::sc_signal<std::uint32_t> m_axis_tdata{"m_axis_tdata"};
  sc_core::sc_signal<bool> m_axis_tvalid{"m_axis_tvalid"};
  sc_core::sc_signal<bool> m_axis_tready{"m_axis_tready"};
  sc_core::sc_signal<bool> m_axis_tlast{"m_axis_tlast"};
  sc_core::sc_signal<bool> m_axis_tuser{"m_axis_tuser"};
  sc_core::sc_signal<std::uint32_t> s_axil_awaddr{"s_axil_awaddr"};
  sc_core::sc_signal<bool> s_axil_awvalid{"s_axil_awvalid"};
  sc_core::sc_signal<bool> s_axil_awready{"s_axil_awready"};
  sc_core::sc_signal<std::uint32_t> s_axil_wdata{"s_axil_wdata"};
  sc_core::sc_signal<std::uint32_t> s_axil_wstrb{"s_axil_wstrb"};
  sc_core::sc_signal<bool> s_axil_wvalid{"s_axil_wvalid"};
  sc_core::sc_signal<bool> s_axil_wready{"s_axil_wready"};
  sc_core::sc_signal<std::uint32_t> s_axil_bresp{"s_axil_bresp"};
  sc_core::sc_signal<bool> s_axil_bvalid{"s_axil_bvalid"};
  sc_core::sc_signal<bool> s_axil_bready{"s_axil_bready"};
  sc_core::sc_signal<std::uint32_t> s_axil_araddr{"s_axil_araddr"};
  sc_core::sc_signal<bool> s_axil_arvalid{"s_axil_arvalid"};
  sc_core::sc_signal<bool> s_axil_arready{"s_axil_arready"};
  sc_core::sc_signal<std::uint32_t> s_axil_rdata{"s_axil_rdata"};
  sc_core::sc_signal<std::uint32_t> s_axil_rresp{"s_axil_rresp"};
  sc_core::sc_signal<bool> s_axil_rvalid{"s_axil_rvalid"};
  sc_core::sc_signal<bool> s_axil_rready{"s_axil_rready"};
};

template <class Dut>
void bind_dut(Dut& d, sc_core::sc_signal_in_if<bool>& clk, DutPins& p) {
  d.clk(clk);
  d.rst_n(p.rst_n);
  d.s_axis_tdata(p.s_axis_tdata);
  d.s_axis_tvalid(p.s_axis_tvalid);
  d.s_axis_tready(p.s_axis_tready);
  d.s_axis_tuser(p.s_axis_tuser);
  d.s_axis_tlast(p.s_axis_tlast);
  d.m_axis_tdata(p.m_axis_tdata);
  d.m_axis_tvalid(p.m_axis_tvalid);
  d.m_axis_tready(p.m_axis_tready);
  d.m_axis_tlast(p.m_axis_tlast);
  d.m_axis_tuser(p.m_axis_tuser);
  d.s_axil_awaddr(p.s_axil_awaddr);
  d.s_axil_awvalid(p.s_axil_awvalid);
  d.s_axil_awready(p.s_axil_awready);
  d.s_axil_wdata(p.s_axil_wdata);
  d.s_axil_wstrb(p.s_axil_wstrb);
  d.s_axil_wvalid(p.s_axil_wvalid);
  d.s_axil_wready(p.s_axil_wready);
  d.s_axil_bresp(p.s_axil_bresp);
  d.s_axil_bvalid(p.s_axil_bvalid);
  d.s_axil_bready(p.s_axil_bready);
  d.s_axil_araddr(p.s_axil_araddr);
  d.s_axil_arvalid(p.s_axil_arvalid);
  d.s_axil_arready(p.s_axil_arready);
  d.s_axil_rdata(p.s_axil_rdata);
  d.s_axil_rresp(p.s_axil_rresp);
  d.s_axil_rvalid(p.s_axil_rvalid);
  d.s_axil_rready(p.s_axil_rready);
}

}  // namespace blinkspot::board
