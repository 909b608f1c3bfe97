// Directed co-simulation tests: the Verilated blinkspot_top and its C++ model in lockstep
// (every output pin compared every clock, an FST of the window around the first mismatch), and
// the records compared with the fast path.
#include <algorithm>
#include <catch2/catch.hpp>

#include "cosim_helpers.hpp"

using namespace blinkspot;
using namespace blinkspot::cosim;
using namespace blinkspot::cosim::test;

namespace {

constexpr std::uint32_t kSlverr = 2;
constexpr std::uint64_t kSeed = 7;

#define REQUIRE_LOCKSTEP(name, build, seed, ...)                                         \
  do {                                                                                   \
    const ScenarioResult r_ = run_lockstep(name, build, seed, __VA_ARGS__);              \
    INFO(r_.message << (r_.trace_path.empty() ? "" : " (trace " + r_.trace_path + ")")); \
    REQUIRE(r_.ok);                                                                      \
  } while (0)

#define CHECK_OR_RETURN(cond, text)        \
  do {                                     \
    if (!(cond)) return std::string(text); \
  } while (0)

// Sends a frame, waits for its record and compares it with the fast path.
std::string frame_exact(model::TopDriver& d, const Frame& f, const Config& c, std::uint32_t index) {
  const std::size_t from = d.received.size();
  d.queue_beats(model::frame_beats(f.px.data(), f.width, f.height));
  if (!wait_records(d, from, 1)) return "no record for frame " + std::to_string(index);
  const auto recs =
      split_records({d.received.begin() + static_cast<std::ptrdiff_t>(from), d.received.end()});
  const std::string e = diff_words(recs.at(0), expected_words(f, c, index));
  return e.empty() ? e : "frame " + std::to_string(index) + ": " + e;
}

std::uint32_t status_bit(int b) { return 1u << b; }

}  // namespace

TEST_CASE("black and white frames and single pixels at corners and edges give exact records",
          "[cosim]") {
  REQUIRE_LOCKSTEP("basic_frames", Build::Default, kSeed,
                   [](model::TopDriver& d, Lockstep& ls) -> std::string {
                     d.reset();
                     Config c;
                     c.width = 64;
                     c.height = 32;
                     program(d, c);
                     std::vector<Frame> frames;
                     frames.emplace_back(c.width, c.height, kBlack);
                     frames.emplace_back(c.width, c.height, kWhite);
                     const int w = c.width - 1, h = c.height - 1;
                     const int pts[][2] = {{0, 0},     {w, 0},     {0, h},     {w, h}, {w / 2, 0},
                                           {0, h / 2}, {w, h / 2}, {w / 2, h}, {5, 6}};
                     for (const auto& p : pts) {
                       frames.emplace_back(c.width, c.height, kBlack);
                       frames.back().at(p[0], p[1]) = kWhite;
                     }
                     std::uint32_t idx = 0;
                     for (const auto& f : frames) {
                       ls.frame = static_cast<int>(idx);
                       const std::string e = frame_exact(d, f, c, idx++);
                       if (!e.empty()) return e;
                     }
                     return "";
                   });
}

TEST_CASE("full-size 512x512 black and white frames give exact records", "[cosim]") {
  REQUIRE_LOCKSTEP("full_size", Build::Default, kSeed,
                   [](model::TopDriver& d, Lockstep& ls) -> std::string {
                     d.reset();
                     Config c;
                     c.width = kDefaultMaxWidth;
                     c.height = kDefaultMaxHeight;
                     program(d, c);
                     ls.frame = 0;
                     std::string e = frame_exact(d, Frame(c.width, c.height, kBlack), c, 0);
                     if (!e.empty()) return e;
                     ls.frame = 1;
                     return frame_exact(d, Frame(c.width, c.height, kWhite), c, 1);
                   });
}

TEST_CASE("a 512x512 checkerboard of active cells gives 8192 exact regions", "[cosim]") {
  REQUIRE_LOCKSTEP(
      "checkerboard", Build::Default, kSeed, [](model::TopDriver& d, Lockstep&) -> std::string {
        d.reset();
        Config c;
        c.width = kDefaultMaxWidth;
        c.height = kDefaultMaxHeight;
        program(d, c);
        const Frame f = cell_checkerboard(c.width, c.height);
        const std::size_t from = d.received.size();
        const std::string e = frame_exact(d, f, c, 0);
        if (!e.empty()) return e;
        Record r;
        const auto recs = split_records(
            {d.received.begin() + static_cast<std::ptrdiff_t>(from), d.received.end()});
        const std::string pe = parse_record(recs.at(0), r);
        CHECK_OR_RETURN(pe.empty(), pe);
        CHECK_OR_RETURN(r.regions.size() == 8192, "not 8192 regions");
        CHECK_OR_RETURN(r.flags == 0, "flags set");
        return "";
      });
}

