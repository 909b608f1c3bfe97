// model_engine: the cycle-accurate C++ model of blinkspot_top as an Engine. It drives the
// model's pins with the same TopDriver that drives the Verilated RTL (sim/cosim): programs the
// registers over AXI4-Lite, feeds each frame 4 pixels per clock and drains m_axis with
// tready = 1.
#include <memory>
#include <stdexcept>
#include <string>

#include "blinkspot/engine.hpp"
#include "blinkspot/model/top_driver.hpp"
#include "blinkspot/params.hpp"

namespace blinkspot {

namespace {

constexpr std::uint32_t kControlEnable = 1u;  // CONTROL.ENABLE, MODE = records
constexpr int kResetCycles = 4;

class ModelEngine : public Engine {
 public:
  ModelEngine(int max_width, int max_height, int max_labels)
      : target_(make_params(max_width, max_height, max_labels)), driver_(target_) {
    driver_.reset(kResetCycles);
  }

  void configure(const EngineConfig& cfg) override {
    check_engine_config(cfg, max_width(), max_height());
    cfg_ = cfg;
    dirty_ = true;
  }

  void process_frame(const std::uint8_t* pixels, std::vector<std::uint32_t>& out) override {
    if (dirty_) program();
    const auto words = model::run_record_frame(driver_, pixels, cfg_.width, cfg_.height);
    out.insert(out.end(), words.begin(), words.end());
  }

  std::string name() const override { return "model"; }
  int max_width() const override { return target_.top().params().max_width; }
  int max_height() const override { return target_.top().params().max_height; }

 private:
  static model::TopParams make_params(int w, int h, int labels) {
    model::TopParams p;
    p.max_width = w;
    p.max_height = h;
    p.max_labels = labels;
    return p;
  }

  void program() {
    driver_.write(kRegWidth, static_cast<std::uint32_t>(cfg_.width));
    driver_.write(kRegHeight, static_cast<std::uint32_t>(cfg_.height));
    driver_.write(kRegThetaB, static_cast<std::uint32_t>(cfg_.theta_b));
    driver_.write(kRegThetaL, static_cast<std::uint32_t>(cfg_.theta_l));
    driver_.write(kRegControl, kControlEnable);
    dirty_ = false;
  }

  model::ModelPinTarget target_;
  model::TopDriver driver_;
  EngineConfig cfg_;
  bool dirty_ = true;
};

}  // namespace

std::unique_ptr<Engine> make_model_engine(int max_width, int max_height, int max_labels) {
  return std::make_unique<ModelEngine>(max_width, max_height, max_labels);
}

}  // namespace blinkspot
