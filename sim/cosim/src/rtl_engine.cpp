// rtl_engine: the Verilated MAX 2048 x 2048 build of blinkspot_top as an Engine. Same driver,
// same register programming as cmodel/src/model_engine.cpp.
#include "blinkspot/cosim/rtl_engine.hpp"

#include <stdexcept>
#include <string>

#include "blinkspot/cosim/targets.hpp"
#include "blinkspot/params.hpp"

namespace blinkspot::cosim {

namespace {

constexpr std::uint32_t kControlEnable = 1u;  // CONTROL.ENABLE, MODE = records
constexpr int kResetCycles = 4;

class RtlEngine : public Engine {
 public:
  RtlEngine() : target_(make_rtl_target(Build::Max2k)), driver_(*target_) {
    driver_.reset(kResetCycles);
  }

  void configure(const EngineConfig& c) override {
    const auto p = build_params(Build::Max2k);
    check_engine_config(c, p.max_width, p.max_height);
    cfg_ = c;
    dirty_ = true;
  }

  void process_frame(const std::uint8_t* pixels, std::vector<std::uint32_t>& out) override {
    if (dirty_) {
      driver_.write(kRegWidth, static_cast<std::uint32_t>(cfg_.width));
      driver_.write(kRegHeight, static_cast<std::uint32_t>(cfg_.height));
      driver_.write(kRegThetaB, static_cast<std::uint32_t>(cfg_.theta_b));
      driver_.write(kRegThetaL, static_cast<std::uint32_t>(cfg_.theta_l));
      driver_.write(kRegControl, kControlEnable);
      dirty_ = false;
    }
    const auto words = model::run_record_frame(driver_, pixels, cfg_.width, cfg_.height);
    out.insert(out.end(), words.begin(), words.end());
  }

  std::string name() const override { return "rtl"; }
  int max_width() const override { return kLargestMaxWidth; }
  int max_height() const override { return kLargestMaxHeight; }

 private:
  std::unique_ptr<TraceableTarget> target_;
  model::TopDriver driver_;
  EngineConfig cfg_;
  bool dirty_ = true;
};

}  // namespace

std::unique_ptr<Engine> make_rtl_engine() { return std::make_unique<RtlEngine>(); }

}  // namespace blinkspot::cosim