namespace {

enum class Malform { ShortLine, LongLine, EarlySof, MissingSof, SofWithTlast };

// Frame 0 malformed, frame 1 well formed and exact; the malformed event counted once.
std::string malformed_scenario(model::TopDriver& d, Lockstep& ls, Malform m, int mode) {
  d.reset();
  Config c;
  c.width = 64;
  c.height = 32;
  c.mode = mode;
  program(d, c);
  std::mt19937_64 rng(3);
  const Frame f0 = random_spots(rng, c.width, c.height, 12);
  const Frame f1 = random_spots(rng, c.width, c.height, 12);
  auto beats = model::frame_beats(f0.px.data(), c.width, c.height);
  const std::size_t bpl = static_cast<std::size_t>(c.width / kPixelsPerBeat);
  bool second_is_frame = true;
  switch (m) {
    case Malform::ShortLine:
      beats[9 * bpl + 3].last = true;
      break;
    case Malform::LongLine:
      beats[13 * bpl + bpl - 1].last = false;
      break;
    case Malform::EarlySof:
      beats.resize(beats.size() * 2 / 5);
      break;
    case Malform::MissingSof:
      for (int i = 0; i < 10; ++i) beats.push_back(model::StreamBeat{0xFFFFFFFFu, false, i == 9});
      break;
    case Malform::SofWithTlast:
      beats[0].last = true;
      break;
  }
  (void)second_is_frame;
  const std::size_t from = d.received.size();
  ls.frame = 0;
  d.queue_beats(beats);
  ls.frame = 1;
  d.queue_beats(model::frame_beats(f1.px.data(), c.width, c.height));
  drain(d);
  const std::uint32_t malformed = d.read(kRegMalformedCount);
  const std::uint32_t status = d.read(kRegStatus);
  const std::uint32_t frames = d.read(kRegFrameCount);
  CHECK_OR_RETURN(malformed == 1, "MALFORMED_COUNT " + std::to_string(malformed) + " != 1");
  CHECK_OR_RETURN(status & status_bit(kStatusMalformed), "STATUS.MALFORMED not set");
  CHECK_OR_RETURN(frames == 2, "FRAME_COUNT " + std::to_string(frames) + " != 2");
  std::vector<model::OutWord> got(d.received.begin() + static_cast<std::ptrdiff_t>(from),
                                  d.received.end());
  if (mode != kModeRecords) {
    // image: frame 1 arrives whole after whatever frame 0 sent
    const std::size_t n1 = bpl * static_cast<std::size_t>(c.height);
    CHECK_OR_RETURN(got.size() >= n1, "image frame 1 incomplete");
    const auto want = model::frame_beats(f1.px.data(), c.width, c.height);
    for (std::size_t i = 0; i < n1; ++i) {
      const auto& g = got[got.size() - n1 + i];
      if (mode == kModeRaw &&
          (g.data != want[i].data || g.user != want[i].user || g.last != want[i].last))
        return "image frame 1 beat " + std::to_string(i) + " differs";
    }
    return "";
  }
  const auto recs = split_records(got);
  CHECK_OR_RETURN(recs.size() == 2, "expected 2 records, got " + std::to_string(recs.size()));
  Record r0;
  const std::string pe = parse_record(recs[0], r0);
  CHECK_OR_RETURN(pe.empty(), "record 0: " + pe);
  if (m == Malform::MissingSof) {
    const std::string e = diff_words(recs[0], expected_words(f0, c, 0));
    CHECK_OR_RETURN(e.empty(), "the complete frame before the missing SOF must stand: " + e);
  } else {
    CHECK_OR_RETURN(r0.flags & (1u << kFlagMalformed), "record 0 without MALFORMED");
  }
  const std::string e1 = diff_words(recs[1], expected_words(f1, c, 1));
  CHECK_OR_RETURN(e1.empty(), "frame after the malformed one: " + e1);
  return "";
}

}  // namespace

TEST_CASE("malformed frames of every kind abort with MALFORMED and the next frame is exact",
          "[cosim]") {
  const struct {
    const char* name;
    Malform m;
  } kinds[] = {{"short_line", Malform::ShortLine},
               {"long_line", Malform::LongLine},
               {"early_sof", Malform::EarlySof},
               {"missing_sof", Malform::MissingSof},
               {"sof_with_tlast", Malform::SofWithTlast}};
  for (const auto& k : kinds) {
    for (int mode : {kModeRecords, kModeRaw}) {
      SECTION(std::string(k.name) + (mode == kModeRecords ? " records" : " raw image")) {
        REQUIRE_LOCKSTEP(std::string("malformed_") + k.name, Build::Default, kSeed,
                         [&](model::TopDriver& d, Lockstep& ls) {
                           return malformed_scenario(d, ls, k.m, mode);
                         });
      }
    }
  }
}

