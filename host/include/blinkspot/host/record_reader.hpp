// record_reader.hpp: reads the frame records of docs/interfaces.md section 2.1 from a byte
// stream (a file, standard input, or bytes handed over in process) and checks header, trailer,
// CRC and the contents of every entry (docs/interfaces.md 2.1, "What the reader checks").
// Bad, truncated or garbled data is reported with its byte offset; the reader then
// resynchronizes at the next valid header and counts the bytes it skipped. Valid records that
// break the stream's continuity (frame_index not advancing, an image size change) are kept and
// reported as warnings. It never reads outside its buffer and its work is bounded by the input
// size times the largest record.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "blinkspot/record.hpp"

namespace blinkspot::host {

struct ReadError {
  std::uint64_t offset = 0;  // byte offset in the stream of the offending data
  std::string message;
};

// A frame_index step beyond this many frames is a restarted stream, not dropped frames (the
// reader's warning and the Reconstructor's new stream use the same bound).
inline constexpr std::uint32_t kRestartFrameGap = 1u << 20;

struct ReaderStats {
  std::uint64_t bytes = 0;          // bytes consumed
  std::uint64_t records = 0;        // valid records delivered
  std::uint64_t incomplete = 0;     // of those, with any trailer flag set
  std::uint64_t skipped_bytes = 0;  // bytes not part of any valid record
  std::uint64_t errors = 0;         // error events (each reported through the callback)
  std::uint64_t frame_gaps = 0;     // frames missing between consecutive frame_index values
  std::uint64_t warnings = 0;       // warning events (each reported through the callback)
  // frame_index equal to, below, or more than kRestartFrameGap above the previous record's
  std::uint64_t index_restarts = 0;
  std::uint64_t size_changes = 0;  // records whose image size differs from the previous one's
};

// Push parser: feed bytes in any chunking, pop records. Chunking never changes the result.
class RecordParser {
 public:
  using ErrorFn = std::function<void(const ReadError&)>;
  // Errors go to `on_error` (if set) and are kept, at most `kKeptErrors` of them, in errors();
  // warnings likewise to `on_warning` and warnings().
  explicit RecordParser(ErrorFn on_error = nullptr, ErrorFn on_warning = nullptr);

  void feed(const std::uint8_t* data, std::size_t size);
  void feed_words(const std::vector<std::uint32_t>& words);
  // End of stream: whatever is left is a truncated record or garbage.
  void finish();
  // Next complete record, in stream order.
  bool pop(Record& out);

  const ReaderStats& stats() const { return stats_; }
  const std::vector<ReadError>& errors() const { return errors_; }
  const std::vector<ReadError>& warnings() const { return warnings_; }
  static constexpr std::size_t kKeptErrors = 1000;

 private:
  enum class Step { kRecord, kNeedMore, kBad };
  void parse(bool at_end);
  Step try_record(std::size_t start, std::size_t& length, ReadError& err);
  void report(std::uint64_t offset, std::string message);
  void warn(std::uint64_t offset, std::string message);
  void check_continuity(const Record& r, std::uint64_t at);
  void skip(std::size_t n);

  ErrorFn on_error_;
  ErrorFn on_warning_;
  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0;           // parse position in buf_
  std::uint64_t buf_offset_ = 0;  // stream offset of buf_[0]
  std::deque<Record> ready_;
  std::vector<ReadError> errors_;
  std::vector<ReadError> warnings_;
  ReaderStats stats_;
  bool have_last_frame_ = false;
  std::uint32_t last_frame_ = 0;
  std::uint16_t last_width_ = 0, last_height_ = 0;
  bool finished_ = false;
  // Inside a run of garbage already reported (spans feed() calls).
  bool in_garbage_ = false;
};

// Pull reader over a FILE* (a file, or stdin).
class RecordReader {
 public:
  // Opens `path` ("-" is standard input). Throws std::runtime_error if it cannot be opened or
  // is a directory.
  explicit RecordReader(const std::string& path, RecordParser::ErrorFn on_error = nullptr,
                        RecordParser::ErrorFn on_warning = nullptr);
  ~RecordReader();
  RecordReader(const RecordReader&) = delete;
  RecordReader& operator=(const RecordReader&) = delete;

  // Next valid record; false at the end of the stream. Throws std::runtime_error on I/O error.
  bool next(Record& out);
  const ReaderStats& stats() const { return parser_.stats(); }
  const std::vector<ReadError>& errors() const { return parser_.errors(); }
  const std::vector<ReadError>& warnings() const { return parser_.warnings(); }
  // Size of the input in bytes, or 0 when unknown (a pipe): for progress reports.
  std::uint64_t size() const { return size_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  bool owns_ = false;
  bool eof_ = false;
  std::uint64_t size_ = 0;
  std::vector<std::uint8_t> chunk_;
  RecordParser parser_;
};

// Parses a whole in-memory stream (for tests and in-process use).
std::vector<Record> parse_records(const std::vector<std::uint8_t>& bytes,
                                  ReaderStats* stats = nullptr,
                                  std::vector<ReadError>* errors = nullptr,
                                  std::vector<ReadError>* warnings = nullptr);

}  // namespace blinkspot::host
