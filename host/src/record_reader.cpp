#include "blinkspot/host/record_reader.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "blinkspot/params.hpp"

namespace blinkspot::host {
namespace {

constexpr std::size_t kWordBytes = 4;
constexpr std::size_t kHeaderBytes = kHeaderWords * kWordBytes;
constexpr std::size_t kRegionBytes = kRegionWords * kWordBytes;
constexpr std::size_t kTrailerBytes = kTrailerWords * kWordBytes;
// H3 bits 31:21 are zero in every version-1 record.
constexpr std::uint32_t kHeaderReservedMask = 0xFFE00000u;
constexpr std::size_t kReadChunk = 1 << 16;
// Buffer bytes already parsed are dropped once this many have accumulated.
constexpr std::size_t kCompactThreshold = 1 << 16;

std::uint32_t load_word(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

std::string hex(std::uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof s, "0x%08X", v);
  return s;
}

}  // namespace

RecordParser::RecordParser(ErrorFn on_error) : on_error_(std::move(on_error)) {}

void RecordParser::feed(const std::uint8_t* data, std::size_t size) {
  if (finished_ || size == 0) return;
  buf_.insert(buf_.end(), data, data + size);
  stats_.bytes += size;
  parse(false);
}

void RecordParser::feed_words(const std::vector<std::uint32_t>& words) {
  std::vector<std::uint8_t> bytes;
  append_bytes(bytes, words);
  feed(bytes.data(), bytes.size());
}

void RecordParser::finish() {
  if (finished_) return;
  finished_ = true;
  parse(true);
}

bool RecordParser::pop(Record& out) {
  if (ready_.empty()) return false;
  out = std::move(ready_.front());
  ready_.pop_front();
  return true;
}

void RecordParser::report(std::uint64_t offset, std::string message) {
  ++stats_.errors;
  ReadError e{offset, std::move(message)};
  if (on_error_) on_error_(e);
  if (errors_.size() < kKeptErrors) errors_.push_back(std::move(e));
}

void RecordParser::skip(std::size_t n) {
  pos_ += n;
  stats_.skipped_bytes += n;
}

RecordParser::Step RecordParser::try_record(std::size_t start, std::size_t& length,
                                            ReadError& err) {
  const std::uint8_t* b = buf_.data() + start;
  const std::size_t n = buf_.size() - start;
  const std::uint64_t at = buf_offset_ + start;
  if (n < kHeaderBytes) return Step::kNeedMore;
  const std::uint32_t h2 = load_word(b + 8);
  const std::uint32_t h3 = load_word(b + 12);
  const std::uint32_t version = h3 & 0xFFu;
  if (version != kRecordVersion) {
    err = {at + 12, "record at offset " + std::to_string(at) + ": unsupported record version " +
                        std::to_string(version)};
    return Step::kBad;
  }
  if (h3 & kHeaderReservedMask) {
    err = {at + 12, "record at offset " + std::to_string(at) +
                        ": reserved header bits set (H3 = " + hex(h3) + ")"};
    return Step::kBad;
  }
  const int width = static_cast<int>(h2 & 0xFFFFu);
  const int height = static_cast<int>(h2 >> 16);
  if (width < kMinWidth || width > kLargestMaxWidth || width % kPixelsPerBeat != 0 ||
      height < kMinHeight || height > kLargestMaxHeight || height % kCellSize != 0) {
    err = {at + 8, "record at offset " + std::to_string(at) + ": implausible image size " +
                       std::to_string(width) + "x" + std::to_string(height)};
    return Step::kBad;
  }
  // 4-connected regions of a cell grid: at most one per two cells (a checkerboard).
  const std::size_t cells =
      static_cast<std::size_t>(width / kCellSize) * static_cast<std::size_t>(height / kCellSize);
  const std::size_t max_entries = (cells + 1) / 2;

  std::size_t p = kHeaderBytes;
  std::size_t entries = 0;
  for (;;) {
    if (n < p + kWordBytes) return Step::kNeedMore;
    const std::uint32_t v = load_word(b + p);
    if (v == kSyncTrailer) break;
    if (v == kSyncHeader) {
      err = {at + p, "record at offset " + std::to_string(at) +
                         " has no trailer: a new header starts at offset " +
                         std::to_string(at + p) + " (glued records)"};
      return Step::kBad;
    }
    if (v > kMaxM00) {
      err = {at + p, "record at offset " + std::to_string(at) + ": word " + hex(v) +
                         " where an entry's m00 (<= 2^22) or the trailer was expected"};
      return Step::kBad;
    }
    if (n < p + kRegionBytes) return Step::kNeedMore;
    if (++entries > max_entries) {
      err = {at + p, "record at offset " + std::to_string(at) + ": more than " +
                         std::to_string(max_entries) + " entries, more than a " +
                         std::to_string(width) + "x" + std::to_string(height) + " frame can hold"};
      return Step::kBad;
    }
    p += kRegionBytes;
  }
  if (n < p + kTrailerBytes) return Step::kNeedMore;
  const std::uint32_t count = load_word(b + p + 4);
  const std::uint32_t t2 = load_word(b + p + 8);
  const std::uint32_t crc = load_word(b + p + 12);
  const std::uint32_t expect = crc32_bytes(b, p + 12);
  if (crc != expect) {
    err = {at + p + 12, "record at offset " + std::to_string(at) + ": CRC mismatch (trailer says " +
                            hex(crc) + ", data gives " + hex(expect) + ")"};
    return Step::kBad;
  }
  if (count != entries) {
    err = {at + p + 4, "record at offset " + std::to_string(at) + ": region_count " +
                           std::to_string(count) + " but " + std::to_string(entries) +
                           " entries before the trailer"};
    return Step::kBad;
  }
  Record r;
  r.frame_index = load_word(b + 4);
  r.width = static_cast<std::uint16_t>(width);
  r.height = static_cast<std::uint16_t>(height);
  r.version = static_cast<std::uint8_t>(version);
  r.theta_b = static_cast<std::uint8_t>(h3 >> 8);
  r.theta_l = static_cast<std::uint8_t>((h3 >> 16) & 0x1Fu);
  r.flags = static_cast<std::uint16_t>(t2 & 0xFFFFu);
  r.dropped_regions = static_cast<std::uint16_t>(t2 >> 16);
  r.crc = crc;
  r.regions.resize(entries);
  for (std::size_t i = 0; i < entries; ++i) {
    const std::uint8_t* e = b + kHeaderBytes + i * kRegionBytes;
    Region& g = r.regions[i];
    g.m00 = load_word(e);
    g.m10 = load_word(e + 4);
    g.m01 = load_word(e + 8);
    const std::uint32_t r3 = load_word(e + 12);
    const std::uint32_t r4 = load_word(e + 16);
    g.cell_x0 = static_cast<std::uint16_t>(r3 & 0xFFFFu);
    g.cell_y0 = static_cast<std::uint16_t>(r3 >> 16);
    g.cell_x1 = static_cast<std::uint16_t>(r4 & 0xFFFFu);
    g.cell_y1 = static_cast<std::uint16_t>(r4 >> 16);
  }
  if (have_last_frame_ && r.frame_index > last_frame_ + 1u && last_frame_ != 0xFFFFFFFFu)
    stats_.frame_gaps += r.frame_index - last_frame_ - 1u;
  have_last_frame_ = true;
  last_frame_ = r.frame_index;
  ++stats_.records;
  if (!r.complete()) ++stats_.incomplete;
  ready_.push_back(std::move(r));
  length = p + kTrailerBytes;
  return Step::kRecord;
}

void RecordParser::parse(bool at_end) {
  // After an error the bytes up to the next good header are one event, not one per byte.
  bool resyncing = false;
  const std::uint8_t sync[4] = {
      static_cast<std::uint8_t>(kSyncHeader), static_cast<std::uint8_t>(kSyncHeader >> 8),
      static_cast<std::uint8_t>(kSyncHeader >> 16), static_cast<std::uint8_t>(kSyncHeader >> 24)};
  for (;;) {
    const std::size_t size = buf_.size();
    std::size_t h = pos_;
    while (h + kWordBytes <= size && std::memcmp(buf_.data() + h, sync, kWordBytes) != 0) ++h;
    if (h + kWordBytes > size) {
      // No header: everything but a possible partial sync word at the end is garbage.
      const std::size_t keep = at_end ? 0 : std::min<std::size_t>(size - pos_, kWordBytes - 1);
      const std::size_t drop = size - pos_ - keep;
      if (drop > 0 && !resyncing && !in_garbage_)
        report(buf_offset_ + pos_, "no record header in " + std::to_string(drop) +
                                       " byte(s) from offset " +
                                       std::to_string(buf_offset_ + pos_));
      if (drop > 0) in_garbage_ = true;
      skip(drop);
      break;
    }
    if (h > pos_) {
      if (!resyncing && !in_garbage_)
        report(buf_offset_ + pos_, std::to_string(h - pos_) +
                                       " byte(s) of garbage before the header at offset " +
                                       std::to_string(buf_offset_ + h));
      skip(h - pos_);
    }
    in_garbage_ = false;
    std::size_t length = 0;
    ReadError err;
    const Step s = try_record(pos_, length, err);
    if (s == Step::kRecord) {
      pos_ += length;
      resyncing = false;
      continue;
    }
    if (s == Step::kNeedMore && !at_end) break;
    if (s == Step::kNeedMore)
      err = {buf_offset_ + size, "record at offset " + std::to_string(buf_offset_ + pos_) +
                                     " is truncated: the stream ends after " +
                                     std::to_string(size - pos_) + " of its bytes"};
    report(err.offset, err.message);
    resyncing = true;
    // The next record may start anywhere after this header, even inside it when the data was
    // shifted, so the search resumes one byte on.
    skip(1);
    in_garbage_ = true;
  }
  if (pos_ >= kCompactThreshold || pos_ == buf_.size()) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    buf_offset_ += pos_;
    pos_ = 0;
  }
}