TEST_CASE("register writes in the middle of a frame take effect at the next start of frame",
          "[cosim]") {
  REQUIRE_LOCKSTEP("midframe_writes", Build::Default, kSeed, [](model::TopDriver& d, Lockstep& ls) {
    d.reset();
    Config c;
    c.width = 64;
    c.height = 32;
    program(d, c);
    std::mt19937_64 rng(5);
    Frame f0 = random_spots(rng, c.width, c.height, 16);
    const std::size_t from = d.received.size();
    d.queue_beats(model::frame_beats(f0.px.data(), c.width, c.height));
    d.run(100);  // inside frame 0
    Config c1 = c;
    c1.theta_b = 120;
    c1.theta_l = 3;
    c1.width = 32;
    d.post_write(kRegThetaB, static_cast<std::uint32_t>(c1.theta_b));
    d.post_write(kRegThetaL, static_cast<std::uint32_t>(c1.theta_l));
    d.post_write(kRegWidth, static_cast<std::uint32_t>(c1.width));
    d.post_read(kRegThetaB);
    CHECK_OR_RETURN(d.beats_pending() > 0, "frame 0 ended before the writes");
    if (!wait_records(d, from, 1)) return std::string("no record 0");
    ls.frame = 1;
    Frame f1 = random_spots(rng, c1.width, c1.height, 10);
    d.queue_beats(model::frame_beats(f1.px.data(), c1.width, c1.height));
    if (!wait_records(d, from, 2)) return std::string("no record 1");
    const auto recs =
        split_records({d.received.begin() + static_cast<std::ptrdiff_t>(from), d.received.end()});
    std::string e = diff_words(recs.at(0), expected_words(f0, c, 0));
    if (!e.empty()) return "frame 0 (old settings): " + e;
    e = diff_words(recs.at(1), expected_words(f1, c1, 1));
    if (!e.empty()) return "frame 1 (new settings): " + e;
    CHECK_OR_RETURN(d.read(kRegThetaB) == 120u, "THETA_B reads back the written value");
    return std::string();
  });
}

TEST_CASE("invalid register writes answer SLVERR and keep the value and set CONFIG_REJECTED",
          "[cosim]") {
  REQUIRE_LOCKSTEP("register_checks", Build::Default, kSeed, [](model::TopDriver& d, Lockstep&) {
    d.reset();
    std::uint32_t resp = 0;
    CHECK_OR_RETURN(d.read(kRegId) == kIdValue, "ID");
    CHECK_OR_RETURN(d.read(kRegVersion) == kVersionValue, "VERSION");
    CHECK_OR_RETURN(d.read(kRegMaxSize) == (512u | (512u << 16)), "MAX_SIZE");
    CHECK_OR_RETURN(d.read(kRegMaxLabels) == 2048u, "MAX_LABELS");
    CHECK_OR_RETURN(d.read(kRegWidth) == 512u && d.read(kRegHeight) == 512u, "size reset");
    CHECK_OR_RETURN(d.read(kRegThetaB) == 50u && d.read(kRegThetaL) == 1u, "theta reset");
    const struct {
      std::uint32_t addr, value;
    } bad[] = {{kRegWidth, 18},  {kRegWidth, 12},   {kRegWidth, 1024}, {kRegHeight, 0},
               {kRegHeight, 6},  {kRegHeight, 516}, {kRegThetaL, 0},   {kRegThetaL, 17},
               {kRegControl, 7}, {kRegThetaB, 256}, {kRegThetaB, 300}};
    for (const auto& b : bad) {
      if (d.write(b.addr, b.value) != kSlverr)
        return "write " + hex(b.value) + " to " + hex(b.addr) + " not rejected";
      CHECK_OR_RETURN(d.read(kRegStatus) & status_bit(kStatusConfigRejected),
                      "CONFIG_REJECTED not set");
      CHECK_OR_RETURN(d.write(kRegStatus, status_bit(kStatusConfigRejected)) == 0, "RW1C");
      CHECK_OR_RETURN(!(d.read(kRegStatus) & status_bit(kStatusConfigRejected)),
                      "CONFIG_REJECTED not cleared by writing 1");
    }
    CHECK_OR_RETURN(d.read(kRegWidth) == 512u && d.read(kRegHeight) == 512u,
                    "rejected writes changed the size");
    CHECK_OR_RETURN(
        d.read(kRegThetaL) == 1u && d.read(kRegControl) == 0u && d.read(kRegThetaB) == 50u,
        "rejected writes changed a register");
    CHECK_OR_RETURN(d.write(kRegThetaB, 255) == 0 && d.read(kRegThetaB) == 255u, "THETA_B 255");
    CHECK_OR_RETURN(d.write(kRegThetaB, 50) == 0, "THETA_B back to 50");
    // read-only registers: the write answers OKAY and changes nothing
    CHECK_OR_RETURN(d.write(kRegId, 1) == 0 && d.read(kRegId) == kIdValue, "ID written");
    CHECK_OR_RETURN(d.write(kRegFrameCount, 9) == 0 && d.read(kRegFrameCount) == 0u,
                    "FRAME_COUNT written");
    CHECK_OR_RETURN(d.write(kRegThetaB, 77, 0x3u) == kSlverr, "partial wstrb not rejected");
    CHECK_OR_RETURN(d.read(kRegThetaB) == 50u, "partial wstrb wrote");
    CHECK_OR_RETURN(d.write(0x80, 1) == kSlverr, "unmapped write not rejected");
    d.read(0x80, &resp);
    CHECK_OR_RETURN(resp == kSlverr, "unmapped read not rejected");
    CHECK_OR_RETURN(d.write(kRegWidth + 2, 256) == 0 && d.read(kRegWidth + 1) == 256u,
                    "address bits 1:0 are ignored");
    CHECK_OR_RETURN(d.write(kRegControl, 5) == 0 && d.read(kRegControl) == 5u,
                    "CONTROL reads back");
    CHECK_OR_RETURN(d.read(kRegCommand) == 0u, "COMMAND reads 0");
    return std::string();
  });
}

