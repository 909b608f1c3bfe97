// The record reader (docs/interfaces.md 2.1) on good streams and on every malformed input the
// format can suffer: truncation at each byte, flipped bits, wrong counts, glued records,
// garbage, wrong versions, CRC-valid records with impossible contents, and the warnings on
// valid records that break the stream's continuity.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>

#include "blinkspot/fast_path.hpp"
#include "blinkspot/host/record_reader.hpp"
#include "blinkspot/params.hpp"

using namespace blinkspot;
using namespace blinkspot::host;

namespace {

Record make_record(std::uint32_t frame, int regions, std::uint16_t flags = 0) {
  Record r;
  r.frame_index = frame;
  r.width = 512;
  r.height = 512;
  r.theta_b = 50;
  r.theta_l = 1;
  r.flags = flags;
  for (int i = 0; i < regions; ++i) {
    const std::uint32_t m00 = 28 + static_cast<std::uint32_t>(i);
    r.regions.push_back(Region{m00, m00 * (80u + 24u * i), m00 * (58u + i),
                               static_cast<std::uint16_t>(19 + 6 * i), 14,
                               static_cast<std::uint16_t>(21 + 6 * i), 16});
  }
  return r;
}

std::vector<std::uint8_t> bytes_of(const std::vector<Record>& rs) {
  std::vector<std::uint8_t> b;
  for (const Record& r : rs) append_bytes(b, serialize_words(r));
  return b;
}

std::size_t size_of(const Record& r) { return 4 * serialize_words(r).size(); }

}  // namespace

TEST_CASE("reader: a clean stream gives back every record, flags and all, without errors") {
  const std::vector<Record> in = {make_record(0, 3), make_record(1, 0),
                                  make_record(2, 5, 1u << kFlagLabelsExhausted), make_record(3, 1)};
  ReaderStats st;
  std::vector<ReadError> errs;
  const auto out = parse_records(bytes_of(in), &st, &errs);
  REQUIRE(out.size() == in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    REQUIRE(out[i].frame_index == in[i].frame_index);
    REQUIRE(out[i].regions == in[i].regions);
    REQUIRE(out[i].flags == in[i].flags);
    REQUIRE(out[i].theta_b == 50);
    REQUIRE(out[i].width == 512);
  }
  REQUIRE(st.errors == 0);
  REQUIRE(st.skipped_bytes == 0);
  REQUIRE(st.incomplete == 1);
  REQUIRE(errs.empty());
}

TEST_CASE("reader: chunking never changes the result, down to one byte at a time") {
  const auto b = bytes_of({make_record(7, 4), make_record(8, 2)});
  RecordParser p;
  for (std::uint8_t c : b) p.feed(&c, 1);
  p.finish();
  Record r;
  REQUIRE(p.pop(r));
  REQUIRE(r.frame_index == 7);
  REQUIRE(p.pop(r));
  REQUIRE(r.frame_index == 8);
  REQUIRE_FALSE(p.pop(r));
  REQUIRE(p.stats().errors == 0);
}

TEST_CASE("reader: truncation at every byte position keeps the complete records before it") {
  const std::vector<Record> in = {make_record(0, 2), make_record(1, 3), make_record(2, 1)};
  const auto b = bytes_of(in);
  std::vector<std::size_t> ends;
  std::size_t e = 0;
  for (const Record& r : in) ends.push_back(e += size_of(r));
  for (std::size_t len = 0; len <= b.size(); ++len) {
    INFO("truncated to " << len << " bytes");
    ReaderStats st;
    std::vector<ReadError> errs;
    const auto out =
        parse_records(std::vector<std::uint8_t>(b.begin(), b.begin() + len), &st, &errs);
    std::size_t expect = 0, boundary = 0;
    for (std::size_t end : ends)
      if (end <= len) ++expect, boundary = end;
    REQUIRE(out.size() == expect);
    REQUIRE(st.skipped_bytes == len - boundary);
    REQUIRE((st.errors > 0) == (len != boundary));
    if (len != boundary) {
      REQUIRE(errs.front().message.find("offset " + std::to_string(boundary)) != std::string::npos);
    }
  }
}

