#include "blinkspot/host/version.hpp"

namespace blinkspot::host {

const char* version() { return "1.0.0"; }

}  // namespace blinkspot::host