TEST_CASE(
    "an output stall that fills the FIFO drops entries then a whole record with exact counters",
    "[cosim]") {
  REQUIRE_LOCKSTEP("output_stall", Build::Default, kSeed, [](model::TopDriver& d, Lockstep& ls) {
    d.reset();
    Config c;
    c.width = kDefaultMaxWidth;
    c.height = 64;
    program(d, c);
    const Frame f = cell_checkerboard(c.width, c.height);
    const Record full = expected_record(f, c, 0);
    const std::size_t from = d.received.size();
    d.timing.out_ready_prob = 0.0;  // the sink stalls
    ls.frame = 0;
    d.queue_beats(model::frame_beats(f.px.data(), c.width, c.height));
    d.run(40000);
    ls.frame = 1;
    d.queue_beats(model::frame_beats(f.px.data(), c.width, c.height));
    d.run(40000);
    d.timing.out_ready_prob = 1.0;
    drain(d);
    ls.frame = 2;
    std::mt19937_64 rng(9);
    const Frame f2 = random_spots(rng, c.width, c.height, 20);
    const std::string e2 = frame_exact(d, f2, c, 2);
    if (!e2.empty()) return "frame after the stall: " + e2;
    const auto recs =
        split_records({d.received.begin() + static_cast<std::ptrdiff_t>(from), d.received.end()});
    CHECK_OR_RETURN(recs.size() == 2,
                    "expected records 0 and 2 only, got " + std::to_string(recs.size()));
    Record r0;
    const std::string pe = parse_record(recs[0], r0);
    CHECK_OR_RETURN(pe.empty(), "record 0: " + pe);
    CHECK_OR_RETURN(r0.frame_index == 0, "record 0 index");
    CHECK_OR_RETURN(r0.flags == (1u << kFlagRegionsDropped), "record 0 flags " + hex(r0.flags));
    CHECK_OR_RETURN(r0.regions.size() + r0.dropped_regions == full.regions.size(),
                    "sent + dropped != regions");
    CHECK_OR_RETURN(recs[0].size() <= 1024 + 2, "record 0 larger than the FIFO");
    for (std::size_t i = 0; i < r0.regions.size(); ++i)
      if (r0.regions[i] != full.regions[i]) return "entry " + std::to_string(i) + " not exact";
    CHECK_OR_RETURN(d.read(kRegDroppedRecords) == 1u, "DROPPED_RECORDS != 1");
    CHECK_OR_RETURN(d.read(kRegDroppedRegions) == r0.dropped_regions, "DROPPED_REGIONS");
    CHECK_OR_RETURN(d.read(kRegRecordCount) == 2u, "RECORD_COUNT != 2");
    CHECK_OR_RETURN(d.read(kRegFrameCount) == 3u, "FRAME_COUNT != 3");
    CHECK_OR_RETURN(ls.model().out_fifo().lost_pushes() == 0, "a push into a full FIFO");
    const std::uint32_t st = d.read(kRegStatus);
    CHECK_OR_RETURN(
        (st & status_bit(kStatusRegionsDropped)) && (st & status_bit(kStatusRecordDropped)),
        "STATUS drop bits " + hex(st));
    return std::string();
  });
}