TEST_CASE(
    "reader: a record cut short at any byte inside the stream is skipped and the next one "
    "is found") {
  const Record a = make_record(0, 2), mid = make_record(1, 3), c = make_record(2, 2);
  const auto ba = bytes_of({a}), bm = bytes_of({mid}), bc = bytes_of({c});
  for (std::size_t cut = 1; cut < bm.size(); ++cut) {
    INFO("middle record cut after " << cut << " bytes");
    std::vector<std::uint8_t> s = ba;
    s.insert(s.end(), bm.begin(), bm.begin() + cut);
    s.insert(s.end(), bc.begin(), bc.end());
    ReaderStats st;
    const auto out = parse_records(s, &st);
    REQUIRE(out.size() == 2);
    REQUIRE(out[0].frame_index == 0);
    REQUIRE(out[1].frame_index == 2);
    REQUIRE(st.skipped_bytes == cut);
    REQUIRE(st.errors >= 1);
    REQUIRE(st.frame_gaps == 1);
  }
}

TEST_CASE("reader: any single flipped bit rejects exactly the record it hits") {
  const Record a = make_record(0, 1), mid = make_record(1, 2), c = make_record(2, 1);
  const auto ba = bytes_of({a});
  const auto bm = bytes_of({mid});
  for (std::size_t bit = 0; bit < 8 * bm.size(); ++bit) {
    INFO("bit " << bit);
    std::vector<std::uint8_t> s = ba;
    std::vector<std::uint8_t> m = bm;
    m[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    s.insert(s.end(), m.begin(), m.end());
    const auto bc = bytes_of({c});
    s.insert(s.end(), bc.begin(), bc.end());
    ReaderStats st;
    const auto out = parse_records(s, &st);
    REQUIRE(out.size() == 2);
    REQUIRE(out[0].frame_index == 0);
    REQUIRE(out[1].frame_index == 2);
    REQUIRE(st.errors >= 1);
    REQUIRE(st.skipped_bytes == bm.size());
  }
}

TEST_CASE("reader: a CRC error names the CRC word's offset") {
  auto b = bytes_of({make_record(5, 2)});
  b[20] ^= 1;  // inside the first entry
  std::vector<ReadError> errs;
  parse_records(b, nullptr, &errs);
  REQUIRE(errs.size() == 1);
  REQUIRE(errs[0].offset == b.size() - 4);
  REQUIRE(errs[0].message.find("CRC") != std::string::npos);
}

TEST_CASE("reader: a wrong region_count with a valid CRC is rejected") {
  const Record r = make_record(3, 2);
  std::vector<std::uint32_t> w;
  append_header_words(w, r);
  for (const Region& g : r.regions) append_region_words(w, g);
  Record lie = r;
  lie.regions.push_back(Region{});  // the trailer will say 3
  append_trailer_words(w, lie, 0);
  std::vector<std::uint8_t> b;
  append_bytes(b, w);
  std::vector<ReadError> errs;
  ReaderStats st;
  REQUIRE(parse_records(b, &st, &errs).empty());
  REQUIRE(errs.size() == 1);
  REQUIRE(errs[0].message.find("region_count 3 but 2 entries") != std::string::npos);
  REQUIRE(errs[0].offset == 4 * (4 + 2 * 5 + 1));
}

TEST_CASE("reader: two frames glued without a trailer: the first is reported, the second kept") {
  const Record a = make_record(0, 2), b = make_record(1, 2);
  std::vector<std::uint32_t> w;
  append_header_words(w, a);
  for (const Region& g : a.regions) append_region_words(w, g);
  const std::size_t glued_at = 4 * w.size();
  const auto wb = serialize_words(b);
  w.insert(w.end(), wb.begin(), wb.end());
  std::vector<std::uint8_t> bytes;
  append_bytes(bytes, w);
  std::vector<ReadError> errs;
  ReaderStats st;
  const auto out = parse_records(bytes, &st, &errs);
  REQUIRE(out.size() == 1);
  REQUIRE(out[0].frame_index == 1);
  REQUIRE(errs.size() == 1);
  REQUIRE(errs[0].offset == glued_at);
  REQUIRE(errs[0].message.find("glued") != std::string::npos);
  REQUIRE(st.skipped_bytes == glued_at);
}

TEST_CASE("reader: garbage before, between and after records is skipped and counted once per run") {
  std::vector<std::uint8_t> s = {1, 2, 3, 'B', 'S', 'P', 9};
  const auto r0 = bytes_of({make_record(0, 1)});
  s.insert(s.end(), r0.begin(), r0.end());
  s.insert(s.end(), 100, 0xEE);
  const auto r1 = bytes_of({make_record(1, 1)});
  s.insert(s.end(), r1.begin(), r1.end());
  s.push_back(0x42);
  std::vector<ReadError> errs;
  ReaderStats st;
  const auto out = parse_records(s, &st, &errs);
  REQUIRE(out.size() == 2);
  REQUIRE(st.skipped_bytes == 7 + 100 + 1);
  REQUIRE(errs.size() == 3);
  REQUIRE(errs[0].offset == 0);
  REQUIRE(errs[1].offset == 7 + r0.size());
}

TEST_CASE("reader: a word above 2^22 where an entry should start is garbage") {
  Record r = make_record(0, 2);
  r.regions[1].m00 = kMaxM00 + 1;
  std::vector<ReadError> errs;
  REQUIRE(parse_records(bytes_of({r}), nullptr, &errs).empty());
  REQUIRE(errs[0].message.find("m00") != std::string::npos);
  REQUIRE(errs[0].offset == 16 + 20);
}

TEST_CASE("reader: wrong version, reserved header bits and impossible sizes are rejected") {
  Record r = make_record(0, 1);
  r.version = 2;
  std::vector<ReadError> errs;
  REQUIRE(parse_records(bytes_of({r}), nullptr, &errs).empty());
  REQUIRE(errs[0].message.find("version 2") != std::string::npos);
  r = make_record(0, 1);
  r.width = 4096;
  REQUIRE(parse_records(bytes_of({r}), nullptr, &errs).empty());
  REQUIRE(errs[0].message.find("image size") != std::string::npos);
  auto w = serialize_words(make_record(0, 1));
  w[3] |= 1u << 25;
  std::vector<std::uint8_t> b;
  append_bytes(b, w);
  REQUIRE(parse_records(b, nullptr, &errs).empty());
  REQUIRE(errs[0].message.find("reserved") != std::string::npos);
}

TEST_CASE("reader: more entries than the frame can hold ends the record attempt") {
  // 16x4 pixels = 4 cells: at most 2 regions.
  Record r = make_record(0, 3);
  r.width = 16;
  r.height = 4;
  std::vector<ReadError> errs;
  REQUIRE(parse_records(bytes_of({r}), nullptr, &errs).empty());
  REQUIRE(errs[0].message.find("more than 2 entries") != std::string::npos);
}

TEST_CASE("reader: frame_index gaps are counted as dropped records") {
  ReaderStats st;
  parse_records(bytes_of({make_record(0, 1), make_record(1, 1), make_record(4, 1)}), &st);
  REQUIRE(st.frame_gaps == 2);
}

TEST_CASE("reader: RecordReader reads a file in chunks and reports a missing file") {
  const std::string path = "test_record_reader_tmp.bin";
  std::vector<Record> in;
  for (int i = 0; i < 3000; ++i) in.push_back(make_record(static_cast<std::uint32_t>(i), i % 7));
  const auto b = bytes_of(in);
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  RecordReader rd(path);
  REQUIRE(rd.size() == b.size());
  Record r;
  std::uint32_t n = 0;
  while (rd.next(r)) REQUIRE(r.frame_index == n++);
  REQUIRE(n == 3000);
  REQUIRE(rd.stats().errors == 0);
  std::remove(path.c_str());
  REQUIRE_THROWS_WITH(RecordReader("/nonexistent/records.bin"), Catch::Contains("cannot open"));
}

TEST_CASE("reader: the in-process path takes the words a model produces") {
  RecordParser p;
  p.feed_words(serialize_words(make_record(9, 2)));
  Record r;
  REQUIRE(p.pop(r));
  REQUIRE(r.frame_index == 9);
}

namespace {

// The record the fast path (byte-identical to the C++ model and the RTL) extracts from `img`.
Record pipeline_record(const std::vector<std::uint8_t>& img, int width, int height,
                       std::uint32_t frame, int theta_l = 1) {
  return fast::extract_frame(img.data(), width, height, width, 50, theta_l, frame);
}

// A 64x48 frame with three spots; in record order: a 2x2-cell one, one at the right edge (cells
// (15, 5)-(15, 6)), a tall thin one (cells (7, 1)-(7, 10)).
std::vector<std::uint8_t> spot_image() {
  std::vector<std::uint8_t> img(64 * 48, 0);
  auto fill = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) img[static_cast<std::size_t>(y * 64 + x)] = 200;
  };
  fill(8, 8, 15, 15);
  fill(30, 4, 31, 40);
  fill(60, 20, 63, 27);
  return img;
}

}  // namespace

