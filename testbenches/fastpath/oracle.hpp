// oracle.hpp: an independent model of the frame record, for testing the fast path. Cell moments
// straight from the pixels, OpenCV's connectedComponents (4-connectivity) on the map of active
// cells, moments summed per component, components sorted by the order of docs/interfaces.md
// section 2.1. Shares nothing with fast_path.cpp but the Record type.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "blinkspot/record.hpp"

namespace blinkspot::test {

// `frame` is CV_8UC1 (any step). Moments are summed in 64 bits; the oracle fails (throws) if a
// region's sum does not fit the record's 32-bit fields.
Record oracle_record(const cv::Mat& frame, int theta_b, int theta_l, std::uint32_t frame_index);

}  // namespace blinkspot::test
