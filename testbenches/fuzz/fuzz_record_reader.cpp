// libFuzzer target: the record reader (docs/interfaces.md 2.1) on arbitrary bytes, fed in
// arbitrary chunks. Built with -DBLINKSPOT_FUZZ_RECONSTRUCT, the records it accepts also go
// through the reconstruction pipeline (a second, slower target: scripts/fuzz.sh --reconstruct).
// Invariants: no crash, no out-of-bounds access (ASan), no undefined behaviour (UBSan), no
// hang; every accepted record re-serializes to a valid record; every byte is either part of an
// accepted record or counted as skipped; chunking does not change the result.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <vector>

#ifdef BLINKSPOT_FUZZ_RECONSTRUCT
#include "blinkspot/host/reconstruct.hpp"
#endif
#include "blinkspot/host/record_reader.hpp"
#include "blinkspot/record.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

#ifdef BLINKSPOT_FUZZ_RECONSTRUCT
const blinkspot::host::HostConfig& fuzz_config() {
  static const blinkspot::host::HostConfig cfg = [] {
    blinkspot::host::HostConfig c;
    c.tracking.column_x0 = 76;
    c.tracking.column_pitch = 24;
    c.tracking.row_order = 1;
    c.tracking.k_f = 2;
    c.tracking.k_p = 3;
    return c;
  }();
  return cfg;
}
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace blinkspot;
  using namespace blinkspot::host;
  if (size == 0) return 0;
  // First byte: chunk size for the streaming parse.
  const std::size_t chunk = 1 + data[0];
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;

  RecordParser whole;
  whole.feed(body, n);
  whole.finish();
  RecordParser pieces;
  for (std::size_t off = 0; off < n; off += chunk)
    pieces.feed(body + off, std::min(chunk, n - off));
  pieces.finish();

  std::uint64_t record_bytes = 0;
#ifdef BLINKSPOT_FUZZ_RECONSTRUCT
  // Built on the first accepted record only: most mutated inputs hold none.
  std::optional<Reconstructor> rec;
  std::vector<FrameResult> out;
#endif
  Record a, b;
  while (whole.pop(a)) {
    if (!pieces.pop(b)) fail("chunked parse lost a record");
    const auto wa = serialize_words(a);
    if (wa != serialize_words(b)) fail("chunked parse changed a record");
    if (wa.back() != a.crc) fail("accepted record has a bad CRC");
    record_bytes += 4 * wa.size();
#ifdef BLINKSPOT_FUZZ_RECONSTRUCT
    if (!rec) rec.emplace(fuzz_config());
    rec->push(a, out);
    out.clear();
#endif
  }
  if (pieces.pop(b)) fail("chunked parse found an extra record");
#ifdef BLINKSPOT_FUZZ_RECONSTRUCT
  if (rec) rec->flush(out);
#endif
  const ReaderStats& s = whole.stats();
  if (s.bytes != n) fail("bytes consumed != input size");
  if (s.skipped_bytes + record_bytes != n) fail("skipped + record bytes != input size");
  if (s.skipped_bytes > 0 && s.errors == 0) fail("bytes skipped without an error");
  if (pieces.stats().skipped_bytes != s.skipped_bytes) fail("chunking changed skipped bytes");
  return 0;
}