TEST_CASE(
    "reader: every record the fast path extracts (random, full, empty, extreme frames) "
    "passes the content checks unchanged") {
  std::mt19937 rng(2413);
  std::vector<Record> in;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{16, 4}, {64, 48}, {132, 100}}) {
    std::vector<std::uint8_t> img(static_cast<std::size_t>(w * h));
    for (int density : {0, 10, 50, 90, 100}) {
      for (auto& px : img) px = static_cast<int>(rng() % 100) < density ? 255 : 0;
      for (int theta_l : {1, 8, 16})
        in.push_back(pipeline_record(img, w, h, static_cast<std::uint32_t>(in.size()), theta_l));
    }
  }
  // The largest frame fully lit: one region of 2^22 pixels, m10 and m01 near 2^32.
  const std::vector<std::uint8_t> full(2048u * 2048u, 255);
  in.push_back(pipeline_record(full, 2048, 2048, static_cast<std::uint32_t>(in.size())));
  REQUIRE(in.back().regions.size() == 1);
  REQUIRE(in.back().regions[0].m00 == kMaxM00);
  // Incomplete records as the RTL writes them: entries exact, flags and dropped_regions set.
  Record malformed = pipeline_record(spot_image(), 64, 48, static_cast<std::uint32_t>(in.size()));
  malformed.flags = (1u << kFlagMalformed) | (1u << kFlagLabelerOverrun);
  in.push_back(malformed);
  Record dropped = malformed;
  dropped.frame_index += 1;
  dropped.flags = (1u << kFlagRegionsDropped) | (1u << kFlagLabelsExhausted);
  dropped.dropped_regions = 65535;  // saturated
  in.push_back(dropped);
  ReaderStats st;
  std::vector<ReadError> errs, warns;
  const auto out = parse_records(bytes_of(in), &st, &errs, &warns);
  REQUIRE(errs.empty());
  REQUIRE(out.size() == in.size());
  for (std::size_t i = 0; i < in.size(); ++i) REQUIRE(out[i].regions == in[i].regions);
  REQUIRE(st.incomplete == 2);
  // Only the image size changes (16x4 -> 64x48 -> 132x100 -> 2048x2048 -> 64x48) warn.
  REQUIRE(st.size_changes == 4);
  REQUIRE(st.index_restarts == 0);
}

