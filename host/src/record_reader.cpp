#include "blinkspot/host/record_reader.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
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

std::string size_text(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

// The trailer flags the format defines (docs/interfaces.md 2.1); the rest of T2[15:0] is 0.
constexpr std::uint32_t kDefinedFlags = (1u << kTrailerFlagsBits) - 1u;
constexpr std::uint64_t kPixelsPerCell = kCellSize * kCellSize;

// What no pipeline can emit in a CRC-valid entry (docs/interfaces.md 2.1, "What the reader
// checks"): "" when the entry is possible, else why not. `cells_x`, `cells_y`: the header's
// image size in cells.
std::string impossible_entry(const Region& g, std::uint32_t cells_x, std::uint32_t cells_y) {
  auto box = [&] {
    return "cell box (" + std::to_string(g.cell_x0) + ", " + std::to_string(g.cell_y0) + ")-(" +
           std::to_string(g.cell_x1) + ", " + std::to_string(g.cell_y1) + ")";
  };
  if (g.m00 == 0) return "m00 = 0: a region has at least one pixel";
  if (g.cell_x0 > g.cell_x1 || g.cell_y0 > g.cell_y1) return "inverted " + box();
  if (g.cell_x1 >= cells_x || g.cell_y1 >= cells_y)
    return box() + " outside the image's " + std::to_string(cells_x) + "x" +
           std::to_string(cells_y) + " cells";
  const std::uint64_t bw = g.cell_x1 - g.cell_x0 + 1u, bh = g.cell_y1 - g.cell_y0 + 1u;
  if (g.m00 > kPixelsPerCell * bw * bh)
    return "m00 = " + std::to_string(g.m00) + ", more than the " +
           std::to_string(kPixelsPerCell * bw * bh) + " pixels of its " + std::to_string(bw) + "x" +
           std::to_string(bh) + "-cell " + box();
  // Every counted pixel lies in the box, so m10 / m00 and m01 / m00 do too (exact, in integers).
  const std::uint64_t m00 = g.m00;
  const std::uint64_t px0 = std::uint64_t{g.cell_x0} * kCellSize;
  const std::uint64_t px1 = std::uint64_t{g.cell_x1} * kCellSize + kCellSize - 1;
  const std::uint64_t py0 = std::uint64_t{g.cell_y0} * kCellSize;
  const std::uint64_t py1 = std::uint64_t{g.cell_y1} * kCellSize + kCellSize - 1;
  char c[64];
  if (g.m10 < px0 * m00 || g.m10 > px1 * m00) {
    std::snprintf(c, sizeof c, "%.2f", static_cast<double>(g.m10) / static_cast<double>(m00));
    return std::string("centroid x = m10/m00 = ") + c +
           " outside the pixels x = " + std::to_string(px0) + " ... " + std::to_string(px1) +
           " of its " + box();
  }
  if (g.m01 < py0 * m00 || g.m01 > py1 * m00) {
    std::snprintf(c, sizeof c, "%.2f", static_cast<double>(g.m01) / static_cast<double>(m00));
    return std::string("centroid y = m01/m00 = ") + c +
           " outside the pixels y = " + std::to_string(py0) + " ... " + std::to_string(py1) +
           " of its " + box();
  }
  return "";
}

}  // namespace

RecordParser::RecordParser(ErrorFn on_error, ErrorFn on_warning)
    : on_error_(std::move(on_error)), on_warning_(std::move(on_warning)) {}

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

void RecordParser::warn(std::uint64_t offset, std::string message) {
  ++stats_.warnings;
  ReadError e{offset, std::move(message)};
  if (on_warning_) on_warning_(e);
  if (warnings_.size() < kKeptErrors) warnings_.push_back(std::move(e));
}