TEST_CASE("raw and binary image modes send one word per beat with tuser and tlast", "[cosim]") {
  REQUIRE_LOCKSTEP("image_modes", Build::Default, kSeed, [](model::TopDriver& d, Lockstep& ls) {
    d.reset();
    std::mt19937_64 rng(11);
    Config c;
    c.width = 64;
    c.height = 16;
    c.theta_b = 90;
    std::uint32_t idx = 0;
    for (int mode : {kModeRaw, kModeBinary}) {
      c.mode = mode;
      program(d, c);
      Frame f = random_noise(rng, c.width, c.height, 0.5);
      for (auto& p : f.px) p = static_cast<std::uint8_t>(p ? 60 + rng() % 196 : rng() % 120);
      const std::size_t from = d.received.size();
      ls.frame = static_cast<int>(idx++);
      const auto beats = model::frame_beats(f.px.data(), c.width, c.height);
      d.queue_beats(beats);
      drain(d);
      CHECK_OR_RETURN(d.received.size() - from == beats.size(), "image word count");
      for (std::size_t i = 0; i < beats.size(); ++i) {
        std::uint32_t want = beats[i].data;
        if (mode == kModeBinary) {
          want = 0;
          for (int k = 0; k < kPixelsPerBeat; ++k)
            if (((beats[i].data >> (8 * k)) & 0xFFu) > static_cast<std::uint32_t>(c.theta_b))
              want |= 0xFFu << (8 * k);
        }
        const auto& g = d.received[from + i];
        if (g.data != want || g.user != beats[i].user || g.last != beats[i].last)
          return "image beat " + std::to_string(i) + " differs";
      }
    }
    // back to records: the frame counter counted the image frames
    c.mode = kModeRecords;
    program(d, c);
    ls.frame = static_cast<int>(idx);
    return frame_exact(d, random_spots(rng, c.width, c.height, 8), c, idx);
  });
}

TEST_CASE("an image frame that overflows the FIFO loses its rest and is counted as dropped",
          "[cosim]") {
  REQUIRE_LOCKSTEP("image_overflow", Build::Default, kSeed, [](model::TopDriver& d, Lockstep&) {
    d.reset();
    Config c;
    c.width = kDefaultMaxWidth;
    c.height = 64;
    c.mode = kModeRaw;
    program(d, c);
    const Frame f(c.width, c.height, 0x33);
    d.timing.out_ready_prob = 0.0;
    d.queue_beats(model::frame_beats(f.px.data(), c.width, c.height));
    d.run(10000);
    d.timing.out_ready_prob = 1.0;
    drain(d);
    const std::size_t total = static_cast<std::size_t>(c.width / 4 * c.height);
    CHECK_OR_RETURN(d.received.size() < total && d.received.size() >= 1024,
                    "image words sent: " + std::to_string(d.received.size()));
    CHECK_OR_RETURN(d.received.front().user, "first word without tuser");
    CHECK_OR_RETURN(d.read(kRegDroppedRecords) == 1u, "DROPPED_RECORDS != 1");
    CHECK_OR_RETURN(d.read(kRegStatus) & status_bit(kStatusRecordDropped), "RECORD_DROPPED");
    return std::string();
  });
}

TEST_CASE("back-to-back tiny frames the labeler cannot keep up with are counted as dropped records",
          "[cosim]") {
  // 16x8 frames with no gap arrive faster than the labeler finishes them (its per-frame setup
  // and complete phases outlast 32 beats), so its descriptor queue fills and some frames are
  // not labeled: each such frame must be counted, and every record that does leave is exact.
  REQUIRE_LOCKSTEP(
      "frames_back_to_back", Build::Default, kSeed, [](model::TopDriver& d, Lockstep&) {
        d.reset();
        Config c;
        c.width = 16;
        c.height = 8;
        program(d, c);
        constexpr std::uint32_t kFrames = 100;
        std::vector<Frame> frames;
        for (std::uint32_t i = 0; i < kFrames; ++i) {
          Frame f(c.width, c.height, kBlack);
          f.at(static_cast<int>(i % 16), static_cast<int>(i % 8)) = kWhite;
          frames.push_back(f);
        }
        const std::size_t from = d.received.size();
        for (const Frame& f : frames)
          d.queue_beats(model::frame_beats(f.px.data(), c.width, c.height));
        drain(d);
        const auto recs = split_records(
            {d.received.begin() + static_cast<std::ptrdiff_t>(from), d.received.end()});
        const std::uint32_t first = d.read(kRegFrameCount) - kFrames;
        for (const auto& words : recs) {
          Record r;
          const std::string pe = parse_record(words, r);
          CHECK_OR_RETURN(pe.empty(), pe);
          const std::uint32_t i = r.frame_index - first;
          CHECK_OR_RETURN(i < kFrames,
                          "record of an unknown frame " + std::to_string(r.frame_index));
          const std::string e = diff_words(words, expected_words(frames[i], c, r.frame_index));
          CHECK_OR_RETURN(e.empty(), "frame " + std::to_string(i) + ": " + e);
        }
        const std::uint32_t dropped = d.read(kRegDroppedRecords);
        CHECK_OR_RETURN(dropped > 0 && recs.size() < kFrames,
                        "no frame was dropped: test too weak");
        CHECK_OR_RETURN(recs.size() + dropped == kFrames,
                        std::to_string(recs.size()) + " records + " + std::to_string(dropped) +
                            " dropped != " + std::to_string(kFrames) + " frames");
        CHECK_OR_RETURN(d.read(kRegRecordCount) == recs.size(), "RECORD_COUNT != records received");
        CHECK_OR_RETURN(d.read(kRegStatus) & status_bit(kStatusRecordDropped), "RECORD_DROPPED");
        return std::string();
      });
}