RecordReader::RecordReader(const std::string& path, RecordParser::ErrorFn on_error)
    : chunk_(kReadChunk), parser_(std::move(on_error)) {
  if (path == "-") {
    file_ = stdin;
  } else {
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_)
      throw std::runtime_error(path + ": cannot open records file: " + std::strerror(errno));
    owns_ = true;
    struct stat st;
    if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode))
      size_ = static_cast<std::uint64_t>(st.st_size);
  }
}

RecordReader::~RecordReader() {
  if (owns_ && file_) std::fclose(file_);
}

bool RecordReader::next(Record& out) {
  while (!parser_.pop(out)) {
    if (eof_) return false;
    const std::size_t got = std::fread(chunk_.data(), 1, chunk_.size(), file_);
    if (got > 0) parser_.feed(chunk_.data(), got);
    if (got < chunk_.size()) {
      if (std::ferror(file_)) throw std::runtime_error("read error on the records stream");
      if (std::feof(file_)) {
        eof_ = true;
        parser_.finish();
      }
    }
  }
  return true;
}

std::vector<Record> parse_records(const std::vector<std::uint8_t>& bytes, ReaderStats* stats,
                                  std::vector<ReadError>* errors) {
  RecordParser parser;
  parser.feed(bytes.data(), bytes.size());
  parser.finish();
  std::vector<Record> out;
  Record r;
  while (parser.pop(r)) out.push_back(std::move(r));
  if (stats) *stats = parser.stats();
  if (errors) *errors = parser.errors();
  return out;
}

}  // namespace blinkspot::host
