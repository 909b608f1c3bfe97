// host_driver.cpp: register programming and end-of-run accounting (host_driver.hpp).
#include "blinkspot/board/host_driver.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "blinkspot/board/tlm_access.hpp"
#include "blinkspot/params.hpp"

namespace blinkspot::board {
namespace {

constexpr double kPsPerUs = 1e6;
constexpr double kPsPerMs = 1e9;
constexpr std::uint32_t kControlEnableRecords = 1u;  // ENABLE, MODE = records

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08X", v);
  return b;
}

}  // namespace

host_driver::host_driver(sc_core::sc_module_name name, const DriverSetup& setup,
                         camera_head& camera, host_consumer& consumer, Probe& probe)
    : sc_module(name), setup_(setup), camera_(camera), consumer_(consumer), probe_(probe) {
  SC_HAS_PROCESS(host_driver);
  SC_THREAD(run);
}

void host_driver::fail(const std::string& message) {
  if (probe_.result->error.empty()) probe_.result->error = message;
  sc_core::sc_stop();
}

std::uint32_t host_driver::read(std::uint32_t addr) {
  std::uint32_t v = 0;
  sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
  if (!blocking_access(socket, tlm::TLM_READ_COMMAND, addr, reinterpret_cast<unsigned char*>(&v),
                       sizeof v, delay))
    throw std::runtime_error("register read at " + hex(addr) + " answered an error");
  return v;
}

void host_driver::write(std::uint32_t addr, std::uint32_t value) {
  sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
  if (!blocking_access(socket, tlm::TLM_WRITE_COMMAND, addr,
                       reinterpret_cast<unsigned char*>(&value), sizeof value, delay))
    throw std::runtime_error("register write of " + std::to_string(value) + " to " + hex(addr) +
                             " was rejected (SLVERR)");
}

void host_driver::run() {
  try {
    for (std::uint64_t i = 0; i <= setup_.reset_clocks; ++i) wait(clk.posedge_event());
    wait(clk.negedge_event());
    const std::uint32_t id = read(kRegId);
    if (id != kIdValue) throw std::runtime_error("ID register reads " + hex(id));
    write(kRegWidth, static_cast<std::uint32_t>(setup_.width));
    write(kRegHeight, static_cast<std::uint32_t>(setup_.height));
    write(kRegThetaB, static_cast<std::uint32_t>(setup_.theta_b));
    write(kRegThetaL, static_cast<std::uint32_t>(setup_.theta_l));
    write(kRegControl, kControlEnableRecords);
    if (static_cast<std::int64_t>(sc_core::sc_time_stamp().value()) >= setup_.camera_start_ps)
      throw std::runtime_error("the registers were not programmed before the camera started");

    if (!probe_.camera_done) wait(camera_.done_event());
    const sc_core::sc_time poll(std::llround(setup_.poll_us * kPsPerUs), sc_core::SC_PS);
    const std::int64_t deadline = static_cast<std::int64_t>(sc_core::sc_time_stamp().value()) +
                                  std::llround(setup_.timeout_ms * kPsPerMs);
    while (true) {
      // STATUS.BUSY = 0: every word of every frame has left the core (docs/interfaces.md 3.1);
      // the records it counted must then reach host memory through the board FIFO and DMA.
      const bool core_busy = (read(kRegStatus) & (1u << kStatusBusy)) != 0;
      if (!core_busy && consumer_.records() >= read(kRegRecordCount)) break;
      if (static_cast<std::int64_t>(sc_core::sc_time_stamp().value()) > deadline)
        throw std::runtime_error(
            std::string("the last records did not reach the host in time (STATUS.BUSY ") +
            (core_busy ? "1" : "0") + ", FRAME_COUNT " + std::to_string(read(kRegFrameCount)) +
            ", RECORD_COUNT " + std::to_string(read(kRegRecordCount)) + ", DROPPED_RECORDS " +
            std::to_string(read(kRegDroppedRecords)) + ", records in host memory " +
            std::to_string(consumer_.records()) + ")");
      wait(poll);
    }
    // The host finishes its backlog (bounded: its compute time is a model).
    while (!consumer_.idle()) wait(poll);
    Counters& c = probe_.result->counters;
    c.status = read(kRegStatus);
    c.frame_count = read(kRegFrameCount);
    c.malformed_count = read(kRegMalformedCount);
    c.dropped_records = read(kRegDroppedRecords);
    c.exhausted_count = read(kRegExhaustedCount);
    c.dropped_regions = read(kRegDroppedRegions);
    c.record_count = read(kRegRecordCount);
    consumer_.finish(c);
    sc_core::sc_stop();
  } catch (const std::exception& e) {
    fail(std::string("host driver: ") + e.what());
  }
}

}  // namespace blinkspot::board
