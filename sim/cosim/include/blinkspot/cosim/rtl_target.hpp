// rtl_target: a Verilated blinkspot_top as a model::PinTarget. The VerilatedContext owns time
// (two time units per clock); one clock loop in step(); an FST trace can be dumped on demand
// for a window of clocks. Only sources that include a Verilated header use this template; tests
// get targets through the factories of targets.hpp.
#pragma once

// Verilator's own headers are not -Wextra clean.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <verilated.h>
#include <verilated_fst_c.h>
#if VM_COVERAGE
#include <verilated_cov.h>
#endif
#pragma GCC diagnostic pop

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "blinkspot/model/top_driver.hpp"

namespace blinkspot::cosim {

template <class V>
class RtlTarget : public model::PinTarget {
 public:
  RtlTarget() : ctx_(std::make_unique<VerilatedContext>()) {
    ctx_->traceEverOn(true);
    top_ = std::make_unique<V>(ctx_.get(), "TOP");
    top_->clk = 0;
    top_->rst_n = 0;
    top_->eval();
  }
  ~RtlTarget() override {
    close_trace();
    top_->final();
#if VM_COVERAGE
    // Coverage builds: each target writes its counts into $BLINKSPOT_COVERAGE_DIR (merged by
    // verilator_coverage in scripts/regress.sh).
    if (const char* dir = std::getenv("BLINKSPOT_COVERAGE_DIR")) {
      static int serial = 0;
      const std::string path = std::string(dir) + "/cov_" + std::to_string(::getpid()) + "_" +
                               std::to_string(serial++) + ".dat";
      ctx_->coveragep()->write(path.c_str());
    }
#endif
  }

  model::TopOutputs outputs() override {
    // (through a local pointer: the stores to o would make the compiler reload top_ for each
    // pin; the same for step)
    const V* const t = top_.get();
    model::TopOutputs o;
    o.s_axis_tready = t->s_axis_tready;
    o.m_axis_tdata = t->m_axis_tdata;
    o.m_axis_tvalid = t->m_axis_tvalid;
    o.m_axis_tlast = t->m_axis_tlast;
    o.m_axis_tuser = t->m_axis_tuser & 1u;
    o.s_axil_awready = t->s_axil_awready;
    o.s_axil_wready = t->s_axil_wready;
    o.s_axil_bresp = t->s_axil_bresp;
    o.s_axil_bvalid = t->s_axil_bvalid;
    o.s_axil_arready = t->s_axil_arready;
    o.s_axil_rdata = t->s_axil_rdata;
    o.s_axil_rresp = t->s_axil_rresp;
    o.s_axil_rvalid = t->s_axil_rvalid;
    return o;
  }

  void step(const model::TopInputs& in) override {
    V* const t = top_.get();
    t->rst_n = in.rst_n;
    t->s_axis_tdata = in.s_axis_tdata;
    t->s_axis_tvalid = in.s_axis_tvalid;
    t->s_axis_tuser = in.s_axis_tuser;
    t->s_axis_tlast = in.s_axis_tlast;
    t->m_axis_tready = in.m_axis_tready;
    t->s_axil_awaddr = in.s_axil_awaddr & 0xFFu;
    t->s_axil_awvalid = in.s_axil_awvalid;
    t->s_axil_wdata = in.s_axil_wdata;
    t->s_axil_wstrb = in.s_axil_wstrb & 0xFu;
    t->s_axil_wvalid = in.s_axil_wvalid;
    t->s_axil_bready = in.s_axil_bready;
    t->s_axil_araddr = in.s_axil_araddr & 0xFFu;
    t->s_axil_arvalid = in.s_axil_arvalid;
    t->s_axil_rready = in.s_axil_rready;
    if (trace_) {
      // Both edges, so that the trace shows the clock.
      top_->clk = 0;
      top_->eval();
      dump();
      ctx_->timeInc(1);
      top_->clk = 1;
      top_->eval();
      dump();
      ctx_->timeInc(1);
    } else {
      // One eval per clock (simulation speed, docs/results/performance.md "Verilated RTL"): the
      // design has no logic on the falling edge, so the eval at clk = 0 only recorded the clock's
      // previous value for Verilator's edge detection (and re-evaluated the input-combinational
      // logic, which the rising eval does again with the same inputs). Stating that previous
      // value saves the whole eval: the rising eval then sees its edge. The member is Verilator
      // 5's (checked with 5.006, the project's version; a Verilator without it fails to
      // compile here, not silently).
      top_->clk = 1;
      top_->rootp->__Vtrigrprev__TOP__clk = 0;
      top_->eval();
      ctx_->timeInc(2);
    }
    ++cycle_;
  }

  // Dumps clocks [from, to) of this target's life (its own clock count) to an FST file.
  void open_trace(const std::string& path, std::uint64_t from = 0,
                  std::uint64_t to = ~std::uint64_t{0}) {
    close_trace();
    trace_ = std::make_unique<VerilatedFstC>();
    top_->trace(trace_.get(), 99);
    trace_->open(path.c_str());
    from_ = from;
    to_ = to;
  }
  void close_trace() {
    if (trace_) {
      trace_->close();
      trace_.reset();
    }
  }
  std::uint64_t cycle() const { return cycle_; }
  V& top() { return *top_; }

 private:
  void dump() {
    if (trace_ && cycle_ >= from_ && cycle_ < to_) trace_->dump(ctx_->time());
  }

  std::unique_ptr<VerilatedContext> ctx_;
  std::unique_ptr<V> top_;
  std::unique_ptr<VerilatedFstC> trace_;
  std::uint64_t cycle_ = 0;
  std::uint64_t from_ = 0;
  std::uint64_t to_ = 0;
};

}  // namespace blinkspot::cosim