TEST_CASE("more open regions than MAX_LABELS set LABELS_EXHAUSTED and EXHAUSTED_COUNT", "[cosim]") {
  REQUIRE_LOCKSTEP(
      "label_exhaustion", Build::SmallLabels, kSeed, [](model::TopDriver& d, Lockstep& ls) {
        d.reset();
        Config c;
        c.width = 128;
        c.height = 32;
        program(d, c);
        Frame bars(c.width, c.height, kBlack);  // 16 vertical bars, one cell wide
        for (int y = 0; y < c.height; ++y)
          for (int x = 0; x < c.width; ++x)
            if ((x / kCellSize) % 2 == 0) bars.at(x, y) = kWhite;
        const std::size_t from = d.received.size();
        d.queue_beats(model::frame_beats(bars.px.data(), c.width, c.height));
        if (!wait_records(d, from, 1)) return std::string("no record 0");
        const auto recs = split_records(
            {d.received.begin() + static_cast<std::ptrdiff_t>(from), d.received.end()});
        Record r;
        const std::string pe = parse_record(recs.at(0), r);
        CHECK_OR_RETURN(pe.empty(), pe);
        CHECK_OR_RETURN(r.flags & (1u << kFlagLabelsExhausted), "no LABELS_EXHAUSTED flag");
        CHECK_OR_RETURN(d.read(kRegExhaustedCount) == 1u, "EXHAUSTED_COUNT != 1");
        CHECK_OR_RETURN(d.read(kRegStatus) & status_bit(kStatusLabelsExhausted),
                        "STATUS.LABELS_EXHAUSTED");
        ls.frame = 1;
        Frame few(c.width, c.height, kBlack);
        few.at(3, 3) = kWhite;
        few.at(60, 20) = kWhite;
        return frame_exact(d, few, c, 1);
      });
}

TEST_CASE("a disabled core discards frames and enable and CLEAR_COUNTERS act at the next frame",
          "[cosim]") {
  REQUIRE_LOCKSTEP("enable_and_clear", Build::Default, kSeed,
                   [](model::TopDriver& d, Lockstep& ls) {
                     d.reset();
                     Config c;
                     c.width = 32;
                     c.height = 16;
                     c.enable = false;
                     program(d, c);
                     std::mt19937_64 rng(13);
                     const Frame f = random_spots(rng, c.width, c.height, 5);
                     d.queue_beats(model::frame_beats(f.px.data(), c.width, c.height));
                     drain(d);
                     CHECK_OR_RETURN(d.received.empty(), "a disabled frame produced output");
                     CHECK_OR_RETURN(d.read(kRegFrameCount) == 0u, "disabled frame counted");
                     CHECK_OR_RETURN(!(d.read(kRegStatus) & status_bit(kStatusActiveEnable)),
                                     "ACTIVE_ENABLE set");
                     c.enable = true;
                     d.write(kRegControl, control_value(c));
                     for (std::uint32_t i = 0; i < 3; ++i) {
                       ls.frame = static_cast<int>(i);
                       const std::string e = frame_exact(d, f, c, i);
                       if (!e.empty()) return e;
                     }
                     CHECK_OR_RETURN(d.read(kRegRecordCount) == 3u, "RECORD_COUNT");
                     d.write(kRegCommand, 1);
                     CHECK_OR_RETURN(d.read(kRegFrameCount) == 0u && d.read(kRegRecordCount) == 0u,
                                     "counters not cleared");
                     ls.frame = 3;
                     return frame_exact(d, f, c, 0);
                   });
}

