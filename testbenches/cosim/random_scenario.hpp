// random_scenario: random frames through blinkspot_top in lockstep: random sizes, thresholds
// and modes, random tvalid bubbles, random m_axis backpressure with long stalls, AXI-Lite writes
// in the middle of frames, malformed frames of every kind. Pins are compared every clock by the
// Lockstep target; every record is checked (sync words, CRC) and, when complete, compared with
// the fast path; registers are read (and so compared) at frame ends.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "cosim_helpers.hpp"

namespace blinkspot::cosim::test {

struct RandomStats {
  std::uint64_t frames = 0;
  std::uint64_t records = 0;
  std::uint64_t exact = 0;       // complete records equal to the fast path
  std::uint64_t incomplete = 0;  // records with flags (entries checked where defined)
  std::uint64_t image_frames = 0;
  std::uint64_t malformed = 0;
  std::uint64_t tiny_burst_frames = 0;  // of `frames`: sent back to back in bursts, no blanking
  std::uint64_t tiny_burst_drops = 0;   // DROPPED_RECORDS counted during those bursts
  std::uint64_t cycles = 0;
};

inline std::string random_scenario(model::TopDriver& d, Lockstep& ls, int frames,
                                   std::uint64_t seed, RandomStats& st) {
  std::mt19937_64 rng(seed);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto coin = [&](double p) { return std::bernoulli_distribution(p)(rng); };
  d.reset();
  Config c;
  auto new_geometry = [&] {
    c.width = coin(0.05) ? kDefaultMaxWidth : kCellSize * pick(4, 32);
    c.height = kCellSize * pick(1, coin(0.1) ? 64 : 12);
  };
  auto new_thresholds = [&] {
    c.theta_b = coin(0.8) ? pick(30, 200) : pick(0, 255);
    c.theta_l = coin(0.7) ? pick(1, 4) : pick(1, kMaxThetaL);
  };
  new_geometry();
  new_thresholds();
  program(d, c);
  std::map<std::uint32_t, std::pair<Frame, int>> sent;  // frame index -> (frame, mode)
  std::uint32_t next_index = 0;
  const std::size_t from = d.received.size();

  // Checks the records received since the last check (image words are not records: only the
  // words from a header sync to a tlast count).
  // A frame cut short by an "early start of frame" is only closed by the next start of frame:
  // its record may still be open at a check (it is checked at the next one).
  std::size_t checked = from;
  bool last_truncated = false;
  auto check_records = [&]() -> std::string {
    std::vector<std::vector<std::uint32_t>> recs;
    bool in_rec = false;
    std::size_t open_at = 0;
    for (std::size_t i = checked; i < d.received.size(); ++i) {
      const auto& w = d.received[i];
      if (!in_rec && !w.user && w.data == kSyncHeader) {
        in_rec = true;
        open_at = i;
        recs.emplace_back();
      }
      if (in_rec) {
        recs.back().push_back(w.data);
        if (w.last) in_rec = false;
      }
    }
    checked = d.received.size();
    if (in_rec) {
      if (!last_truncated) return std::string("a record without its trailer");
      checked = open_at;
      recs.pop_back();
    }
    for (const auto& words : recs) {
      Record r;
      const std::string pe = parse_record(words, r);
      if (!pe.empty()) return "invalid record: " + pe;
      ++st.records;
      const auto it = sent.find(r.frame_index);
      if (it == sent.end())
        return "record with unknown frame_index " + std::to_string(r.frame_index);
      const Frame& f = it->second.first;
      if (it->second.second < 0 || r.width != f.width || r.height != f.height) {
        if (!(r.flags & (1u << kFlagMalformed)) && it->second.second < 0 &&
            (r.width != f.width || r.height != f.height))
          return "geometry differs";
        ++st.incomplete;
        continue;
      }
      Config rc;
      rc.width = r.width;
      rc.height = r.height;
      rc.theta_b = r.theta_b;
      rc.theta_l = r.theta_l;
      const Record want = expected_record(f, rc, r.frame_index);
      if (r.flags == 0) {
        const std::string e = diff_words(words, serialize_words(want));
        if (!e.empty()) return "frame " + std::to_string(r.frame_index) + ": " + e;
        ++st.exact;
      } else {
        ++st.incomplete;
        if (r.flags == (1u << kFlagRegionsDropped)) {
          if (r.regions.size() + r.dropped_regions != want.regions.size())
            return "frame " + std::to_string(r.frame_index) + ": sent " +
                   std::to_string(r.regions.size()) + " + dropped " +
                   std::to_string(r.dropped_regions) + " != regions " +
                   std::to_string(want.regions.size());
        }
      }
    }
    return "";
  };

  for (int i = 0; i < frames; ++i) {
    ls.frame = i;
    // COMMAND.CLEAR_COUNTERS (frame indices restart at 0) or a frame while disabled
    if (coin(0.02) && !last_truncated) {
      d.timing = model::DriverTiming{};
      drain(d, 5000);
      const std::string e = check_records();
      if (!e.empty() || ls.mismatch()) return e;
      d.write(kRegCommand, 1);
      sent.clear();
      next_index = 0;
    }
    // A burst of tiny frames (one or two cell rows) back to back without blanking: the labeler's
    // descriptor queue fills, and the frames it cannot take are dropped whole and counted
    // (docs/labeler.md section 6). The frames it does take must come out exact.
    if (coin(0.01) && c.mode == kModeRecords && !last_truncated) {
      d.timing = model::DriverTiming{};  // every beat valid, m_axis_tready 1: no blanking at all
      drain(d, 5000);                    // the records before the burst are all out or dropped
      const Config saved = c;
      const std::uint32_t dropped_before = d.read(kRegDroppedRecords);
      const std::uint32_t records_before = d.read(kRegRecordCount);
      c.width = kMinWidth;
      c.height = kCellSize * pick(1, 2);
      program(d, c);
      const int burst = pick(30, 60);
      for (int k = burst; k > 0; --k) {
        Frame t = random_spots(rng, c.width, c.height, pick(0, 3));
        d.queue_beats(model::frame_beats(t.px.data(), c.width, c.height));
        sent[next_index++] = {std::move(t), c.mode};
        ++st.frames;
        ++st.tiny_burst_frames;
      }
      d.run_until([&] { return d.beats_pending() == 0; }, 10000000);
      drain(d, 5000);  // every record of the burst out (m_axis_tready is 1 here)
      // every frame of the burst either sent its record or was counted as dropped
      const std::uint32_t dropped = d.read(kRegDroppedRecords) - dropped_before;
      const std::uint32_t recorded = d.read(kRegRecordCount) - records_before;
      if (recorded + dropped != static_cast<std::uint32_t>(burst))
        return "burst of " + std::to_string(burst) + " tiny frames: " + std::to_string(recorded) +
               " records + " + std::to_string(dropped) + " dropped";
      st.tiny_burst_drops += dropped;
      c = saved;
      program(d, c);
    }
    // pin timing for this frame
    d.timing.in_valid_prob = coin(0.5) ? 1.0 : (coin(0.5) ? 0.7 : 0.25);
    d.timing.out_ready_prob = coin(0.5) ? 1.0 : (coin(0.5) ? 0.8 : 0.2);
    d.timing.stall_start_prob = coin(0.2) ? 0.0005 : 0.0;
    d.timing.stall_min = 50;
    d.timing.stall_max = coin(0.3) ? 6000 : 800;
    d.timing.axil_ready_prob = coin(0.7) ? 1.0 : 0.5;
    // configuration between frames (all beats sent: takes effect at this frame's SOF)
    if (coin(0.15)) {
      d.run_until([&] { return d.beats_pending() == 0; }, 10000000);
      if (coin(0.5)) new_geometry();
      new_thresholds();
      c.mode = coin(0.85) ? kModeRecords : (coin(0.5) ? kModeRaw : kModeBinary);
      program(d, c);
    }
    // a frame while disabled (after any configuration change above, which enables)
    bool disabled = false;
    if (coin(0.02)) {
      d.run_until([&] { return d.beats_pending() == 0; }, 10000000);
      Config off = c;
      off.enable = false;
      d.write(kRegControl, control_value(off));
      disabled = true;
    }
    Frame f;
    const int kind = pick(0, 9);
    if (kind < 6)
      f = random_spots(rng, c.width, c.height, pick(0, c.width * c.height / 64 + 1));
    else if (kind < 8)
      f = random_noise(rng, c.width, c.height, coin(0.5) ? 0.1 : 0.5);
    else if (kind < 9)
      f = cell_checkerboard(c.width, c.height);
    else
      f = Frame(c.width, c.height, static_cast<std::uint8_t>(pick(0, 255)));
    auto beats = model::frame_beats(f.px.data(), c.width, c.height);
    const std::size_t bpl = static_cast<std::size_t>(c.width / kPixelsPerBeat);
    bool malformed = false;
    bool truncated = false;
    if (coin(0.06)) {
      malformed = true;
      const std::size_t at = static_cast<std::size_t>(pick(0, static_cast<int>(beats.size()) - 1));
      switch (pick(0, 3)) {
        case 0:
          beats[at].last = !beats[at].last;
          break;  // short or long line
        case 1:
          beats.resize(at + 1);
          truncated = true;
          break;  // early start of the next frame
        case 2:   // missing SOF after a complete frame
          for (int k = pick(1, 20); k > 0; --k) beats.push_back(model::StreamBeat{0, false, false});
          break;
        default:
          beats[0].last = true;
          break;  // tlast on the first beat
      }
      (void)bpl;
    }
    if (std::getenv("BS_RANDOM_DEBUG"))
      std::fprintf(stderr, "frame %d: %dx%d mode %d disabled %d malformed %d beats %zu\n", i,
                   c.width, c.height, c.mode, disabled, malformed, beats.size());
    if (!disabled) {
      sent[next_index] = {f, malformed ? -1 : c.mode};
      ++next_index;
    }
    ++st.frames;
    if (c.mode != kModeRecords) ++st.image_frames;
    if (malformed) ++st.malformed;
    d.queue_beats(beats);
    last_truncated = truncated && !disabled;
    // an AXI-Lite write in the middle of the frame (thresholds: the header tells what applied)
    if (coin(0.2)) {
      d.run(static_cast<std::uint64_t>(pick(1, static_cast<int>(beats.size()))));
      new_thresholds();
      d.post_write(kRegThetaB, static_cast<std::uint32_t>(c.theta_b));
      d.post_write(kRegThetaL, static_cast<std::uint32_t>(c.theta_l));
      if (coin(0.3)) d.post_write(kRegStatus, 0x3Fu);  // RW1C of every sticky bit
      if (coin(0.2)) d.post_write(kRegWidth, 13u);     // rejected
    }
    // every register read at the frame's end (compared pin by pin): blocking after the last
    // beat, or posted so that the reads overlap the next frame
    if (coin(0.3)) {
      d.run_until([&] { return d.beats_pending() == 0; }, 10000000);
      d.run(static_cast<std::uint64_t>(pick(0, 3000)));
      (void)read_all_registers(d);
      const std::uint32_t fc = d.read(kRegFrameCount);
      if (fc != next_index)
        return "FRAME_COUNT " + std::to_string(fc) + ", expected " + std::to_string(next_index) +
               " after frame " + std::to_string(i) + (disabled ? " (disabled)" : "") +
               (malformed ? " (malformed)" : "");
    } else {
      d.run_until([&] { return d.beats_pending() == 0; }, 10000000);
      for (std::uint32_t a = kRegId; a <= kRegCommand; a += 4) d.post_read(a);
    }
    d.axil_results.clear();
    if (disabled) {
      d.run_until([&] { return d.beats_pending() == 0; }, 10000000);
      d.write(kRegControl, control_value(c));
    }
    if (ls.mismatch()) return "";
  }
  d.timing = model::DriverTiming{};
  drain(d, 20000);
  (void)read_all_registers(d);
  st.cycles += d.cycle();
  if (ls.mismatch()) return "";

  if (ls.model().out_fifo().lost_pushes() != 0 ||
      ls.model().record_builder().item_fifo().lost_pushes() != 0)
    return "a push into a full FIFO (the drop policy let a word or an item overflow)";
  return check_records();
}

}  // namespace blinkspot::cosim::test