TEST_CASE(
    "reader: a CRC-valid record with impossible contents is rejected with its entry's "
    "offset, like a CRC error, and the records around it are kept") {
  const Record good = pipeline_record(spot_image(), 64, 48, 1);
  REQUIRE(good.regions.size() == 3);
  REQUIRE(good.regions[0].cell_x1 == good.regions[0].cell_x0 + 1);  // a 2x2-cell box
  struct Case {
    const char* name;
    std::function<void(Record&)> patch;
    const char* message;
    std::size_t offset;  // from the bad record's start
  };
  const std::size_t e0 = 16, e1 = 16 + 20, e2 = 16 + 40, t2 = 16 + 3 * 20 + 8;
  const std::vector<Case> cases = {
      {"m00 larger than a 2x2-cell box holds", [](Record& r) { r.regions[0].m00 = 100000; },
       "m00 = 100000, more than the 64 pixels of its 2x2-cell", e0},
      {"m00 = 65 in a 2x2-cell box", [](Record& r) { r.regions[0].m00 = 65; },
       "more than the 64 pixels", e0},
      {"m00 = 0", [](Record& r) { r.regions[1].m00 = 0; }, "m00 = 0", e1},
      {"x0 > x1", [](Record& r) { std::swap(r.regions[0].cell_x0, r.regions[0].cell_x1); },
       "inverted cell box", e0},
      {"y0 > y1", [](Record& r) { std::swap(r.regions[1].cell_y0, r.regions[1].cell_y1); },
       "inverted cell box", e1},
      {"cell x1 at width / 4", [](Record& r) { r.regions[0].cell_x1 = 16; },
       "outside the image's 16x12 cells", e0},
      {"cell y1 at height / 4", [](Record& r) { r.regions[1].cell_y1 = 12; },
       "outside the image's 16x12 cells", e1},
      {"centroid x left of the box", [](Record& r) { r.regions[0].m10 = 7 * r.regions[0].m00; },
       "centroid x = m10/m00 = 7.00 outside the pixels x = 8 ... 15", e0},
      {"centroid x right of the box", [](Record& r) { r.regions[0].m10 = 16 * r.regions[0].m00; },
       "centroid x", e0},
      {"centroid y below the box", [](Record& r) { r.regions[2].m01 = 44 * r.regions[2].m00; },
       "centroid y = m01/m00 = 44.00 outside the pixels y = 4 ... 43", e2},
      {"undefined flag bit 4", [](Record& r) { r.flags = 1u << 4; },
       "undefined trailer flag bits set (flags = 0x00000010", t2},
      {"undefined flag bit 15 beside a defined one",
       [](Record& r) { r.flags = (1u << 15) | (1u << kFlagMalformed); }, "undefined trailer flag",
       t2},
      {"dropped_regions without REGIONS_DROPPED",
       [](Record& r) {
         r.dropped_regions = 3;
         r.flags = 1u << kFlagMalformed;
       },
       "dropped_regions = 3 but the REGIONS_DROPPED flag is clear", t2 + 2},
  };
  const auto before = bytes_of({pipeline_record(spot_image(), 64, 48, 0)});
  const auto after = bytes_of({pipeline_record(spot_image(), 64, 48, 2)});
  for (const Case& c : cases) {
    INFO(c.name);
    Record bad = good;
    c.patch(bad);
    const auto bb = bytes_of({bad});  // serialize_words recomputes the CRC
    std::vector<std::uint8_t> s = before;
    s.insert(s.end(), bb.begin(), bb.end());
    s.insert(s.end(), after.begin(), after.end());
    ReaderStats st;
    std::vector<ReadError> errs;
    const auto out = parse_records(s, &st, &errs);
    REQUIRE(out.size() == 2);
    REQUIRE(out[0].frame_index == 0);
    REQUIRE(out[1].frame_index == 2);
    REQUIRE(st.errors == 1);
    REQUIRE(st.skipped_bytes == bb.size());
    REQUIRE(errs[0].message.find(c.message) != std::string::npos);
    REQUIRE(errs[0].message.find("record at offset " + std::to_string(before.size())) !=
            std::string::npos);
    REQUIRE(errs[0].offset == before.size() + c.offset);
  }
}

