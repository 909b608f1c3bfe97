// host_consumer.hpp: the host application. It takes record bytes as they become visible in
// host memory and runs the real host library on them: the record reader (host::RecordParser:
// sync words, CRC, resynchronization) and, when set up, the reconstruction (host::Reconstructor:
// tracking, ID decoding, triangulation). Its compute time is modelled in simulated time (a
// fixed cost per frame plus a cost per region, defaults measured in docs/results/performance.md)
// so that "3D points ready" is a time on the board's clock; stalls stop it too. It notices
// every loss it can: gaps in frame_index, trailer flags and dropped_regions, parse errors, and
// at the end the frames missing after the last record (from FRAME_COUNT, read by the driver).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <systemc>
#include <vector>

#include "blinkspot/board/host_memory.hpp"
#include "blinkspot/board/probe.hpp"
#include "blinkspot/board/stall_model.hpp"
#include "blinkspot/host/reconstruct.hpp"
#include "blinkspot/host/record_reader.hpp"
#include "blinkspot/record.hpp"

namespace blinkspot::board {

class host_consumer : public sc_core::sc_module {
 public:
  // expected[k % expected.size()] is the fast path's record of camera frame k (its
  // frame_index aside).
  host_consumer(sc_core::sc_module_name name, host_memory& mem, const StallModel& stalls,
                std::int64_t t0_ps, double ns_per_frame, double ns_per_region,
                const std::vector<Record>& expected, const HostSetup& setup, bool keep_words,
                Probe& probe);
  ~host_consumer() override;

  // Records taken from host memory so far.
  std::uint64_t records() const { return records_; }
  // Nothing visible left to take and no computation in progress.
  bool idle() const;
  // End of run: the registers as the driver read them.
  void finish(const Counters& c);

 private:
  void run();
  void on_record(const Record& r, std::int64_t arrival_ps);
  void judge(FrameMeasure& m, const Record& r) const;
  void note_points(std::int64_t ready_ps);

  host_memory& mem_;
  const StallModel& stalls_;
  const std::int64_t t0_ps_;
  const double ns_per_frame_;
  const double ns_per_region_;
  const std::vector<Record>& expected_;
  const bool keep_words_;
  Probe& probe_;
  const bool count_points_;  // 3D points with a calibration, else identified spots
  std::unique_ptr<host::Reconstructor> rec_;
  host::RecordParser parser_;
  std::deque<MemoryChunk> chunks_;
  std::vector<host::FrameResult> results_;
  std::uint64_t records_ = 0;
  std::int64_t busy_until_ = 0;
  bool have_next_ = false;
  std::uint32_t next_index_ = 0;  // the frame_index the host expects next
  std::uint32_t pending_word_ = 0;
  unsigned pending_bytes_ = 0;
};

}  // namespace blinkspot::board
