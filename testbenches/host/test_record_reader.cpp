// The record reader (docs/interfaces.md 2.1) on good streams and on every malformed input the
// format can suffer: truncation at each byte, flipped bits, wrong counts, glued records,
// garbage, wrong versions.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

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
    r.regions.push_back(Region{m00, m00 * (80u + 24u * i), m00 * (60u + 5u * i),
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
