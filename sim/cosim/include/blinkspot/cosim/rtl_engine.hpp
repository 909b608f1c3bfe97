// rtl_engine: the Verilated RTL (the MAX 2048 x 2048 build of blinkspot_top) as an Engine,
// driven by the same TopDriver as the C++ model's engine.
#pragma once

#include <memory>

#include "blinkspot/engine.hpp"

namespace blinkspot::cosim {

std::unique_ptr<Engine> make_rtl_engine();

}  // namespace blinkspot::cosim
