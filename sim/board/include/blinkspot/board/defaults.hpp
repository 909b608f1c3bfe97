// defaults.hpp: every default of the virtual board in one place (docs/board.md explains each
// choice). The camera and clock are the thesis rig's; the DMA figures are those of a PCIe Gen2
// x4 DMA engine with 256-byte payloads; the host's compute time per region is the measured
// figure of docs/results/performance.md ("Host": 232-256 ns per region, the largest taken).
#pragma once

#include <cstdint>

namespace blinkspot::board::defaults {

// Camera head.
inline constexpr double kPixelClockHz = 151.2e6;  // 4 pixels per clock: 604.8 Mpixel/s
inline constexpr double kFps = 2000.0;            // the thesis rig's camera head
// Horizontal blanking after every line (clocks); the rest of the frame period is vertical
// blanking after the last line.
inline constexpr int kLineBlankingClocks = 16;
// Global shutter: the frame's readout (its first beat) starts this long after its exposure ends.
inline constexpr double kReadoutDelayUs = 0.0;
inline constexpr double kExposureUs = 100.0;
// Clocks between the end of reset and the camera's first beat: the host driver programs the
// registers in this window (five writes of a few clocks each).
inline constexpr int kCameraStartClocks = 256;
inline constexpr int kResetClocks = 4;

// Board FIFO between the core's m_axis and the DMA engine, in 32-bit words.
inline constexpr int kFifoDepthWords = 4096;

// DMA engine.
inline constexpr double kDmaMBps = 800.0;     // sustained PCIe write bandwidth, 10^6 bytes/s
inline constexpr int kDmaBurstBytes = 256;    // PCIe max payload
inline constexpr double kDmaLatencyUs = 1.0;  // posted write until visible in host memory
// Host memory ring the DMA writes into.
inline constexpr std::uint32_t kHostRingBytes = 64u << 20;

// Host consumer: modelled compute time of the host library per frame record. 256 ns per region
// was the library's largest measured figure when the board was built; it now measures 109-119 ns
// (docs/results/performance.md, Host), so the default errs on the slow side, which sizes the FIFO
// for the slower host (docs/results/board.md was measured with it).
inline constexpr double kHostNsPerRegion = 256.0;
inline constexpr double kHostNsPerFrame = 0.0;
// The host polls the status counters this often while it waits for the last records.
inline constexpr double kDrainPollUs = 20.0;
// A run fails if the last record has not arrived this long after the camera's last frame.
inline constexpr double kDrainTimeoutMs = 20.0;

// Periodic stalls: the first stall starts this many frame periods after the first beat.
inline constexpr double kStallPhaseFrames = 1.0;

// Synthetic spot grid input (grid:LXxLY): frame size, spot edge and brightness.
inline constexpr int kGridWidth = 512;
inline constexpr int kGridHeight = 512;
inline constexpr int kGridSpotPixels = 2;
inline constexpr std::uint8_t kGridSpotLevel = 200;
inline constexpr std::uint8_t kGridBackground = 10;

}  // namespace blinkspot::board::defaults
