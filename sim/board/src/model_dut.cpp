// model_dut.cpp: the cycle model on SystemC pins (model_dut.hpp). The process also runs once
// at initialization, to put the model's reset-time outputs on the pins as the Verilated model's
// initial evaluation does; it steps the model only on rising edges after that.
#include "blinkspot/board/model_dut.hpp"

namespace blinkspot::board {

model_dut::model_dut(sc_core::sc_module_name name, const model::TopParams& params)
    : sc_module(name), top_(params) {
  SC_HAS_PROCESS(model_dut);
  SC_METHOD(on_clock);
  sensitive << clk.pos();
}

void model_dut::drive() {
  const model::TopOutputs o = top_.outputs();
  s_axis_tready.write(o.s_axis_tready);
  m_axis_tdata.write(o.m_axis_tdata);
  m_axis_tvalid.write(o.m_axis_tvalid);
  m_axis_tlast.write(o.m_axis_tlast);
  m_axis_tuser.write(o.m_axis_tuser);
  s_axil_awready.write(o.s_axil_awready);
  s_axil_wready.write(o.s_axil_wready);
  s_axil_bresp.write(o.s_axil_bresp);
  s_axil_bvalid.write(o.s_axil_bvalid);
  s_axil_arready.write(o.s_axil_arready);
  s_axil_rdata.write(o.s_axil_rdata);
  s_axil_rresp.write(o.s_axil_rresp);
  s_axil_rvalid.write(o.s_axil_rvalid);
}

void model_dut::on_clock() {
  if (first_) {
    first_ = false;
    drive();
    return;
  }
  model::TopInputs in;
  in.rst_n = rst_n.read();
  in.s_axis_tdata = s_axis_tdata.read();
  in.s_axis_tvalid = s_axis_tvalid.read();
  in.s_axis_tuser = s_axis_tuser.read();
  in.s_axis_tlast = s_axis_tlast.read();
  in.m_axis_tready = m_axis_tready.read();
  // The RTL's address ports are 8 bits and its strobe 4 bits wide.
  in.s_axil_awaddr = s_axil_awaddr.read() & 0xFFu;
  in.s_axil_awvalid = s_axil_awvalid.read();
  in.s_axil_wdata = s_axil_wdata.read();
  in.s_axil_wstrb = s_axil_wstrb.read() & 0xFu;
  in.s_axil_wvalid = s_axil_wvalid.read();
  in.s_axil_bready = s_axil_bready.read();
  in.s_axil_araddr = s_axil_araddr.read() & 0xFFu;
  in.s_axil_arvalid = s_axil_arvalid.read();
  in.s_axil_rready = s_axil_rready.read();
  top_.step(in);
  drive();
}

}  // namespace blinkspot::board
