#include "blinkspot/cosim/lockstep.hpp"

#include <cstdio>
#include <sstream>

#include "blinkspot/params.hpp"

namespace blinkspot::cosim {

std::string Mismatch::describe() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "frame %d, clock %llu: %s expected (model) 0x%08X, actual (rtl) 0x%08X", frame,
                static_cast<unsigned long long>(cycle), field.c_str(), expected, actual);
  return buf;
}

Lockstep::Lockstep(Build b, RtlFactory f) : rtl_(f(b)), model_(build_params(b)) {}

model::TopOutputs Lockstep::outputs() { return rtl_->outputs(); }

void Lockstep::step(const model::TopInputs& in) {
  model_.step(in);
  rtl_->step(in);
  ++cycle_;
  if (!mismatch_) compare(model_.outputs(), rtl_->outputs());
  // The model's twin of the RTL's formal assertion in bs_crc32 (a restart would lose a fold).
  if (!mismatch_ && model_.top().record_builder().crc().restart_violations() != 0)
    mismatch_ = Mismatch{cycle_, frame, "model: CRC restarted during a fold", 0, 1};
  // The model's twin of the RTL's formal assertion in bs_cell_accumulator (the line buffer's
  // registered write is never missed by the read a beat uses).
  if (!mismatch_ && model_.top().cell_accumulator().stale_reads() != 0)
    mismatch_ = Mismatch{cycle_, frame, "model: a cell's line-buffer read missed a write", 0, 1};
}

void Lockstep::compare(const model::TopOutputs& e, const model::TopOutputs& a) {
  auto check = [&](const char* name, std::uint32_t x, std::uint32_t y) {
    if (x != y && !mismatch_) mismatch_ = Mismatch{cycle_, frame, name, x, y};
  };
  check("s_axis_tready", e.s_axis_tready, a.s_axis_tready);
  check("m_axis_tvalid", e.m_axis_tvalid, a.m_axis_tvalid);
  if (e.m_axis_tvalid || a.m_axis_tvalid) {
    check("m_axis_tdata", e.m_axis_tdata, a.m_axis_tdata);
    check("m_axis_tlast", e.m_axis_tlast, a.m_axis_tlast);
    check("m_axis_tuser", e.m_axis_tuser, a.m_axis_tuser);
  }
  check("s_axil_awready", e.s_axil_awready, a.s_axil_awready);
  check("s_axil_wready", e.s_axil_wready, a.s_axil_wready);
  check("s_axil_bvalid", e.s_axil_bvalid, a.s_axil_bvalid);
  check("s_axil_bresp", e.s_axil_bresp, a.s_axil_bresp);
  check("s_axil_arready", e.s_axil_arready, a.s_axil_arready);
  check("s_axil_rvalid", e.s_axil_rvalid, a.s_axil_rvalid);
  check("s_axil_rdata", e.s_axil_rdata, a.s_axil_rdata);
  check("s_axil_rresp", e.s_axil_rresp, a.s_axil_rresp);
}

ScenarioResult run_lockstep(const std::string& name, Build b, std::uint64_t seed, const Scenario& s,
                            RtlFactory f, const std::string& trace_dir, std::uint64_t window) {
  ScenarioResult r;
  std::uint64_t bad_cycle = 0;
  {
    Lockstep ls(b, f);
    model::TopDriver d(ls, seed);
    std::string err;
    try {
      err = s(d, ls);
    } catch (const std::exception& ex) {
      err = std::string("exception: ") + ex.what();
    }
    r.cycles = ls.cycle();
    if (ls.mismatch()) {
      r.ok = false;
      r.message = ls.mismatch()->describe();
      bad_cycle = ls.mismatch()->cycle;
    } else if (!err.empty()) {
      r.ok = false;
      r.message = err;
      return r;
    } else {
      return r;
    }
  }
  // replay with a trace of the window around the first mismatch
  const std::uint64_t from = bad_cycle > window ? bad_cycle - window : 0;
  r.trace_path = trace_dir + "/" + name + ".fst";
  Lockstep ls(b, f);
  ls.rtl().open_trace(r.trace_path, from, bad_cycle + 16);
  model::TopDriver d(ls, seed);
  try {
    (void)s(d, ls);
  } catch (const std::exception&) {
  }
  ls.rtl().close_trace();
  return r;
}

std::string read_all_registers(model::TopDriver& d) {
  static const struct {
    const char* name;
    std::uint32_t addr;
  } regs[] = {
      {"ID", kRegId},
      {"VERSION", kRegVersion},
      {"MAX_SIZE", kRegMaxSize},
      {"MAX_LABELS", kRegMaxLabels},
      {"CONTROL", kRegControl},
      {"WIDTH", kRegWidth},
      {"HEIGHT", kRegHeight},
      {"THETA_B", kRegThetaB},
      {"THETA_L", kRegThetaL},
      {"STATUS", kRegStatus},
      {"FRAME_COUNT", kRegFrameCount},
      {"MALFORMED_COUNT", kRegMalformedCount},
      {"DROPPED_RECORDS", kRegDroppedRecords},
      {"EXHAUSTED_COUNT", kRegExhaustedCount},
      {"DROPPED_REGIONS", kRegDroppedRegions},
      {"RECORD_COUNT", kRegRecordCount},
      {"COMMAND", kRegCommand},
  };
  std::ostringstream os;
  for (const auto& r : regs) os << r.name << "=" << d.read(r.addr) << " ";
  return os.str();
}

}  // namespace blinkspot::cosim