TEST_CASE("reader: REGIONS_DROPPED with dropped_regions = 0 is accepted (marked incomplete)") {
  Record r = pipeline_record(spot_image(), 64, 48, 0);
  r.flags = 1u << kFlagRegionsDropped;
  ReaderStats st;
  REQUIRE(parse_records(bytes_of({r}), &st).size() == 1);
  REQUIRE(st.errors == 0);
  REQUIRE(st.incomplete == 1);
}

TEST_CASE("reader: image sizes outside 16..2048 x 4..2048 or not multiples of 4 are rejected") {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{0, 512},
                                                             {12, 512},
                                                             {18, 512},
                                                             {2052, 512},
                                                             {512, 0},
                                                             {512, 2},
                                                             {512, 6},
                                                             {512, 2052}}) {
    INFO(w << "x" << h);
    Record r = make_record(0, 0);
    r.width = static_cast<std::uint16_t>(w);
    r.height = static_cast<std::uint16_t>(h);
    std::vector<ReadError> errs;
    REQUIRE(parse_records(bytes_of({r}), nullptr, &errs).empty());
    REQUIRE(errs.size() == 1);
    REQUIRE(errs[0].offset == 8);
    REQUIRE(errs[0].message.find("implausible image size " + std::to_string(w) + "x" +
                                 std::to_string(h)) != std::string::npos);
  }
}