TEST_CASE("tiny item and output FIFOs drop entries and records with counters that add up",
          "[cosim]") {
  REQUIRE_LOCKSTEP("small_fifos", Build::SmallFifos, kSeed, [](model::TopDriver& d, Lockstep& ls) {
    d.reset();
    Config c;
    c.width = kDefaultMaxWidth;
    c.height = 32;
    program(d, c);
    constexpr int kFrames = 6;
    std::vector<Frame> frames;
    std::mt19937_64 rng(17);
    for (int i = 0; i < kFrames; ++i)
      frames.push_back(i % 2 == 0 ? cell_checkerboard(c.width, c.height)
                                  : random_spots(rng, c.width, c.height, 40));
    d.timing.out_ready_prob = 0.5;
    for (int i = 0; i < kFrames; ++i) {
      ls.frame = i;
      d.queue_beats(model::frame_beats(frames[i].px.data(), c.width, c.height));
    }
    drain(d);
    std::uint32_t dropped_regions = 0, records = 0;
    std::vector<bool> seen(kFrames, false);
    for (const auto& words : split_records(d.received)) {
      Record r;
      const std::string pe = parse_record(words, r);
      if (!pe.empty()) return pe;
      CHECK_OR_RETURN(r.frame_index < kFrames, "bad frame_index");
      seen[r.frame_index] = true;
      ++records;
      dropped_regions += r.dropped_regions;
      const Record want = expected_record(frames[r.frame_index], c, r.frame_index);
      CHECK_OR_RETURN((r.flags & ~(1u << kFlagRegionsDropped)) == 0, "unexpected flags");
      if (r.regions.size() + r.dropped_regions != want.regions.size())
        return "frame " + std::to_string(r.frame_index) + ": sent + dropped != regions";
      if (r.flags == 0 && serialize_words(want) != words)
        return "frame " + std::to_string(r.frame_index) + " not exact";
    }
    const std::uint32_t missing =
        static_cast<std::uint32_t>(std::count(seen.begin(), seen.end(), false));
    CHECK_OR_RETURN(dropped_regions > 0, "nothing dropped: the test does not test drops");
    CHECK_OR_RETURN(d.read(kRegDroppedRegions) == dropped_regions, "DROPPED_REGIONS");
    CHECK_OR_RETURN(d.read(kRegDroppedRecords) == missing, "DROPPED_RECORDS");
    CHECK_OR_RETURN(d.read(kRegRecordCount) == records, "RECORD_COUNT");
    CHECK_OR_RETURN(d.read(kRegFrameCount) == kFrames, "FRAME_COUNT");
    CHECK_OR_RETURN(ls.model().out_fifo().lost_pushes() == 0 &&
                        ls.model().record_builder().item_fifo().lost_pushes() == 0,
                    "a push into a full FIFO");
    return std::string();
  });
}

namespace {

// Queues a frame's beats, waits `phase` clocks, then reads STATUS back to back until BUSY reads
// 0 with no beat left to send, having read 1 before. BUSY must read 1 in every poll from a few
// clocks after the start-of-frame beat is taken until the frame's last m_axis word (tlast) has
// been taken, may read 0 only after that word, and must read 0 in every poll from a few clocks
// after it (the beats after a malformed frame's abort are ignored until the next start of
// frame, so there it reads 0 while they are still being sent); nothing may come out after it.
std::string busy_covers_the_frame(model::TopDriver& d, const std::vector<model::StreamBeat>& beats,
                                  int phase) {
  constexpr std::uint64_t kRiseClocks = 6;   // sampled bit + the read's own clocks
  constexpr std::uint64_t kFallClocks = 12;  // the same + one read period
  constexpr std::uint64_t kPollLimit = 2000000;
  const std::size_t from = d.received.size();
  const std::size_t pending_before = d.beats_pending();
  d.queue_beats(beats);
  std::uint64_t sof_cycle = 0;
  bool sof_taken = false;
  auto tick = [&] {
    d.tick();
    if (!sof_taken && d.beats_pending() < pending_before + beats.size())
      sof_taken = true, sof_cycle = d.cycle();
  };
  for (int i = 0; i < phase; ++i) tick();
  std::vector<model::AxilResult> polls;
  bool seen_busy = false, done = false;
  const std::uint64_t limit = d.cycle() + kPollLimit;
  while (!done && d.cycle() < limit) {
    const std::size_t n = d.axil_results.size();
    d.post_read(kRegStatus);
    while (!(d.axil_idle() && d.axil_results.size() > n)) tick();
    polls.push_back(d.axil_results.back());
    d.axil_results.clear();
    const bool busy = (polls.back().data & status_bit(kStatusBusy)) != 0;
    seen_busy |= busy;
    done = seen_busy && !busy && d.beats_pending() == 0;
  }
  CHECK_OR_RETURN(done, "BUSY never rose and fell");
  std::uint64_t tlast_cycle = 0;
  bool any = false;
  for (std::size_t i = from; i < d.received.size(); ++i)
    if (d.received[i].last) tlast_cycle = d.received[i].cycle, any = true;
  CHECK_OR_RETURN(any, "the frame sent no tlast word");
  for (const auto& p : polls) {
    const bool busy = (p.data & status_bit(kStatusBusy)) != 0;
    const std::string at = " at clock " + std::to_string(p.cycle) + " (start of frame taken at " +
                           std::to_string(sof_cycle) + ", last word at " +
                           std::to_string(tlast_cycle) + ")";
    CHECK_OR_RETURN(busy || p.cycle < sof_cycle + kRiseClocks || p.cycle > tlast_cycle,
                    "BUSY read 0" + at);
    CHECK_OR_RETURN(!busy || p.cycle <= tlast_cycle + kFallClocks, "BUSY still read 1" + at);
  }
  const std::size_t after = d.received.size();
  drain(d);
  CHECK_OR_RETURN(d.received.size() == after, "words came out after BUSY read 0");
  return "";
}

}  // namespace

