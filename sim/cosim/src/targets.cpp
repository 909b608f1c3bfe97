// The Verilated builds of blinkspot_top (sim/cosim/CMakeLists.txt verilates each with its own
// prefix and parameters) behind one factory.
#include "blinkspot/cosim/targets.hpp"

#include <stdexcept>

// rtl_target.hpp first: it includes Verilator's headers with their warnings silenced.
#include "blinkspot/cosim/rtl_target.hpp"
// The Verilated builds.
#include "Vblinkspot_top.h"
#include "Vblinkspot_top___024root.h"  // the model's root, for RtlTarget::step's edge
#include "Vblinkspot_top_fifo.h"
#include "Vblinkspot_top_fifo___024root.h"
#if !BLINKSPOT_COSIM_DEFAULT_ONLY
#include "Vblinkspot_top_2k.h"
#include "Vblinkspot_top_2k___024root.h"
#include "Vblinkspot_top_lab.h"
#include "Vblinkspot_top_lab___024root.h"
#endif
#include "blinkspot/params.hpp"

namespace blinkspot::cosim {

namespace {
template <class V>
class Traceable : public TraceableTarget {
 public:
  model::TopOutputs outputs() override { return t_.outputs(); }
  void step(const model::TopInputs& in) override { t_.step(in); }
  void open_trace(const std::string& path, std::uint64_t from, std::uint64_t to) override {
    t_.open_trace(path, from, to);
  }
  void close_trace() override { t_.close_trace(); }

 private:
  RtlTarget<V> t_;
};
}  // namespace

model::TopParams build_params(Build b) {
  model::TopParams p;
  if (b == Build::SmallLabels) p.max_labels = kSmallMaxLabels;
  if (b == Build::SmallFifos) {
    p.out_fifo_depth = kSmallOutFifo;
    p.item_fifo_depth = kSmallItemFifo;
  }
  if (b == Build::Max2k) {
    p.max_width = kLargestMaxWidth;
    p.max_height = kLargestMaxHeight;
  }
  return p;
}

std::unique_ptr<TraceableTarget> make_rtl_target(Build b) {
  switch (b) {
    case Build::Default:
      return std::make_unique<Traceable<Vblinkspot_top>>();
    case Build::SmallFifos:
      return std::make_unique<Traceable<Vblinkspot_top_fifo>>();
#if !BLINKSPOT_COSIM_DEFAULT_ONLY
    case Build::SmallLabels:
      return std::make_unique<Traceable<Vblinkspot_top_lab>>();
    case Build::Max2k:
      return std::make_unique<Traceable<Vblinkspot_top_2k>>();
#else
    default:
      break;  // the coverage build instruments the default build only
#endif
  }
  throw std::invalid_argument("unknown build");
}

}  // namespace blinkspot::cosim