void RecordParser::check_continuity(const Record& r, std::uint64_t at) {
  const std::string where = "record at offset " + std::to_string(at);
  if (have_last_frame_) {
    // Modulo 2^32: the counter wrapping from 0xFFFFFFFF to 0 is the next frame.
    const std::uint32_t step = r.frame_index - last_frame_;
    if (step > 1u && step <= kRestartFrameGap) {
      stats_.frame_gaps += step - 1u;
    } else if (step == 0) {
      ++stats_.index_restarts;
      warn(at + 4, where + ": frame_index " + std::to_string(r.frame_index) +
                       " repeats the previous record's (a duplicated record, or the counter "
                       "cleared at frame 0); reconstruction starts a new stream here");
    } else if (step > kRestartFrameGap) {
      ++stats_.index_restarts;
      const bool back = r.frame_index < last_frame_;
      warn(at + 4, where + ": frame_index " + (back ? "goes back" : "jumps") + " from " +
                       std::to_string(last_frame_) + " to " + std::to_string(r.frame_index) +
                       (back ? " (the frame counter was cleared or reset, another capture "
                               "follows, or the index is garbled)"
                             : " (more than 2^20 frames: a garbled index or another capture, "
                               "not dropped frames)") +
                       "; reconstruction starts a new stream here");
    }
    if (r.width != last_width_ || r.height != last_height_) {
      ++stats_.size_changes;
      warn(at + 8, where + " (frame_index " + std::to_string(r.frame_index) +
                       "): image size changes from " + size_text(last_width_, last_height_) +
                       " to " + size_text(r.width, r.height));
    }
  }
  have_last_frame_ = true;
  last_frame_ = r.frame_index;
  last_width_ = r.width;
  last_height_ = r.height;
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
                       size_text(width, height) + " (width a multiple of 4 in " +
                       std::to_string(kMinWidth) + " ... " + std::to_string(kLargestMaxWidth) +
                       ", height a multiple of 4 in " + std::to_string(kMinHeight) + " ... " +
                       std::to_string(kLargestMaxHeight) + ")"};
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
  const std::uint32_t flags = t2 & 0xFFFFu;
  const std::uint32_t dropped = t2 >> 16;
  if (flags & ~kDefinedFlags) {
    err = {at + p + 8, "record at offset " + std::to_string(at) +
                           ": undefined trailer flag bits set (flags = " + hex(flags) +
                           "; only bits 0-3 are defined)"};
    return Step::kBad;
  }
  if (dropped != 0 && !(flags & (1u << kFlagRegionsDropped))) {
    err = {at + p + 10, "record at offset " + std::to_string(at) + ": dropped_regions = " +
                            std::to_string(dropped) + " but the REGIONS_DROPPED flag is clear"};
    return Step::kBad;
  }
  Record r;
  r.frame_index = load_word(b + 4);
  r.width = static_cast<std::uint16_t>(width);
  r.height = static_cast<std::uint16_t>(height);
  r.version = static_cast<std::uint8_t>(version);
  r.theta_b = static_cast<std::uint8_t>(h3 >> 8);
  r.theta_l = static_cast<std::uint8_t>((h3 >> 16) & 0x1Fu);
  r.flags = static_cast<std::uint16_t>(flags);
  r.dropped_regions = static_cast<std::uint16_t>(dropped);
  r.crc = crc;
  r.regions.resize(entries);
  const std::uint32_t cells_x = static_cast<std::uint32_t>(width / kCellSize);
  const std::uint32_t cells_y = static_cast<std::uint32_t>(height / kCellSize);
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
    const std::string why = impossible_entry(g, cells_x, cells_y);
    if (!why.empty()) {
      const std::uint64_t eat = at + kHeaderBytes + i * kRegionBytes;
      err = {eat, "record at offset " + std::to_string(at) + ": entry " + std::to_string(i) +
                      " (offset " + std::to_string(eat) + ") is impossible: " + why};
      return Step::kBad;
    }
  }
  check_continuity(r, at);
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

RecordReader::RecordReader(const std::string& path, RecordParser::ErrorFn on_error,
                           RecordParser::ErrorFn on_warning)
    : path_(path == "-" ? "standard input" : path),
      chunk_(kReadChunk),
      parser_(std::move(on_error), std::move(on_warning)) {
  if (path == "-") {
    file_ = stdin;
  } else {
    struct stat dir;
    if (::stat(path.c_str(), &dir) == 0 && S_ISDIR(dir.st_mode))
      throw std::runtime_error(path + ": is a directory, not a records file");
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
      if (std::ferror(file_))
        throw std::runtime_error(path_ +
                                 ": read error on the records stream: " + std::strerror(errno));
      if (std::feof(file_)) {
        eof_ = true;
        parser_.finish();
      }
    }
  }
  return true;
}

std::vector<Record> parse_records(const std::vector<std::uint8_t>& bytes, ReaderStats* stats,
                                  std::vector<ReadError>* errors,
                                  std::vector<ReadError>* warnings) {
  RecordParser parser;
  parser.feed(bytes.data(), bytes.size());
  parser.finish();
  std::vector<Record> out;
  Record r;
  while (parser.pop(r)) out.push_back(std::move(r));
  if (stats) *stats = parser.stats();
  if (errors) *errors = parser.errors();
  if (warnings) *warnings = parser.warnings();
  return out;
}

}  // namespace blinkspot::host