TEST_CASE("STATUS.BUSY reads 1 from a frame's start until its last word has left m_axis, then 0",
          "[cosim]") {
  const struct {
    const char* name;
    int mode;
    bool malformed;
  } kinds[] = {{"records", kModeRecords, false},
               {"raw_image", kModeRaw, false},
               {"binary_image", kModeBinary, false},
               {"malformed_records", kModeRecords, true}};
  for (const auto& k : kinds) {
    DYNAMIC_SECTION(k.name) {
      REQUIRE_LOCKSTEP(std::string("busy_") + k.name, Build::Default, kSeed,
                       [&k](model::TopDriver& d, Lockstep& ls) -> std::string {
                         d.reset();
                         CHECK_OR_RETURN(!(d.read(kRegStatus) & status_bit(kStatusBusy)),
                                         "BUSY after reset");
                         Config c;
                         c.width = 64;
                         c.height = 32;
                         c.mode = k.mode;
                         program(d, c);
                         // A slow, stalling consumer keeps words waiting in the output FIFO
                         // while every other stage is idle; a ready consumer and input bubbles
                         // leave the FIFO empty and the stages' valid outputs off between beats.
                         // (Checked on the model: leaving out the FIFO's or the frame sync's
                         // term of core_busy failed 35 and 14 of 48 such runs. The other terms
                         // overlap: the record builder is busy from HEADER to TRAILER.)
                         const model::DriverTiming stalling = [] {
                           model::DriverTiming t;
                           t.out_ready_prob = 0.5;
                           t.stall_start_prob = 0.01;
                           t.stall_min = 50;
                           t.stall_max = 300;
                           return t;
                         }();
                         model::DriverTiming bubbles;
                         bubbles.in_valid_prob = 0.5;
                         std::mt19937_64 rng(21);
                         // one read of STATUS takes a few clocks: four phases cover every clock
                         constexpr int kPhases = 4;
                         int run = 0;
                         for (const auto& timing : {stalling, bubbles}) {
                           d.timing = timing;
                           for (int phase = 0; phase < kPhases; ++phase, ++run) {
                             ls.frame = run;
                             const Frame f = random_spots(rng, c.width, c.height, 3);
                             auto beats = model::frame_beats(f.px.data(), c.width, c.height);
                             if (k.malformed) beats[9 * (c.width / kPixelsPerBeat) + 3].last = true;
                             const std::string e = busy_covers_the_frame(d, beats, phase);
                             if (!e.empty()) return "run " + std::to_string(run) + ": " + e;
                           }
                         }
                         return "";
                       });
    }
  }
}

TEST_CASE("STATUS.BUSY stays 0 while a frame that starts with ENABLE = 0 is discarded", "[cosim]") {
  REQUIRE_LOCKSTEP("busy_disabled", Build::Default, kSeed,
                   [](model::TopDriver& d, Lockstep&) -> std::string {
                     d.reset();
                     Config c;
                     c.width = 64;
                     c.height = 32;
                     c.enable = false;
                     program(d, c);
                     std::mt19937_64 rng(22);
                     const Frame f = random_spots(rng, c.width, c.height, 5);
                     d.queue_beats(model::frame_beats(f.px.data(), c.width, c.height));
                     int polls = 0;
                     while (d.beats_pending() != 0) {
                       const std::uint32_t st = d.read(kRegStatus);
                       CHECK_OR_RETURN(!(st & status_bit(kStatusBusy)),
                                       "BUSY read 1 at clock " + std::to_string(d.cycle()));
                       CHECK_OR_RETURN(!(st & status_bit(kStatusInFrame)), "IN_FRAME read 1");
                       ++polls;
                     }
                     CHECK_OR_RETURN(polls > 100, "too few reads during the frame");
                     drain(d);
                     CHECK_OR_RETURN(d.received.empty(), "a disabled frame produced output");
                     return "";
                   });
}
