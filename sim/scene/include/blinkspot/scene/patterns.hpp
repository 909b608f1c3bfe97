// patterns.hpp: the projector image sequences the simulator lights scenes with. BSP comes from
// the host (blinkspot/host/patterns.hpp, seed Eq. 4.1-4.4); MSP and GS are the baselines of
// seed section 4.3.1, generated here.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "blinkspot/host/patterns.hpp"
#include "blinkspot/scene/renderer.hpp"

namespace blinkspot::scene {

// The host's pattern parameters for a scene's spot layout and projector.
host::PatternParams host_pattern_params(const Scene& s);
// Empty when a host configuration's pattern section describes the scene's spot layout and
// projector (what `--config` of render, eval and scenes checks: records rendered from the scene
// decode with that configuration); else the first parameter that differs, both values.
std::string pattern_mismatch(const Scene& s, const host::PatternParams& config);
// The spots' IDs and projector centres (identical for BSP and MSP).
std::vector<SpotDef> spot_defs(const Scene& s);
// MSP: one image, every spot w_S (no blinking), at the BSP centres.
cv::Mat msp_pattern(const Scene& s);
// GS: `bits` Gray-code images over projector rows (the axis along which depth moves spots), most
// significant bit first; row v is lit in image i when bit (bits-1-i) of gray(v) is 1. The code
// unit is one projector row (the seed's 1-pixel minimum stripe width).
std::vector<cv::Mat> gray_patterns(const Scene& s);
// The sequence for a method ("bsp", "msp", "gs"): frame k shows element k % size.
std::vector<cv::Mat> pattern_sequence(const Scene& s, const std::string& method);

}  // namespace blinkspot::scene
