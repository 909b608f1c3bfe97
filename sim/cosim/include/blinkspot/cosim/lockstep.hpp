// lockstep: the RTL and the C++ model driven with identical pins every clock, every output pin
// compared every clock. A scenario is a deterministic function of a driver (its own random
// generator included), so a failing scenario can be replayed with an FST trace of the window
// around the first mismatch.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "blinkspot/cosim/targets.hpp"
#include "blinkspot/model/top_driver.hpp"

namespace blinkspot::cosim {

struct Mismatch {
  std::uint64_t cycle = 0;
  int frame = 0;  // the scenario's frame counter (Lockstep::frame) at the mismatch
  std::string field;
  std::uint32_t expected = 0;  // C++ model
  std::uint32_t actual = 0;    // RTL
  std::string describe() const;
};

class Lockstep : public model::PinTarget {
 public:
  Lockstep(Build b, RtlFactory f = &make_rtl_target);
  model::TopOutputs outputs() override;
  void step(const model::TopInputs& in) override;

  const std::optional<Mismatch>& mismatch() const { return mismatch_; }
  // The scenario's frame number, reported with a mismatch.
  int frame = 0;
  TraceableTarget& rtl() { return *rtl_; }
  const model::blinkspot_top& model() const { return model_.top(); }
  std::uint64_t cycle() const { return cycle_; }

 private:
  void compare(const model::TopOutputs& e, const model::TopOutputs& a);

  std::unique_ptr<TraceableTarget> rtl_;
  model::ModelPinTarget model_;
  std::optional<Mismatch> mismatch_;
  std::uint64_t cycle_ = 0;
};

// A scenario: drives `d` (whose target is `ls`) and may check results itself (returning an
// error text, empty when fine).
using Scenario = std::function<std::string(model::TopDriver& d, Lockstep& ls)>;

struct ScenarioResult {
  bool ok = true;
  std::string message;     // the first mismatch or the scenario's own error
  std::string trace_path;  // FST of the window around the mismatch, when one was written
  std::uint64_t cycles = 0;
};

// Runs a scenario in lockstep; the driver is seeded with `seed`. On a pin mismatch the
// scenario is replayed with an FST trace of [mismatch - window, mismatch + 16) clocks written
// to `trace_dir`/<name>.fst. The scenario stops at the first mismatch.
ScenarioResult run_lockstep(const std::string& name, Build b, std::uint64_t seed, const Scenario& s,
                            RtlFactory f = &make_rtl_target, const std::string& trace_dir = ".",
                            std::uint64_t window = 2000);

// Reads every register of docs/interfaces.md section 3 through the driver (in lockstep, every
// read data pin is compared too) and returns them as "NAME=value" text, for messages.
std::string read_all_registers(model::TopDriver& d);

}  // namespace blinkspot::cosim
