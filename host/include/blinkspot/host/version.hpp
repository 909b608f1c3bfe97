#pragma once

namespace blinkspot::host {

// The product version, as `blinkspot --version` prints it.
const char* version();

}  // namespace blinkspot::host