TEST_CASE(
    "reader: an image size change mid-stream is a warning with its offset, the records "
    "are kept") {
  Record a = make_record(0, 1), b = make_record(1, 1), c = make_record(2, 1);
  b.width = 256;
  c.width = 256;
  ReaderStats st;
  std::vector<ReadError> errs, warns;
  const auto out = parse_records(bytes_of({a, b, c}), &st, &errs, &warns);
  REQUIRE(out.size() == 3);
  REQUIRE(errs.empty());
  REQUIRE(st.size_changes == 1);
  REQUIRE(warns.size() == 1);
  REQUIRE(warns[0].offset == size_of(a) + 8);
  REQUIRE(warns[0].message.find("image size changes from 512x512 to 256x512") != std::string::npos);
}

TEST_CASE(
    "reader: frame_index repeating, going back or jumping past 2^20 is warned about as a "
    "restart and not counted as dropped frames") {
  struct Case {
    std::uint32_t first, second;
    const char* message;
  };
  for (const Case& c : std::vector<Case>{
           {7, 7, "frame_index 7 repeats the previous record's"},
           {100, 3, "frame_index goes back from 100 to 3"},
           {0, (1u << 20) + 2, "frame_index jumps from 0 to 1048578"},
       }) {
    INFO(c.message);
    const Record a = make_record(c.first, 1);
    ReaderStats st;
    std::vector<ReadError> errs, warns;
    const auto out = parse_records(bytes_of({a, make_record(c.second, 1)}), &st, &errs, &warns);
    REQUIRE(out.size() == 2);
    REQUIRE(errs.empty());
    REQUIRE(st.frame_gaps == 0);
    REQUIRE(st.index_restarts == 1);
    REQUIRE(warns.size() == 1);
    REQUIRE(warns[0].offset == size_of(a) + 4);
    REQUIRE(warns[0].message.find(c.message) != std::string::npos);
    REQUIRE(warns[0].message.find("new stream") != std::string::npos);
  }
  // A constant index: one warning per record after the first.
  ReaderStats st;
  parse_records(bytes_of({make_record(5, 1), make_record(5, 1), make_record(5, 1)}), &st);
  REQUIRE(st.index_restarts == 2);
  REQUIRE(st.warnings == 2);
  // The counter wrapping from 2^32 - 1 to 0 and a gap of exactly 2^20 are ordinary steps.
  parse_records(
      bytes_of({make_record(0xFFFFFFFFu, 1), make_record(0, 1), make_record(1u << 20, 1)}), &st);
  REQUIRE(st.warnings == 0);
  REQUIRE(st.frame_gaps == (1u << 20) - 1);
}

TEST_CASE("reader: RecordReader on a directory names it and says it is a directory") {
  ::mkdir("test_record_reader_dir", 0777);
  REQUIRE_THROWS_WITH(RecordReader("test_record_reader_dir"),
                      Catch::Contains("test_record_reader_dir: is a directory"));
  ::rmdir("test_record_reader_dir");
}
