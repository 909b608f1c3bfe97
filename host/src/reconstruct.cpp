#include "blinkspot/host/reconstruct.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <new>
#include <optional>
#include <stdexcept>
#include <type_traits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "blinkspot/host/column_match.hpp"
#include "blinkspot/host/column_model.hpp"
#include "blinkspot/host/decode.hpp"
#include "blinkspot/host/patterns.hpp"
#include "blinkspot/host/record_reader.hpp"
#include "blinkspot/host/select.hpp"
#include "blinkspot/host/track_batch.hpp"
#include "blinkspot/host/triangulation.hpp"

namespace blinkspot::host {
namespace {

constexpr int kNone = -1;  // φ: no column, no track, no blink state, no ID
// A region whose blink state cannot be checked (no reference sizes yet, or τ unknown).
constexpr int kNoCheck = -2;
// Smaller than the track's small reference by more than θ_I: a fragment (T13).
constexpr int kTooSmall = -3;
constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min() / 4;
// No run of frames (a start frame later than any frame).
constexpr std::int64_t kNoRun = std::numeric_limits<std::int64_t>::max();
// Blink words have at most this many bits (64 rows).
constexpr int kMaxIdBits = 6;
// A frame_index jump beyond this is a restarted stream (counters cleared), not dropped frames;
// the record reader warns about the same steps.
constexpr std::int64_t kMaxFrameGap = kRestartFrameGap;
// A column's camera line a x + b y + c = 0 must be steeper than 30 degrees from horizontal
// (|a| >= 0.5 |(a, b)|) for X to tell the columns apart.
constexpr double kMinColumnSteepness = 0.5;
// Camera and projector axes closer to parallel than this (squared sine): no closest point.
constexpr double kParallelAxes = 1e-12;
// Then the row order is probed at this many baselines in front of the projector.
constexpr double kFallbackDepthPerBaseline = 10.0;
// T17: this many frames of a region's cycle whose blink state contradicts its ID withdraw it.
constexpr int kCycleContradictions = 2;
// An empty slot of a track's vote ring (row IDs are below 64).
constexpr std::uint8_t kNoVote = 0xFF;
// A column's room for regions in by_column: at least this many more than the most it has had.
constexpr std::size_t kMinColumnMargin = 4;
// recycle() keeps at most this many spot arrays: more than the K_f + 1 frames that one push()
// or flush() can return at once are needed only by a caller that holds results back.
constexpr std::size_t kMaxSpareResults = 64;

// What the frame order τ of a frame makes of its blink-state step (Eq. 4.18): unknown (no
// step), the start bit (small reference), the end bit (large reference), or an ID frame
// (τ = 1..Q-2: a blink state). The per-region pass is compiled once for each, so that its
// branches on τ are decided per frame, not per region.
enum class FrameOrder { kUnknown, kStart, kEnd, kId };

// Set bits of a T17 cycle word, whose bits are the frame orders τ = 1..Q-2 (below
// kSmallWordBits): a table, one load (__builtin_popcount is a libgcc call without -mpopcnt, and
// the check runs it twice per region).
constexpr int kSmallWordBits = kMaxIdBits + 2;
struct BitCounts {
  std::array<std::uint8_t, std::size_t{1} << kSmallWordBits> n{};
  constexpr BitCounts() {
    for (std::size_t v = 1; v < n.size(); ++v)
      n[v] = static_cast<std::uint8_t>(n[v >> 1] + (v & 1));
  }
};
constexpr BitCounts kBitCounts{};
inline int count_bits(std::uint32_t small_word) { return kBitCounts.n[small_word]; }
// Set bits of a 64-bit word (a column's claimed rows), byte by byte from the same table.
inline int count_row_bits(std::uint64_t w) {
  int n = 0;
  for (; w != 0; w >>= kSmallWordBits) n += kBitCounts.n[w & ((1u << kSmallWordBits) - 1)];
  return n;
}
static_assert(kBitCounts.n[0] == 0 && kBitCounts.n[0xFF] == 8 && kBitCounts.n[0x50] == 2);

// A range of spot indices (one column's spots in Y order).
struct Span {
  const int* b;
  const int* e;
  const int* begin() const { return b; }
  const int* end() const { return e; }
};

// The per-track state of the temporal mode filter of Eq. 4.23: the q'' votes of the last
// `capacity` frames in a ring indexed by frame, with a histogram so that each frame costs O(1)
// (a rescan of the L_Y counters only when the current mode may have lost its lead). Every
// track's cursor, ring and histogram sit together in one block of VotePool's single array (no
// allocation per track): a frame's finalization, K_f frames after its tracks were last
// touched, then loads one or two cache lines per region instead of three or four in as many
// arrays.
struct VoteCursor {
  std::int64_t last = kNever;  // the frame of ring slot `head`
  // 16-bit fields (a 16-byte cursor, so that with a ring and counters of up to 48 bytes, as for
  // K_p + K_f + 1 + L_Y = 19 + 16, a track's block is one cache line): head is below the ring's
  // capacity and the counts below 256 (config.cpp: K_p + K_f < 255), the mode a row or kNone.
  std::uint16_t head = 0;
  std::int16_t mode = kNone;
  std::int16_t mode_count = 0;
  // An upper bound on every other value's count, so the mode needs a rescan only when it may
  // have been overtaken, not each time the window slides past one of its votes.
  std::int16_t bound = 0;
};
// The ring and counter bytes live in the storage of the VoteCursor units after each cursor; a
// unit without padding is copied byte for byte when the pool grows, so they survive it.
static_assert(std::has_unique_object_representations_v<VoteCursor>);
static_assert(sizeof(VoteCursor) == 16);

// Storage on cache-line boundaries (VotePool's blocks; C++17's aligned operator new).
template <class T>
struct LineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kLine{64};
  LineAllocator() = default;
  template <class U>
  LineAllocator(const LineAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kLine)); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, kLine); }
  template <class U>
  bool operator==(const LineAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const LineAllocator<U>&) const {
    return false;
  }
};

class VotePool {
 public:
  void configure(int values, int capacity) {
    values_ = static_cast<std::size_t>(values);
    capacity_ = static_cast<std::size_t>(capacity);
    // A block: the cursor, then the ring's bytes, then the counters', in cursor-sized units.
    stride_ = 1 + (capacity_ + values_ + sizeof(VoteCursor) - 1) / sizeof(VoteCursor);
    // A block of three units padded to a whole cache line (four units), so that none straddles
    // a line boundary (one, two or four never do). Larger blocks stay packed (at 64 rows, seven
    // units: padded to eight, bench_host's 64 x 64 rig was not faster).
    if (stride_ == 3) stride_ = 4;
  }
  // Storage for tracks 0 .. count - 1.
  void reserve_tracks(std::size_t count) {
    if (blocks_.size() < count * stride_) blocks_.resize(count * stride_);
  }
  // Forgets the track's votes (a new track in its slot); its ring and counters are cleared by
  // the next advance().
  void reset(int track) { cursor(track) = VoteCursor{}; }
  // Moves the window's end to frame k, dropping the votes that fall out of it.
  void advance(int track, std::int64_t k) {
    VoteCursor& c = cursor(track);
    if (c.last == k) return;  // already there (finalize() after this frame's add())
    std::uint8_t* ring = ring_of(track);
    std::uint8_t* counts = ring + capacity_;
    const std::int64_t cap = static_cast<std::int64_t>(capacity_);
    if (c.last == kNever || k - c.last >= cap) {
      std::fill(ring, ring + capacity_, kNoVote);
      std::fill(counts, counts + values_, 0);
      c.mode = kNone;
      c.mode_count = 0;
      c.bound = 0;
      c.last = k;
      c.head = 0;
      return;
    }
    // head is the slot of frame last; a cursor instead of k % cap (a 64-bit division).
    for (; c.last < k; ++c.last) {
      if (++c.head == capacity_) c.head = 0;
      std::uint8_t& slot = ring[c.head];
      if (slot != kNoVote) bump(counts, c, slot, -1);
      slot = kNoVote;
    }
  }
  // The vote of frame k (the newest frame).
  void add(int track, std::int64_t k, int id) {
    VoteCursor& c = cursor(track);
    std::uint8_t* const ring = reinterpret_cast<std::uint8_t*>(&c + 1);
    // The usual case, the track seen in the frame before: the new vote takes the slot of the
    // one leaving the window. When the two are the same value the -1 and +1 cancel (the mode's
    // count is restored; any other value's count is at most `bound` before and after, so it
    // stays), and the counters are left alone.
    // (A cursor never advanced has last = kNever, far below any frame's k - 1.)
    if (k == c.last + 1 && capacity_ > 1) {
      if (++c.head == capacity_) c.head = 0;
      c.last = k;
      std::uint8_t& slot = ring[c.head];
      if (slot == id) return;
      std::uint8_t* const counts = ring + capacity_;
      if (slot != kNoVote) bump(counts, c, slot, -1);
      slot = static_cast<std::uint8_t>(id);
      bump(counts, c, id, 1);
      return;
    }
    advance(track, k);
    ring[c.head] = static_cast<std::uint8_t>(id);
    bump(ring + capacity_, c, id, 1);
  }
  int mode(int track) {
    VoteCursor& c = cursor(track);
    if (c.bound > c.mode_count) rescan(ring_of(track) + capacity_, c);
    return c.mode_count > 0 ? c.mode : kNone;
  }
  // mode_at(track, k): advance(track, k), then mode(track), the track's block located once; for
  // a pass over many tracks, with the blocks' address and stride held by the caller (in a loop
  // whose byte stores would otherwise reload them from the pool for every track). Valid while
  // no track is added (reserve_tracks() may move the blocks).
  struct Reader {
    VotePool& pool;
    VoteCursor* blocks;
    std::size_t stride;
    int mode_at(int track, std::int64_t k) const {
      VoteCursor& c = blocks[static_cast<std::size_t>(track) * stride];
      if (c.last != k) pool.advance(track, k);
      if (c.bound > c.mode_count) pool.rescan(pool.ring_of(track) + pool.capacity_, c);
      return c.mode_count > 0 ? c.mode : kNone;
    }
  };
  Reader reader() { return {*this, blocks_.data(), stride_}; }

 private:
  VoteCursor& cursor(int track) { return blocks_[static_cast<std::size_t>(track) * stride_]; }
  // The units after the cursor, as bytes (unsigned char may alias any object's storage).
  std::uint8_t* ring_of(int track) { return reinterpret_cast<std::uint8_t*>(&cursor(track) + 1); }
  static void bump(std::uint8_t* counts, VoteCursor& c, int id, int delta) {
    const int n = counts[id] = static_cast<std::uint8_t>(counts[id] + delta);
    if (id == c.mode)
      c.mode_count = static_cast<std::int16_t>(n);
    else if (n > c.bound)
      c.bound = static_cast<std::int16_t>(n);
  }
  void rescan(const std::uint8_t* counts, VoteCursor& c) const {
    // Ties keep the previous mode (hysteresis), else the smaller ID.
    int best = kNone, best_count = 0;
    if (c.mode != kNone) {
      best = c.mode;
      best_count = counts[c.mode];
    }
    for (std::size_t v = 0; v < values_; ++v) {
      if (counts[v] > best_count) {
        best = static_cast<int>(v);
        best_count = counts[v];
      }
    }
    int second = 0;
    for (std::size_t v = 0; v < values_; ++v)
      if (static_cast<int>(v) != best && counts[v] > second) second = counts[v];
    c.mode = static_cast<std::int16_t>(best);
    c.mode_count = static_cast<std::int16_t>(best_count);
    c.bound = static_cast<std::int16_t>(second);
  }

  std::size_t values_ = 0, capacity_ = 0;
  std::size_t stride_ = 1;  // VoteCursor-sized units per track
  // Per track: its cursor, then capacity_ + values_ bytes; the first block on a line boundary.
  std::vector<VoteCursor, LineAllocator<VoteCursor>> blocks_;
};

// A track's blink-state part (Eq. 4.18-4.20), by track slot; its motion part (what the
// matching reads and moves) is in its column's ColumnTracks. On cache-line boundaries, two lines.
struct alignas(64) Track {
  // Reference sizes at the latest start-bit and end-bit frames (Eq. 4.18).
  double small_ref = 0.0;
  double large_ref = 0.0;
  std::int64_t small_frame = kNever;
  std::int64_t large_frame = kNever;
  // The first frame of the run of consecutive frames the track was seen in, up to its last.
  std::int64_t seen_since = kNever;
  // The blink states below packed as decode() reads them, bit Q-2-τ for frame order τ: the
  // known states' values, and the unknown ones (kNone).
  std::uint8_t word_bits = 0, unknown_bits = 0;
  // Blink state per frame order τ = 1..Q-2 and the frame it was seen in (read only where the
  // packed word may hold states older than Q frames: last, apart from the fields above).
  std::array<std::int8_t, kMaxIdBits + 2> bit{};
  std::array<std::int64_t, kMaxIdBits + 2> bit_frame{};
};
static_assert(sizeof(Track) == 128);

// The live tracks of one column, in the order of their last Y (after each frame's matching), as
// blocks of their motion fields (TrackBlock, track_batch.hpp: a structure of arrays in blocks of
// kLanes tracks): the matching's passes over a column read and write them in that order, and
// the usual case, each spot continuing the track at its own place, runs over contiguous
// entries with one pointer for all their fields (a slot's blink-state part stays in `Track`).
struct ColumnTracks {
  static constexpr std::size_t kLanes = TrackBlock::kLanes;
  std::vector<TrackBlock> blocks;  // entry a in lane a % kLanes of blocks[a / kLanes]
  std::size_t count = 0;
  // One entry, to move it (the list's sorts and its compaction).
  struct Entry {
    int id;
    double y, vy, gate, last_size;
    std::int64_t last_frame;
    bool established;
  };
  std::size_t size() const { return count; }
  int id(std::size_t a) const { return blocks[a / kLanes].id[a % kLanes]; }
  double y(std::size_t a) const { return blocks[a / kLanes].y[a % kLanes]; }
  Entry get(std::size_t a) const {
    const TrackBlock& b = blocks[a / kLanes];
    const std::size_t l = a % kLanes;
    return {b.id[l], b.y[l], b.vy[l], b.gate[l], b.last_size[l], b.last_frame[l], b.established[l]};
  }
  void set(std::size_t a, const Entry& e) {
    TrackBlock& b = blocks[a / kLanes];
    const std::size_t l = a % kLanes;
    b.id[l] = e.id;
    b.y[l] = e.y;
    b.vy[l] = e.vy;
    b.gate[l] = e.gate;
    b.last_size[l] = e.last_size;
    b.last_frame[l] = e.last_frame;
    b.established[l] = e.established;
  }
  void push(const Entry& e) {
    resize(size() + 1);
    set(size() - 1, e);
  }
  void resize(std::size_t n) {
    blocks.resize((n + kLanes - 1) / kLanes);
    count = n;
  }
};

// What finalize() needs of a region from its own frame, as one record.
struct SpotState {
  int column = kNone;
  int track = kNone;
  std::int8_t q2 = kNone;      // q (Eq. 4.19-4.20) from the matching, then q'' (Eq. 4.22)
  std::int8_t obs = kNoCheck;  // observed blink state for the consistency check (T13)
  bool shifted = false;        // off its track's prediction by more than shift_gate (T19)
  bool tall = false;           // taller than one spot can be (T20)
};

// One region of the frame being tracked (per-frame scratch, reused): the array of these goes to
// the pending frame whole (a swap, not a copy), where finalize() reads its SpotState part.
// Its blink-word ID q (Eq. 4.19-4.20) is held in q2 from the matching until check_column()
// replaces it with q'' (Eq. 4.21-4.22; the same value in a column whose IDs are complete and
// monotone): a record of 32 bytes, two to a cache line.
struct WorkSpot : SpotState {
  int near = kNone;  // nearest track slot during matching (in SpotState's tail padding)
  double uy = 0.0;   // undistorted centroid Y (X is in the frame's ux array)
  double size = 0.0;
};
static_assert(sizeof(WorkSpot) == 32);

// A WorkSpot's column and track, and its Y and size: adjacent fields, each pair written as one
// store where the CPU has SSE2 (Impl::bucket_regions(): two stores fewer per region, 2 % of a
// 16 x 16 frame).
// (offsetof on a class with a base is conditionally supported; GCC and Clang support it.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Winvalid-offsetof"
static_assert(offsetof(SpotState, track) == offsetof(SpotState, column) + sizeof(int) &&
              offsetof(WorkSpot, size) == offsetof(WorkSpot, uy) + sizeof(double));
#pragma GCC diagnostic pop
inline void store_column_track(WorkSpot& w, int column, int track) {
#if defined(__SSE2__)
  _mm_storel_epi64(reinterpret_cast<__m128i*>(&w.column),
                   _mm_unpacklo_epi32(_mm_cvtsi32_si128(column), _mm_cvtsi32_si128(track)));
#else
  w.column = column;
  w.track = track;
#endif
}
inline void store_y_size(WorkSpot& w, double uy, double size) {
#if defined(__SSE2__)
  _mm_storeu_pd(&w.uy, _mm_set_pd(size, uy));
#else
  w.uy = uy;
  w.size = size;
#endif
}

// A frame waiting K_f frames for its mode-filtered IDs: what finalize() needs, as arrays that
// keep their capacity from frame to frame (a ring of these; no allocation per frame).
struct PendingFrame {
  std::int64_t k = 0;
  std::uint32_t frame_index = 0;
  int tau = kNone;
  bool complete = true;
  std::size_t n = 0;
  std::vector<double> x_c, y_c, size;  // measured centroid and size
  std::vector<double> ux, uy;          // undistorted centroid
  // Column (xi), track, q'', T13, T19, T20: the frame's WorkSpot records, swapped in whole.
  std::vector<WorkSpot> state;
  double med_small = 0, med_large = 0;  // typical small and large spot sizes (T14)
  std::int64_t cycle_start = 0;         // T17: the frame's projector cycle
  std::size_t cycle_slot = 0;
  void resize(std::size_t count) {
    n = count;
    for (auto* v : {&x_c, &y_c, &size, &ux, &uy}) v->resize(count);
    state.resize(count);
  }
};

}  // namespace

std::size_t FrameResult::identified_count() const {
  std::size_t n = 0;
  for (const auto& s : spots) n += s.identified() ? 1 : 0;
  return n;
}

struct Reconstructor::Impl {
  HostConfig cfg;
  int q_count = 0;  // Q
  int bits = 0;     // Q - 2
  int lx = 0, ly = 0;
  int max_gap = 0;
  std::optional<Triangulator> tri;
  // Column model: X_c^xi(y) = col_x[xi] + col_slope[xi] (y - y_ref), monotone in xi.
  std::vector<double> col_x, col_slope;
  double y_ref = 0.0;
  double mean_pitch = 1.0;
  double inv_pitch = 1.0;
  int order = 1;
  std::vector<cv::Point2d> proj;  // projector centre of spot (xi, eta), index eta * lx + xi
  // The centres are separable (Eq. 4.2): X_p^xi per column, Y_p^eta per row.
  std::vector<double> proj_x, proj_y;
  // Lookup tables: the row of each blink word (Eq. 4.19-4.20 with L(); kNone for no row), and
  // the blink state b_τ^η of each row in each frame order, index τ * ly + η.
  std::vector<std::int8_t> row_of_word;
  std::vector<std::int8_t> state_of;

  // Stream state.
  bool started = false;
  std::uint32_t last_index = 0;
  std::int64_t k = 0;  // unwrapped frame counter
  int tau = kNone;
  int missed_in_row = 0;
  // The first frame of the current run of consecutive frames (gap 1) whose τ is known and one
  // more (mod Q) than the frame before's; kNoRun without one. A track seen in each of the
  // run's last Q frames has had every blink state τ = 1..Q-2 written within them (decode()).
  int prev_tau = kNone;
  std::int64_t tau_since = kNoRun;
  double last_total = 0.0;
  bool last_complete = false;
  // T14: median region size of the latest start-bit (all small) and end-bit (all large) frames.
  double med_small = 0.0, med_large = 0.0;
  int med_rows_large = 0;  // cell rows of the median region of the latest end-bit frame (T20)
  // The keys of the sizes and cell rows whose median is taken (select.hpp).
  std::vector<std::uint32_t> key32_scratch;
  std::vector<std::uint64_t> key64_scratch;
  // The frame's sizes are m00 values (integers below 2^32): it came as a record.
  bool integral_sizes = false;

  std::vector<Track> tracks;
  VotePool votes;
  // T17: the definite blink states each track showed in the ID frames of its recent projector
  // cycles, in cycle_slots slots (the layout below): bit τ of `known` set when frame τ of the cycle
  // had one, of `large` when it was large. row_bits[η]: bit τ set where b_τ^η = 1.
  struct CycleStates {
    std::int64_t start = kNever;  // the cycle's start-bit frame
    std::uint32_t known = 0, large = 0;
  };
  std::size_t cycle_slots = 0;
  // By slot, then track: slot s's row at s * cycle_tracks, track t's entry t of it (room for
  // cycle_tracks tracks per row). A frame's passes touch one slot: located once, a region's
  // entry is its row's entry `track` (no multiply by the slots, and four tracks to a line).
  std::size_t cycle_tracks = 0;
  std::vector<CycleStates> cycle_states;
  CycleStates* cycle_row(std::size_t slot) { return cycle_states.data() + slot * cycle_tracks; }
  std::vector<std::uint32_t> row_bits;
  std::int64_t cycle_start = kNever;  // of the current frame (τ known)
  std::size_t cycle_slot = 0;
  std::vector<int> free_tracks;
  std::vector<ColumnTracks> column_tracks;  // live tracks per column, sorted by y
  // Frames waiting for their future frames: a ring of K_f + 1 slots.
  std::vector<PendingFrame> pending;
  std::size_t pending_head = 0, pending_count = 0;
  ReconstructStats stats;

  // Per-frame scratch, reused frame to frame (structure of arrays where a pass is batched).
  std::vector<double> in_x, in_y, in_size;  // measured centroids and sizes
  std::vector<int> in_rows;                 // cell rows of each region's bounding box (0: unknown)
  std::vector<double> in_ux, in_uy;         // undistorted
  std::vector<int> in_col;                  // column of each undistorted centroid (Eq. 4.13)
  std::vector<WorkSpot> work;
  // Spots of column c: by_column[c column_stride() + 1 .. col_end[c]), each column with room for
  // the most regions a column has had (and a margin), so that the regions are bucketed as they
  // are assigned: no counting pass before a scatter pass. (Room for every region of the frame in
  // each column: at 64 x 64 spots, 64 buckets 32 kB apart, slower than the counting sort.) The
  // slot before each column's first holds the key -inf (by_column_y), so that the order test of
  // a region against the one before it needs no case for the column's first.
  std::size_t column_room = 0;
  std::size_t column_stride() const { return column_room + 1; }
  std::vector<int> col_end;
  // Whether a column's regions came out of Y order (then its bucket is sorted).
  std::vector<std::uint8_t> col_unsorted;
  std::vector<int> by_column;
  std::vector<double> by_column_y;  // the undistorted Y of each by_column entry (the sort key)
  // The live tracks of the column being matched (candidates), as arrays: each one's predicted
  // Y, its gate (θ_G or θ_J), its track, and the spot that claims it so far (claim, at distance
  // claim_d). cand_y has a sentinel on each side (-inf before the first, +inf after the last),
  // so that spots_continue_in_place() needs no case for the column's ends.
  std::vector<double> cand_y, cand_gate, cand_claim_d;
  std::vector<int> cand_pos, cand_claim;
  struct Candidates {
    double* y;  // y[-1] and y[n] are the sentinels
    double* gate;
    double* claim_d;
    int* pos;  // the candidate's entry in its column's ColumnTracks
    int* claim;
  };
  // Per column of the frame being tracked: whether one of its regions is kept from continuing a
  // track (T16: larger than any one spot; T20: taller).
  std::vector<std::uint8_t> col_excluded;
  std::vector<int> col_q, col_q1, col_q2;
  std::vector<int> col_anchor, col_next, col_interp;  // T21
  // Batched triangulation of a frame's identified spots.
  std::vector<int> tri_spot;
  std::vector<double> tri_cx, tri_cy, tri_px, tri_py, tri_x, tri_y, tri_z, tri_res;
  std::vector<std::uint8_t> tri_ok;
  // Spot arrays handed back by recycle(), reused by finalize() with their old size and
  // contents (every field of every record is written again). At most kMaxSpareResults.
  std::vector<std::vector<SpotResult>> spare_results;
  // Per column: bit η set when a region of the frame being finalized claimed row η (L_Y <= 64;
  // cleared per frame: one word per column). final_ids() only tests and sets it (an ID claimed
  // twice is rare); the claims are counted, in IdClaims, only in a frame where some ID was
  // claimed twice. (A word per column instead of a frame stamp per spot ID: no multiply for the
  // ID's index and no stamp to load and compare.)
  std::vector<std::uint64_t> rows_claimed;
  // withdraw_duplicates()'s claims without clearing a table per frame: IdClaims::stamp.
  std::uint64_t serial = 0;
  // Per spot ID: the claims in the frame being finalized (valid when stamp == serial).
  struct IdClaims {
    std::uint64_t stamp = 0;
    int count = 0;      // regions with the ID
    int voters = 0;     // of those, regions whose own frame voted for it (q'' = q*)
    int owner = kNone;  // the last such region
  };
  std::vector<IdClaims> id_claims;

  void init(const HostConfig& c, const Calibration* calib) {
    validate(c);
    cfg = c;
    const PatternParams& p = cfg.pattern;
    q_count = pattern_count(p);
    bits = q_count - 2;
    lx = p.spots_x;
    ly = p.spots_y;
    max_gap = cfg.tracking.max_track_gap > 0 ? cfg.tracking.max_track_gap : q_count - 1;
    proj.resize(static_cast<std::size_t>(lx * ly));
    for (int eta = 0; eta < ly; ++eta)
      for (int xi = 0; xi < lx; ++xi) proj[eta * lx + xi] = spot_center(p, xi, eta);
    proj_x.resize(static_cast<std::size_t>(lx));
    proj_y.resize(static_cast<std::size_t>(ly));
    for (int xi = 0; xi < lx; ++xi) proj_x[xi] = proj[xi].x;
    for (int eta = 0; eta < ly; ++eta) proj_y[eta] = proj[eta * lx].y;
    row_of_word.resize(std::size_t{1} << bits);
    for (std::uint32_t w = 0; w < row_of_word.size(); ++w)
      row_of_word[w] = static_cast<std::int8_t>(decode_blink_word(w, bits, ly));
    state_of.resize(static_cast<std::size_t>(q_count * ly));
    for (int t = 0; t < q_count; ++t)
      for (int eta = 0; eta < ly; ++eta)
        state_of[t * ly + eta] = static_cast<std::int8_t>(host::blink_state(p, t, eta));
    votes.configure(ly, cfg.tracking.k_p + cfg.tracking.k_f + 1);
    // A frame is final K_f frames later, and its cycle began up to Q - 1 frames before it.
    cycle_slots = static_cast<std::size_t>((cfg.tracking.k_f + q_count) / q_count + 2);
    row_bits.assign(static_cast<std::size_t>(ly), 0);
    for (int eta = 0; eta < ly; ++eta)
      for (int t = 1; t <= bits; ++t)
        row_bits[eta] |= static_cast<std::uint32_t>(state_of[t * ly + eta]) << t;
    pending.assign(static_cast<std::size_t>(cfg.tracking.k_f + 1), PendingFrame{});
    col_x.assign(lx, 0.0);
    col_slope.assign(lx, 0.0);
    if (calib)
      tri.emplace(*calib, cfg.tracking.undistort_tolerance, cfg.tracking.undistort_iterations,
                  cfg.tracking.undistort_grid);
    if (cfg.tracking.column_pitch > 0) {
      for (int xi = 0; xi < lx; ++xi)
        col_x[xi] = cfg.tracking.column_x0 + cfg.tracking.column_pitch * xi;
    } else {
      if (!calib)
        throw std::invalid_argument(
            "tracking.column_pitch = 0 derives the columns from a calibration, but none was "
            "given: set tracking.column_x0 and tracking.column_pitch");
      derive_columns(*calib);
    }
    if (lx > 1) {
      mean_pitch = (col_x[lx - 1] - col_x[0]) / (lx - 1);
      inv_pitch = 1.0 / mean_pitch;
      for (int xi = 1; xi < lx; ++xi)
        if ((col_x[xi] - col_x[xi - 1]) * mean_pitch <= 0)
          throw std::invalid_argument("camera columns X_c^xi are not monotone in xi (column " +
                                      std::to_string(xi) + ")");
    }
    order = cfg.tracking.row_order;
    if (order == 0) {
      if (!calib)
        throw std::invalid_argument(
            "tracking.row_order = 0 derives the row order from a calibration, but none was "
            "given: set tracking.row_order to 1 or -1");
      order = derive_row_order(*calib);
    }
    rows_claimed.assign(static_cast<std::size_t>(lx), 0);
    id_claims.assign(static_cast<std::size_t>(lx * ly), IdClaims{});
    column_tracks.assign(lx, {});
    col_end.assign(static_cast<std::size_t>(lx), 0);
    col_unsorted.assign(static_cast<std::size_t>(lx), 0);
    col_excluded.assign(static_cast<std::size_t>(lx), 0);
  }

  // Each column's camera line is the epipolar line of its middle spot (the thesis's columns
  // "parallel to the Y_c-axis independent of the 3D shape", Eq. 4.13).
  void derive_columns(const Calibration& c) {
    const cv::Matx34d pc = c.camera_projection();
    const cv::Vec3d cp = c.projector_center();
    const cv::Matx33d kpi = c.projector_matrix.inv();
    const cv::Matx33d rpt = c.projector_rotation.t();
    const cv::Vec4d e4(cp(0), cp(1), cp(2), 1.0);
    const cv::Vec3d epipole = pc * e4;
    y_ref = (c.camera_size.height - 1) / 2.0;
    for (int xi = 0; xi < lx; ++xi) {
      const cv::Point2d s = proj[(ly / 2) * lx + xi];
      const cv::Vec3d d = rpt * (kpi * cv::Vec3d(s.x, s.y, 1.0));
      const cv::Vec3d vanish = pc * cv::Vec4d(d(0), d(1), d(2), 0.0);
      const cv::Vec3d line = epipole.cross(vanish);
      const double norm = std::hypot(line(0), line(1));
      // |a| small: the line runs along X, and X no longer tells the columns apart.
      if (norm == 0 || std::fabs(line(0)) < kMinColumnSteepness * norm)
        throw std::invalid_argument(
            "the calibration puts the projector's columns on camera lines closer to horizontal "
            "than 30 degrees: blink-spot columns need a camera-projector baseline along Y_c");
      col_x[xi] = -(line(1) * y_ref + line(2)) / line(0);
      col_slope[xi] = -line(1) / line(0);
    }
  }

  // Whether row IDs grow with Y_c: both end spots of the middle column, at the depth where the
  // projector's middle ray passes closest to the camera's optical axis.
  int derive_row_order(const Calibration& c) const {
    const cv::Vec3d cc = c.camera_center(), cp = c.projector_center();
    const cv::Vec3d axis = c.camera_rotation.t() * cv::Vec3d(0, 0, 1);
    const cv::Matx33d kpi = c.projector_matrix.inv();
    const cv::Matx33d rpt = c.projector_rotation.t();
    auto ray = [&](int eta) {
      const cv::Point2d s = proj[eta * lx + lx / 2];
      return rpt * (kpi * cv::Vec3d(s.x, s.y, 1.0));
    };
    const cv::Vec3d dm = ray(ly / 2);
    // Closest approach of cp + s dm and cc + t axis.
    const cv::Vec3d w = cp - cc;
    const double a = dm.dot(dm), b = dm.dot(axis), cc2 = axis.dot(axis), d = dm.dot(w),
                 e = axis.dot(w);
    const double den = a * cc2 - b * b;
    double s = den > kParallelAxes ? (b * e - cc2 * d) / den : 0.0;
    if (!(s > 0)) s = kFallbackDepthPerBaseline * cv::norm(w) / std::sqrt(a);
    const Triangulator t(c);
    const cv::Vec3d d0 = ray(0), d1 = ray(ly - 1);
    // Same depth along the projector axis for both rays.
    const cv::Vec3d zp = rpt * cv::Vec3d(0, 0, 1);
    const double depth = s * dm.dot(zp);
    const cv::Vec3d x0 = cp + d0 * (depth / d0.dot(zp));
    const cv::Vec3d x1 = cp + d1 * (depth / d1.dot(zp));
    return t.project_camera(x1).y >= t.project_camera(x0).y ? 1 : -1;
  }

  double column_x(int xi, double y) const { return col_x[xi] + col_slope[xi] * (y - y_ref); }

  // The frame's regions into `work`: size, T20, undistorted Y and column (Eq. 4.13); each
  // region in a column appended to the column's bucket (by_column, by_column_y, col_end), which
  // keeps the record order within each column.
  // `merged_size`: T16's limit (MatchFrame::merged_size), for col_excluded.
  void assign_columns(std::size_t n, double merged_size) {
    const ColumnModel cm{col_x.data(), col_slope.data(), y_ref, inv_pitch, cfg.tracking.theta_d,
                         lx,           lx + 0.5};
    // Eq. 4.13 for every region in one batch (four per step where the CPU has AVX2); a region
    // without a size is given none below.
    in_col.resize(n);
    host::assign_columns(cm, n, in_ux.data(), in_uy.data(), in_col.data());
    // T20's limit: max_cell_rows, or one row more than the median large spot spans where the
    // spots are larger (med_rows_large: the latest end-bit frame's median). Before the first
    // end-bit frame the spots' height is not known yet: no region counts as tall.
    int max_rows = cfg.tracking.max_cell_rows;
    if (max_rows > 0) max_rows = med_rows_large > 0 ? std::max(max_rows, med_rows_large + 1) : 0;
    // No limit (0): a limit no region exceeds.
    const int rows_limit = max_rows > 0 ? max_rows : std::numeric_limits<int>::max();
    while (!bucket_regions(n, rows_limit, merged_size)) {
      // A column outgrew its room: room for the most regions a column has now, half as many
      // again, and the frame bucketed again.
      std::size_t most = 0;
      for (int c = 0; c < lx; ++c)
        most = std::max(most, static_cast<std::size_t>(col_end[c]) - (c * column_stride() + 1));
      column_room = most + most / 2 + kMinColumnMargin;
    }
  }

  // assign_columns()'s pass over the regions, with the columns' room as it is; false if a
  // column outgrew it (then its regions beyond the room overwrote the next column's: the frame
  // is bucketed again with more room). Whether a column fits is tested once per column after
  // the pass, not per region: the arrays have room for all n regions past the last column's
  // start, so that an overflowing region is still written inside them.
  bool bucket_regions(std::size_t n, int rows_limit, double merged_size) {
    const std::size_t room = column_room, stride = column_stride();
    if (by_column.size() < lx * stride + n) {
      by_column.resize(lx * stride + n);
      by_column_y.resize(lx * stride + n);
    }
    const double* const sz = in_size.data();
    const double* const uy = in_uy.data();
    const int* const rows = in_rows.data();
    const int* const col = in_col.data();
    WorkSpot* const ws = work.data();
    // Through local pointers (the key stores are doubles, which may alias the vectors').
    int* const end = col_end.data();
    int* const idx = by_column.data();
    double* const key = by_column_y.data();
    std::uint8_t* const unsorted = col_unsorted.data();
    std::uint8_t* const excluded = col_excluded.data();
    for (int c = 0; c < lx; ++c) {
      key[c * stride] = -std::numeric_limits<double>::infinity();
      end[c] = static_cast<int>(c * stride + 1);
      unsorted[c] = 0;
      excluded[c] = 0;
    }
    for (std::size_t i = 0; i < n; ++i) {
      // Only the fields read before the later steps write them (the records are reused frame to
      // frame): no track, no nearest track yet; a region in no column has nothing else read
      // (finalize() skips it), and the matching writes q (into q2), obs and shifted, check_column()
      // q'' of every region in a column. The column and track go as one 8-byte store, Y and size as
      // one 16-byte one (a region without a size, in no column, has its Y written but never read).
      // (Eight records built in AVX-512 registers and written with byte-masked stores, the same
      // bytes: no faster.)
      // (The size and Y in locals: the stores below may alias the arrays, and GCC read each
      // of them twice.)
      WorkSpot& w = ws[i];
      const double size = sz[i], y = uy[i];
      const int c = size > 0 ? col[i] : kNone;
      store_column_track(w, c, kNone);
      w.near = kNone;
      // T20: taller than one spot can be (its cell bounding box spans more cell rows along Y):
      // the parts of a spot cut by a depth edge onto two surfaces (or a spot and its
      // neighbour) joined into one region, its centroid between them. 0 rows: unknown.
      const bool tall = rows[i] > rows_limit;
      w.tall = tall;
      store_y_size(w, y, size);
      if (c == kNone) continue;
      const int pos = end[c]++;
      idx[pos] = static_cast<int>(i);
      key[pos] = y;
      // Out of Y order (the sort's test, made here where the key is at hand; the column's first
      // region is compared with the slot before it, -inf: never above).
      if (key[pos - 1] > y) unsorted[c] = 1;
      // A region that continues no track (T16, T20; match_column()). Rare: a branch, not a
      // read and write of the column's flag per region.
      if ((size > merged_size) | tall) excluded[c] = 1;
    }
    for (int c = 0; c < lx; ++c)
      if (static_cast<std::size_t>(end[c]) - (c * stride + 1) > room) return false;
    return true;
  }

  // Room for `count` tracks in each slot's row of cycle_states (the rows copied to their new
  // places; the room doubled, so that this is rare).
  void reserve_cycle_tracks(std::size_t count) {
    if (count <= cycle_tracks) return;
    const std::size_t room = std::max(count, 2 * cycle_tracks);
    std::vector<CycleStates> grown(room * cycle_slots);
    for (std::size_t s = 0; s < cycle_slots; ++s)
      std::copy_n(cycle_row(s), cycle_tracks, grown.data() + s * room);
    cycle_states.swap(grown);
    cycle_tracks = room;
  }

  // A track slot for a new track (its column's list holds it; a slot no list holds is free).
  int new_track() {
    int id;
    if (!free_tracks.empty()) {
      id = free_tracks.back();
      free_tracks.pop_back();
    } else {
      id = static_cast<int>(tracks.size());
      tracks.emplace_back();
      votes.reserve_tracks(tracks.size());
      reserve_cycle_tracks(tracks.size());
    }
    for (std::size_t s = 0; s < cycle_slots; ++s)
      cycle_row(s)[static_cast<std::size_t>(id)] = CycleStates{};
    Track& t = tracks[id];
    t.small_frame = t.large_frame = kNever;
    t.bit.fill(kNone);
    t.bit_frame.fill(kNever);
    t.word_bits = 0;
    t.unknown_bits = static_cast<std::uint8_t>((1u << bits) - 1);
    votes.reset(id);
    return id;
  }

  // T18: the sizes a region may have to serve as its track's reference size for a blink state
  // whose median region size in the latest start- or end-bit frame is `median` (0: unknown),
  // worked out once per frame: ok when !(size < lo) && !(size > hi); a check that is off, or
  // an unknown median, gives a bound no size passes (-inf, +inf).
  struct SizeRange {
    double lo, hi;
    bool ok(double size) const { return !(size < lo) && !(size > hi); }
  };
  SizeRange reference_sizes(double median) const {
    const TrackingParams& tp = cfg.tracking;
    const double inf = std::numeric_limits<double>::infinity();
    const bool known = median > 0;
    return {known && tp.min_size_ratio > 0 ? tp.min_size_ratio * median : -inf,
            known && tp.max_size_ratio > 0 ? tp.max_size_ratio * median : inf};
  }

  // Frame order τ(k) (Eq. 4.17): acquire the phase from the area ratio, then keep it from the
  // projector's period; two missed start-bit frames in a row drop the lock.
  void update_tau(std::int64_t gap, double total, bool complete) {
    const bool ratio_start = started && complete && last_complete && last_total > 0 &&
                             total / last_total < cfg.tracking.theta_s;
    if (tau == kNone) {
      if (ratio_start) tau = 0;
    } else {
      const int predicted = static_cast<int>((tau + gap) % q_count);
      const bool start_due = tau + gap >= q_count;
      tau = predicted;
      if (predicted == 0 && gap == 1) {
        if (ratio_start) {
          missed_in_row = 0;
        } else {
          ++stats.missed_starts;
          if (++missed_in_row >= 2) tau = kNone;
        }
      } else if (start_due && ratio_start) {
        // A dropped frame moved the start: trust the measurement.
        tau = 0;
      }
    }
    if (tau == 0) ++stats.start_frames;
  }

  // Eq. 4.19-4.20 with L(): the blink states of the last Q frames, as one odd-inverted Gray
  // word, back to the row (a table). One unknown bit is resolved by the track's current mode.
  // `all_recent`: every blink state of the track's word was written within the last Q frames
  // (it was seen in each of them, in one τ run), so the packed word is its word.
  // `t` is track slot `track` (located once by the caller).
  // `word`, `unknown`: t's packed word and unknown bits (t.word_bits, t.unknown_bits), as the
  // caller has just worked them out (in an ID frame), not read back from the track.
  // `rows`: row_of_word's table.
  int decode(const Track& t, int track, bool all_recent, std::uint32_t word, std::uint32_t unknown,
             const std::int8_t* rows) {
    if (!all_recent) {
      // The word is built MSB (slot 1) first by shifting, the unknown bits as a mask beside it;
      // a state older than Q frames is unknown.
      word = 0;
      unknown = 0;
      const std::int64_t oldest = k - q_count;
      for (int slot = 1; slot <= bits; ++slot) {
        const int b = (t.bit_frame[slot] > oldest) ? t.bit[slot] : kNone;
        word <<= 1;
        unknown <<= 1;
        if (b == kNone)
          unknown |= 1;
        else
          word |= static_cast<std::uint32_t>(b);
      }
    }
    if (unknown == 0) return rows[word];
    if ((unknown & (unknown - 1)) != 0) return kNone;  // more than one
    const int a = rows[word];
    const int b = rows[word | unknown];
    if (a == kNone || b == kNone) return a == kNone ? b : a;
    const int m = votes.mode(track);
    return (m == a || m == b) ? m : kNone;
  }

  // The frame's constants of the blink-state step, read once into a local record: the stores
  // to the tracks' state would otherwise reload them for each region.
  struct BlinkFrame {
    std::int64_t k;
    int tau, q;
    bool check;  // T13 runs (τ known, check_blink_state on)
    double theta_i;
    SizeRange small_sizes, large_sizes;  // T18 by the latest start- and end-bit frames
    std::int64_t cycle_start;
    std::size_t slot;
    // Whether the track has the reference sizes of Eq. 4.18 for this frame: the start-bit
    // frame of this cycle and the end-bit frame before it (or, when the track missed those, the
    // ones a cycle earlier).
    std::int64_t small_min, large_min;
    // The first frame of the last Q when they are all in the current τ run, else kNever: a
    // track seen since then has every blink state of its word within them (decode()).
    std::int64_t window_start;
    unsigned bit_mask;  // of τ in the packed word: bit Q - 2 - τ (ID frames)
    const std::int8_t* row_of_word;
  };
  BlinkFrame blink_frame() const {
    BlinkFrame f;
    f.k = k;
    f.tau = tau;
    f.q = q_count;
    f.check = tau != kNone && cfg.tracking.check_blink_state != 0;
    f.theta_i = cfg.tracking.theta_i;
    f.small_sizes = reference_sizes(med_small);
    f.large_sizes = reference_sizes(med_large);
    f.cycle_start = cycle_start;
    f.slot = cycle_slot;
    f.small_min = k - tau - q_count;
    f.large_min = k - tau - 1 - q_count;
    f.window_start = tau_since <= k - q_count + 1 ? k - q_count + 1 : kNever;
    f.bit_mask = 1u << (tau > 0 && tau < q_count - 1 ? static_cast<unsigned>(bits - tau) : 0u);
    f.row_of_word = row_of_word.data();
    return f;
  }

  // The blink state, reference sizes and blink word of a matched region (its track's state
  // after Eq. 4.18-4.20 and T13, T17, T18), right after the matching has moved the track to it.
  // `kOrder`: f.tau's FrameOrder; `t`: the region's track (s.track), located once by the caller;
  // `seen_before`: the track's observation before this one (ColumnTracks) was in frame k - 1,
  // `prev_size` its size.
  template <FrameOrder kOrder>
  // `cycles`: cycle_states' row of slot f.slot (cycle_row(f.slot)), located by the caller (the
  // aligned loop's once per column, where no new track can move the rows).
  // `track`: s.track, as the caller holds it.
  void update_blink_state(WorkSpot& s, int track, Track& t, bool seen_before, double prev_size,
                          const BlinkFrame& f, CycleStates* cycles) {
    if constexpr (kOrder == FrameOrder::kUnknown) {
      (void)seen_before;
      (void)prev_size;
      (void)cycles;
      (void)track;
      s.obs = static_cast<std::int8_t>(kNoCheck);
      s.q2 = kNone;
      return;
    }
    constexpr bool start = kOrder == FrameOrder::kStart, end = kOrder == FrameOrder::kEnd;
    constexpr bool id_frame = kOrder == FrameOrder::kId;
    const std::int64_t kk = f.k;
    const int ta = f.tau, q = f.q;
    const double theta_i = f.theta_i;
    const double size = s.size;
    // T13: the region's blink state against the references from before this frame (at the start
    // and end bits, the previous cycle's); kNoCheck when there are none.
    int obs = kNoCheck;
    if (f.check) {
      bool refs;
      if constexpr (start)
        refs = t.small_frame == kk - q && t.large_frame >= kk - 1 - q;
      else if constexpr (end)
        refs = t.small_frame == kk - ta && t.large_frame == kk - q;
      else
        refs = t.small_frame >= f.small_min && t.large_frame >= f.large_min;
      if (refs) {
        const int b = bsp::blink_state(size, t.small_ref, t.large_ref, theta_i);
        obs = b == kNone && size < t.small_ref - theta_i ? kTooSmall : b;
      }
    }
    s.obs = static_cast<std::int8_t>(obs);
    if (id_frame && obs >= 0) {
      CycleStates& c = cycles[static_cast<std::size_t>(track)];
      if (c.start != f.cycle_start) c = CycleStates{f.cycle_start, 0, 0};
      c.known |= 1u << ta;
      c.large |= static_cast<std::uint32_t>(obs) << ta;
    }
    // T18: a fragment or a merged region is no reference size (the track keeps the
    // previous cycle's, if recent enough).
    if constexpr (start) {
      if (f.small_sizes.ok(size)) {
        t.small_ref = size;
        t.small_frame = kk;
      }
      // The frame before a start bit is an end bit, also when τ was only now acquired.
      if (seen_before && t.large_frame != kk - 1 && f.large_sizes.ok(prev_size)) {
        t.large_ref = prev_size;
        t.large_frame = kk - 1;
      }
    } else if constexpr (end) {
      if (f.large_sizes.ok(size)) {
        t.large_ref = size;
        t.large_frame = kk;
      }
    } else {
      // Where T13 had no check: Eq. 4.18 when the references are valid.
      int b = kNone;
      if (obs >= 0)
        b = obs;
      else if (obs == kNoCheck && t.small_frame >= f.small_min && t.large_frame >= f.large_min)
        b = bsp::blink_state(size, t.small_ref, t.large_ref, theta_i);
      t.bit[ta] = static_cast<std::int8_t>(b);
      t.bit_frame[ta] = kk;
      const unsigned pos = f.bit_mask;
      unsigned word = t.word_bits & ~pos, unknown = t.unknown_bits & ~pos;
      if (b == kNone)
        unknown |= pos;
      else if (b)
        word |= pos;
      t.word_bits = static_cast<std::uint8_t>(word);
      t.unknown_bits = static_cast<std::uint8_t>(unknown);
      s.q2 = static_cast<std::int8_t>(
          decode(t, track, t.seen_since <= f.window_start, word, unknown, f.row_of_word));
      return;
    }
    s.q2 = static_cast<std::int8_t>(decode(t, track, t.seen_since <= f.window_start, t.word_bits,
                                           t.unknown_bits, f.row_of_word));
  }

  // Matches the spots of one column (sorted by y) to its live tracks (Eq. 4.15-4.16, run along
  // the column: Y, not X), one to one, nearest predicted position first.
  // Of a column's blink-word IDs q (Eq. 4.19-4.20) in Y order: whether every spot has one,
  // and whether the known ones are strictly monotone (in the row order).
  struct ColumnIds {
    bool complete = true;
    bool monotone = true;
  };

  // The matching's constants of one frame, worked out once for all its columns.
  struct MatchFrame {
    std::int64_t k;
    // Tracks gone for longer than any pending frame or match can reach back are forgotten; the
    // candidates are those seen within the last max_gap frames (Eq. 4.15: i = 1..Q-1).
    std::int64_t keep;
    int gap_max;
    bool predict;
    double theta_g;
    // θ_J (docs/host.md T12): a spot further than θ_J from an established track's prediction has
    // jumped at a depth edge and starts a track of its own rather than risk continuing the
    // neighbouring row's. A track seen once has no velocity yet: θ_G.
    double established_gate;
    // T16: a region larger than any one spot (two merged) continues no track: its centroid
    // lies between the two spots and would drag a track towards its neighbour's row.
    double merged_size;
    // T19's limit; off (shift_gate 0): a limit no distance exceeds.
    double shift_limit;
    double gain;
    int row_order;
    BlinkFrame blink;
    FrameOrder order;  // of blink.tau
  };
  MatchFrame match_frame() const {
    const TrackingParams& tp = cfg.tracking;
    const double inf = std::numeric_limits<double>::infinity();
    MatchFrame f;
    f.k = k;
    f.gap_max = max_gap;
    f.keep = std::max<std::int64_t>(max_gap, tp.k_f);
    f.predict = tp.predict_motion;
    f.theta_g = tp.theta_g;
    // From the configuration only, so the same in every frame of a stream: the aligned update
    // loop writes an established track's gate once (TrackBlock::established).
    f.established_gate = tp.theta_j > 0 ? std::min(tp.theta_g, tp.theta_j) : tp.theta_g;
    f.merged_size = tp.max_size_ratio > 0 && med_large > 0 ? tp.max_size_ratio * med_large : inf;
    f.shift_limit = tp.shift_gate > 0 ? tp.shift_gate : inf;
    f.gain = tp.velocity_gain;
    f.row_order = order;
    f.blink = blink_frame();
    f.order = tau == kNone         ? FrameOrder::kUnknown
              : tau == 0           ? FrameOrder::kStart
              : tau == q_count - 1 ? FrameOrder::kEnd
                                   : FrameOrder::kId;
    return f;
  }

  // The matching's last pass over a column's spots (in Y order): each region's track moved to it
  // (its matched candidate's, or a new one), then its blink state and blink-word ID; returns the
  // column's ColumnIds. `kOrder`: the frame's FrameOrder (mf.order).
  template <FrameOrder kOrder>
  // `in_place`: spots_continue_in_place() held, and spot i continues candidate i (its `track` is
  // not set); else each spot's `track` is its candidate's index, or kNone for a new track.
  // `aligned`: in_place, and candidate i is entry i of the column's list (every track of it a
  // candidate, in its order): then spot i updates entry i, without the candidates' `pos`.
  ColumnIds update_tracks(const MatchFrame& mf, int col, Span spots, const Candidates& cd,
                          bool in_place, bool aligned) {
    ColumnTracks& list = column_tracks[col];
    WorkSpot* const ws = work.data();
    const double shift_limit = mf.shift_limit;  // T19
    const double gain = mf.gain;
    const BlinkFrame bf = mf.blink;
    // The frame (mf.k) as bf's copy: update_blink_state() reads bf.k, and GCC, not knowing the
    // two equal, held both (one of them on the stack, reloaded per region).
    const std::int64_t kk = bf.k;
    const int row_order = mf.row_order;
    ColumnIds ids;
    // The last known q times the row order: the IDs are strictly monotone while it grows.
    int last_key = std::numeric_limits<int>::min();
    const std::size_t ns = static_cast<std::size_t>(spots.e - spots.b);
    const double established_gate = mf.established_gate;
    const double first_gate = mf.theta_g;
    if (aligned) {
      // Spot i on entry i: no candidate index to follow, the entries in order, lane j of a block
      // (one pointer for all of an entry's fields; one loop with the lane beside the index, not
      // a loop per block: GCC kept the inner loop's index on the stack).
      Track* const tr = tracks.data();                 // (no new track here)
      CycleStates* const cycles = cycle_row(bf.slot);  // (nor a resize)
      TrackBlock* block = list.blocks.data();
      const double* const cy = cd.y;
      for (std::size_t i = 0, j = 0; i < ns; ++i, ++j) {
        if (j == ColumnTracks::kLanes) {
          j = 0;
          ++block;
        }
        WorkSpot& s = ws[spots.b[i]];
        const int id = block->id[j];
        s.track = id;
        Track& t = tr[static_cast<std::size_t>(id)];
        // As below, with lane j of the block for the candidate's entry. (The record's Y, not
        // the column's sort keys, which hold the same values: one pointer fewer to hold.)
        const double uy = s.uy;
        const std::int64_t last = block->last_frame[j];
        const bool established = block->established[j];
        s.shifted = std::fabs(uy - cy[i]) > shift_limit && established;
        const std::int64_t dt = kk - last;
        const double ty = block->y[j];
        const double step = dt == 1 ? uy - ty : (uy - ty) / static_cast<double>(dt);
        block->vy[j] += gain * (step - block->vy[j]);
        if (dt != 1) t.seen_since = kk;
        // (An established track has the established gate already.)
        if (!established) {
          block->established[j] = true;
          block->gate[j] = established_gate;
        }
        block->y[j] = uy;
        block->last_frame[j] = kk;
        const double prev_size = block->last_size[j];
        block->last_size[j] = s.size;
        update_blink_state<kOrder>(s, id, t, dt == 1, prev_size, bf, cycles);
        const int v = s.q2;
        if (v == kNone) {
          ids.complete = false;
          continue;
        }
        const int key = v * row_order;
        if (key <= last_key) ids.monotone = false;
        last_key = key;
      }
      return ids;
    }
    for (std::size_t i = 0; i < ns; ++i) {
      WorkSpot& s = ws[spots.b[i]];
      const int candidate = in_place ? static_cast<int>(i) : s.track;
      // The region's track, located once (new_track() may move the tracks: after it, again),
      // and its entry in the column's list (lane l of its block; new_track() and the list's
      // push may move those too).
      Track* tp;
      std::size_t p;
      if (candidate != kNone) {
        const std::size_t c = static_cast<std::size_t>(candidate);
        p = static_cast<std::size_t>(cd.pos[c]);
        TrackBlock& b = list.blocks[p / ColumnTracks::kLanes];
        const std::size_t l = p % ColumnTracks::kLanes;
        s.track = b.id[l];
        tp = &tracks[static_cast<std::size_t>(s.track)];
        // T19: how far an established track's region landed from its prediction (the
        // candidate's y; a new track is not established).
        s.shifted = std::fabs(s.uy - cd.y[c]) > shift_limit && b.established[l];
        // A candidate was seen within max_gap frames, so it has a last frame to step from.
        const std::int64_t dt = kk - b.last_frame[l];
        const double ty = b.y[l];
        const double step = dt == 1 ? s.uy - ty : (s.uy - ty) / static_cast<double>(dt);
        b.vy[l] += gain * (step - b.vy[l]);
        if (dt != 1) tp->seen_since = kk;
        // A candidate has a last frame: continued, it is established.
        b.established[l] = true;
        b.gate[l] = established_gate;
      } else {
        s.track = new_track();
        p = list.size();
        // (Its sizes are read only after a frame with one.)
        list.push({s.track, 0.0, 0.0, first_gate, 0.0, kNever, false});
        s.shifted = false;
        tp = &tracks[static_cast<std::size_t>(s.track)];
        tp->seen_since = kk;
      }
      Track& t = *tp;
      TrackBlock& b = list.blocks[p / ColumnTracks::kLanes];
      const std::size_t l = p % ColumnTracks::kLanes;
      const std::int64_t prev_frame = b.last_frame[l];
      const double prev_size = b.last_size[l];
      b.y[l] = s.uy;
      b.last_frame[l] = kk;
      b.last_size[l] = s.size;
      // Each region has a track of its own, so its blink state can follow at once, while its
      // record and track are at hand.
      // (new_track() may have resized cycle_states: located per region.)
      update_blink_state<kOrder>(s, s.track, t, prev_frame == kk - 1, prev_size, bf,
                                 cycle_row(bf.slot));
      const int v = s.q2;
      if (v == kNone) {
        ids.complete = false;
        continue;
      }
      const int key = v * row_order;
      if (key <= last_key) ids.monotone = false;
      last_key = key;
    }
    return ids;
  }

  // Returns the column's ColumnIds, worked out in the pass that finds them.
  // `ys`: the spots' undistorted Y, in the order of [spots_begin, spots_end).
  ColumnIds match_column(const MatchFrame& mf, int col, const int* spots_begin,
                         const int* spots_end, const double* ys) {
    const Span spots{spots_begin, spots_end};
    const std::size_t spots_count = static_cast<std::size_t>(spots_end - spots_begin);
    ColumnTracks& list = column_tracks[col];
    // The frame's constants in locals: the stores to the tracks, candidates and regions below
    // would otherwise reload them for each one.
    const std::int64_t kk = mf.k;
    const int gap_max = mf.gap_max;
    const bool predict = mf.predict;
    const std::int64_t keep = mf.keep;
    // The candidates' arrays (no push_back per field), sized for the whole list once, nt of
    // them used.
    if (cand_y.size() < list.size() + 2) {
      cand_y.resize(list.size() + 2);
      for (auto* v : {&cand_gate, &cand_claim_d}) v->resize(list.size());
      for (auto* v : {&cand_pos, &cand_claim}) v->resize(list.size());
      cand_y[0] = -std::numeric_limits<double>::infinity();
    }
    Candidates cd{cand_y.data() + 1, cand_gate.data(), cand_claim_d.data(), cand_pos.data(),
                  cand_claim.data()};
    std::size_t nt = 0;
    std::size_t w = 0;
    // Whether the candidates' predicted Y are out of order (in the list's order of last Y).
    bool unsorted = false;
    double last_y = -std::numeric_limits<double>::infinity();
    // Usually every track of the list is a candidate: their predictions and gates in one batch.
    const bool all = predict_tracks(list.size(), list.blocks.data(), kk, gap_max, predict, cd.y,
                                    cd.gate, unsorted);
    // Candidate a is entry a then: `pos` is written only where it is read (the sort below, and
    // the update of a column not matched in place).
    bool pos_written = !all;
    const auto write_pos = [&] {
      for (std::size_t a = 0; a < nt; ++a) cd.pos[a] = static_cast<int>(a);
      pos_written = true;
    };
    if (all) {
      nt = w = list.size();
      if (unsorted) write_pos();
    } else {
      unsorted = false;
      // Through a local pointer (the stores to the candidates and the list would otherwise
      // reload the vector's own).
      const std::size_t nl = list.size();
      const TrackBlock* const blocks = list.blocks.data();
      for (std::size_t a = 0; a < nl; ++a) {
        const TrackBlock& b = blocks[a / ColumnTracks::kLanes];
        const std::size_t l = a % ColumnTracks::kLanes;
        const std::int64_t age = kk - b.last_frame[l];
        if (age > keep) {
          free_tracks.push_back(b.id[l]);
          continue;
        }
        // The list closes up behind a forgotten track (rare: else every entry stays; an entry
        // before this one, so b's lane l stays as it is).
        if (w != a) list.set(w, list.get(a));
        if (age <= gap_max) {
          cd.pos[nt] = static_cast<int>(w);
          const double y = predict ? b.y[l] + b.vy[l] * static_cast<double>(age) : b.y[l];
          unsorted |= last_y > y;
          last_y = y;
          cd.y[nt] = y;
          cd.gate[nt] = b.gate[l];
          ++nt;
        }
        ++w;
      }
    }
    if (w != list.size()) list.resize(w);
    // The merge below walks both lists in Y order, so the candidates must be in the order of
    // their *predicted* Y: a track whose velocity estimate came from a jump (or that was last
    // seen frames ago) can predict past its neighbours, and left in track order it stopped the
    // walk there and cut every later spot of the column off its track (they all started new
    // tracks and lost their IDs for a cycle; docs/host.md T15). Nearly sorted: insertion sort.
    for (std::size_t a = unsorted ? 1 : nt; a < nt; ++a) {
      if (!(cd.y[a - 1] > cd.y[a])) continue;  // in place: no copy
      const double y = cd.y[a], gate = cd.gate[a];
      const int pos = cd.pos[a];
      std::size_t b = a;
      for (; b > 0 && cd.y[b - 1] > y; --b) {
        cd.y[b] = cd.y[b - 1];
        cd.gate[b] = cd.gate[b - 1];
        cd.pos[b] = cd.pos[b - 1];
      }
      cd.y[b] = y;
      cd.gate[b] = gate;
      cd.pos[b] = pos;
    }
    cd.y[nt] = std::numeric_limits<double>::infinity();
    const double merged_size = mf.merged_size;  // T16
    // Each spot claims the candidate at its own place, as merge() would: no losers.
    const bool in_place = !col_excluded[static_cast<std::size_t>(col)] &&
                          spots_continue_in_place(ys, spots_count, cd.y, cd.gate, nt);
    if (!in_place) merge(spots, cd, nt, merged_size);
    const bool aligned = in_place && all && !unsorted;
    if (!aligned && !pos_written) write_pos();
    ColumnIds ids;
    switch (mf.order) {
      case FrameOrder::kUnknown:
        ids = update_tracks<FrameOrder::kUnknown>(mf, col, spots, cd, in_place, aligned);
        break;
      case FrameOrder::kStart:
        ids = update_tracks<FrameOrder::kStart>(mf, col, spots, cd, in_place, aligned);
        break;
      case FrameOrder::kEnd:
        ids = update_tracks<FrameOrder::kEnd>(mf, col, spots, cd, in_place, aligned);
        break;
      case FrameOrder::kId:
        ids = update_tracks<FrameOrder::kId>(mf, col, spots, cd, in_place, aligned);
        break;
    }
    // The list is already in the order of the tracks' new Y when every track of it was a
    // candidate, the candidates were in its order, and each took the next spot in Y order.
    if (in_place && !unsorted && nt == list.size() && nt == spots_count) return ids;
    // Insertion sort by y: the order changes little from frame to frame.
    const std::size_t nl = list.size();
    // `top`: the largest y of the sorted prefix, held across the loop (an insertion below it
    // leaves it at the prefix's end).
    double top = nl > 0 ? list.y(0) : 0.0;
    for (std::size_t a = 1; a < nl; ++a) {
      const double y = list.y(a);
      if (!(top > y)) {
        top = y;
        continue;
      }
      const ColumnTracks::Entry e = list.get(a);
      std::size_t b = a;
      while (b > 0 && list.y(b - 1) > y) {
        list.set(b, list.get(b - 1));
        --b;
      }
      list.set(b, e);
    }
    return ids;
  }

  // Eq. 4.15-4.16 along the column: each spot claims its nearest candidate within the gate, a
  // nearer spot taking it over; the spots left without one (losers) then take an unclaimed
  // candidate next to their nearest. Sets each spot's `track` to its candidate's index in cd.
  void merge(Span spots, const Candidates& cd, std::size_t nt, double merged_size) {
    WorkSpot* const ws = work.data();
    const double tg = cfg.tracking.theta_g;
    std::fill(cd.claim, cd.claim + nt, kNone);  // (claim_d is read only with a claim)
    std::size_t j = 0;
    // Whether a region near a track lost it (the pass for the losers is skipped without one).
    bool losers = false;
    // The regions' track and near are still kNone from assign_columns().
    for (int si : nt > 0 ? spots : Span{spots.e, spots.e}) {
      WorkSpot& s = ws[si];
      // T20: nor does a region taller than one spot, for the same reason.
      if (s.size > merged_size || s.tall) continue;
      double dj = std::fabs(cd.y[j] - s.uy);
      bool walked = false;
      for (; j + 1 < nt; ++j) {
        const double next = std::fabs(cd.y[j + 1] - s.uy);
        if (!(next <= dj)) break;
        dj = next;
        walked = true;
      }
      // Predictions may cross by a little: look one further on each side. The walk has already
      // compared the next one (it stopped because that one is not nearer, or there is none), so
      // only the one before can be nearer (strictly: a tie keeps j); and when the walk came
      // from it, it is not (the walk moved on because this one is at least as near).
      std::size_t best = j;
      double bd = dj;
      if (!walked && j > 0) {
        const double d = std::fabs(cd.y[j - 1] - s.uy);
        if (d < bd) {
          bd = d;
          best = j - 1;
        }
      }
      // `near` is read only for a region that ends up without a track (the losers' pass): it
      // is written when a region loses, not for each claim.
      int& claim = cd.claim[best];
      if (bd >= cd.gate[best]) {
        s.near = static_cast<int>(best);
        losers = true;
        continue;
      }
      if (claim == kNone || bd < cd.claim_d[best]) {
        if (claim != kNone) {
          ws[claim].track = kNone;
          ws[claim].near = static_cast<int>(best);  // its nearest, as this region's
          losers = true;
        }
        claim = si;
        cd.claim_d[best] = bd;
        s.track = static_cast<int>(best);
      } else {
        s.near = static_cast<int>(best);
        losers = true;
      }
    }
    // Losers (two spots nearest to one track: a split ghost, or a spot entering the column)
    // take an unclaimed track next to their nearest within θ_G, else start one of their own.
    for (int si : losers ? spots : Span{spots.e, spots.e}) {
      WorkSpot& s = ws[si];
      if (s.track != kNone || s.near == kNone) continue;
      const std::size_t lo = s.near > 0 ? static_cast<std::size_t>(s.near - 1) : 0;
      const std::size_t hi = std::min(nt, static_cast<std::size_t>(s.near + 2));
      double bd = tg;
      for (std::size_t c = lo; c < hi; ++c) {
        const double d = std::fabs(cd.y[c] - s.uy);
        if (cd.claim[c] == kNone && d < bd && d < cd.gate[c]) {
          bd = d;
          s.track = static_cast<int>(c);
        }
      }
      if (s.track != kNone) cd.claim[static_cast<std::size_t>(s.track)] = si;
    }
  }

  // Eq. 4.21-4.22 over one column, spots in Y order, and the regions' votes (Eq. 4.23); `ids`
  // from the matching.
  void check_column(Span spots, ColumnIds ids) {
    const std::size_t n = static_cast<std::size_t>(spots.e - spots.b);
    // Usually every spot has an ID and the IDs are already strictly monotone: then the longest
    // monotone subsequence is all of them (q' = q, without the O(n log n) search) and nothing
    // is left to interpolate (q'' = q').
    const bool monotone = ids.monotone, complete = ids.complete;
    // Each region's q'' goes to its track's vote ring (Eq. 4.23) as soon as it is known.
    const std::int64_t kk = k;
    if (monotone && complete) {
      // Through a local pointer (the vote stores are bytes, which may alias the vector's own).
      WorkSpot* const ws = work.data();
      for (const int i : spots) {
        const WorkSpot& s = ws[i];
        votes.add(s.track, kk, s.q2);
      }
      return;
    }
    col_q.resize(n);
    for (std::size_t j = 0; j < n; ++j) col_q[j] = work[spots.b[j]].q2;
    if (monotone)
      col_q1 = col_q;
    else
      bsp::space_check(col_q, order, col_q1);
    if (std::find(col_q1.begin(), col_q1.end(), kNone) == col_q1.end()) {
      col_q2 = col_q1;  // nothing to interpolate (Eq. 4.22 changes only unknown entries)
    } else {
      bsp::interpolate(col_q1, order, ly, col_q2);
      if (cfg.tracking.interpolate_from_modes) interpolate_from_modes(spots);
    }
    for (std::size_t j = 0; j < n; ++j) {
      WorkSpot& s = work[spots.b[j]];
      s.q2 = static_cast<std::int8_t>(col_q2[j]);
      if (s.q2 != kNone)
        votes.add(s.track, kk, s.q2);
      else
        votes.advance(s.track, kk);
    }
  }

  // T21: Eq. 4.22 for the spots that it left unknown, with the neighbours' mode-filtered IDs
  // (Eq. 4.23 so far) as anchors where their own frame decoded none. After a depth edge has
  // passed down a column, every spot below it is on a new track without a blink word; the
  // tracks that already have a mode kept their IDs, but Eq. 4.22 on q' alone found no anchor,
  // and a spot that started its track there (the last row, coming onto the edge) stayed
  // unknown for a full cycle. The anchors are taken only where they keep the column strictly
  // monotone; spots that have a mode of their own keep q'' = φ (no self-vote).
  void interpolate_from_modes(Span spots) {
    const std::size_t n = static_cast<std::size_t>(spots.e - spots.b);
    col_anchor.resize(n);
    col_next.resize(n);
    // The next known q' below each spot, for the monotonicity of an anchor.
    int next = kNone;
    for (std::size_t j = n; j-- > 0;) {
      col_next[j] = next;
      if (col_q1[j] != kNone) next = col_q1[j];
    }
    bool any = false;
    int last = kNone;
    for (std::size_t j = 0; j < n; ++j) {
      int a = col_q1[j];
      if (a == kNone) {
        const int m = votes.mode(work[spots.b[j]].track);
        if (m != kNone && (last == kNone || (m - last) * order > 0) &&
            (col_next[j] == kNone || (col_next[j] - m) * order > 0)) {
          a = m;
          any = true;
        }
      }
      col_anchor[j] = a;
      if (a != kNone) last = a;
    }
    if (!any) return;
    bsp::interpolate(col_anchor, order, ly, col_interp);
    for (std::size_t j = 0; j < n; ++j)
      if (col_q2[j] == kNone && col_anchor[j] == kNone) col_q2[j] = col_interp[j];
  }

  // Eq. 4.23 for the oldest pending frame, then duplicates and triangulation. The frame's
  // SpotResult records are written in the pass that works out q* (final_ids()); the later steps
  // revisit only the regions with an ID (the duplicates' withdrawal, the triangulation batch and
  // T22 with the points).
  void finalize(PendingFrame& pf, std::vector<FrameResult>& out) {
    const std::size_t n = pf.n;
    out.emplace_back();
    FrameResult& fr = out.back();
    fr.frame_index = pf.frame_index;
    fr.tau = pf.tau;
    fr.complete = pf.complete;
    if (!spare_results.empty()) {
      fr.spots.swap(spare_results.back());
      spare_results.pop_back();
    }
    fr.spots.resize(n);
    SpotResult* const rs = fr.spots.data();
    // The identified regions (the triangulation batch), listed by final_ids(); the duplicate
    // check's second pass only in a frame where some ID was claimed twice.
    tri_spot.resize(n);
    std::size_t m = 0;
    if (final_ids(pf, rs, tri_spot.data(), m)) m = withdraw_duplicates(tri_spot.data(), m, pf, rs);
    tri_spot.resize(m);
    stats.identified += m;
    if (tri) {
      triangulate_all(pf, rs);
      add_points(rs);
    }
  }

  // The points of the triangulation batch into their records, with T22: an identified region
  // whose triangulation residual exceeds max_id_residual loses its ID (and its point): its
  // undistorted centroid lies off the epipolar line of the projector spot its ID names, which a
  // whole spot's centroid does not (residual < 0.5 px), so the ID names another spot (where a
  // column's rows do not share one epipolar line) or the region is a fragment whose centroid a
  // cut moved along X. Off (0): a limit no residual exceeds (NaN residuals come only with
  // ok = 0, which skips the test). Through local pointers and constants (the bool stores may
  // alias anything).
  void add_points(SpotResult* rs) {
    const double inf = std::numeric_limits<double>::infinity();
    const double id_limit = cfg.tracking.max_id_residual > 0 ? cfg.tracking.max_id_residual : inf;
    const double max_res = cfg.output.max_residual > 0 ? cfg.output.max_residual : inf;
    const std::uint8_t* const ok = tri_ok.data();
    const double* const res = tri_res.data();
    const double* const px = tri_x.data();
    const double* const py = tri_y.data();
    const double* const pz = tri_z.data();
    const int* const spot = tri_spot.data();
    const std::size_t m = tri_spot.size();
    std::size_t withdrawn = 0, points = 0;
    for (std::size_t e = 0; e < m; ++e) {
      if (!ok[e]) continue;
      SpotResult& r = rs[spot[e]];
      if (res[e] > id_limit) {
        r.eta = kNone;
        ++withdrawn;
        continue;
      }
      r.point = cv::Vec3d(px[e], py[e], pz[e]);
      if (!(res[e] > max_res)) {
        r.has_point = true;
        r.residual = res[e];
        ++points;
      }
    }
    stats.points += points;
    stats.identified -= withdrawn;
    stats.inconsistent_ids += withdrawn;
  }

  // The records of the pending frame's regions, with q* (Eq. 4.23), withdrawn when the region
  // contradicts it (T13, T14, T16, T17, T19, T20); kNone when the region is in no column or has
  // no ID; no point yet. (A recycled record holds an earlier frame's values: every field is
  // written.) The regions with an ID are listed in `identified` (m of them, in order), and the
  // pass notes whether some ID was claimed by more than one region: the return value (else the
  // duplicate check has nothing to withdraw).
  // The frame's thresholds are worked out once, per expected blink state, and the frame's
  // arrays read through local pointers (the bool stores may alias them).
  bool final_ids(const PendingFrame& pf, SpotResult* rs, int* identified, std::size_t& m) {
    const std::size_t n = pf.n;
    const WorkSpot* const st = pf.state.data();
    const double* const x_c = pf.x_c.data();
    const double* const y_c = pf.y_c.data();
    const TrackingParams& tp = cfg.tracking;
    const int tau_f = pf.tau;
    // T14 and T16 limits by expected state (0: small, 1: large); a check that is off, or whose
    // median is unknown, gets a limit no size passes (-inf for "<", +inf for ">").
    const double inf = std::numeric_limits<double>::infinity();
    double frag_lim[2], merged_lim[2];
    for (int e = 0; e < 2; ++e) {
      const double med = e ? pf.med_large : pf.med_small;
      frag_lim[e] = tp.min_size_ratio > 0 && med > 0 ? tp.min_size_ratio * med : -inf;
      merged_lim[e] = tp.max_size_ratio > 0 && med > 0 ? tp.max_size_ratio * med : inf;
    }
    const bool level2 = tp.check_blink_state >= 2;
    const bool check_cycle = tp.check_cycle && tp.check_blink_state >= 1;
    const std::int8_t* const state_row =
        tau_f == kNone ? nullptr : state_of.data() + static_cast<std::size_t>(tau_f * ly);
    std::uint64_t* const claimed = rows_claimed.data();
    std::fill(claimed, claimed + lx, 0);
    const std::int64_t kk = k;
    const VotePool::Reader vote_modes = votes.reader();
    const CycleStates* const cycles = cycle_row(pf.cycle_slot);  // T17
    const std::int64_t cycle_start = pf.cycle_start;
    std::uint64_t inconsistent = 0;
    // The list's end as one pointer: a count beside `identified` was one value more in a loop
    // that has no register to spare (GCC keeps either on the stack; one reload fewer per region).
    int* listed = identified;
    // `kUsual`: τ known and the T17 check on (every frame but those before the lock, with the
    // default configuration): the loop's instance with both as constants, which GCC would
    // otherwise test per region from the stack.
    auto q_star = [&](std::size_t i, int track, auto usual) {
      constexpr bool kUsual = decltype(usual)::value;
      const int eta = vote_modes.mode_at(track, kk);
      if (eta == kNone || (!kUsual && tau_f == kNone)) return eta;
      const double size = st[i].size;
      // T13: a region whose size contradicts the blink state of its ID in its frame (a
      // fragment cut by a depth edge, or a neighbouring row's spot continuing the track) loses
      // the ID.
      const int obs = st[i].obs;
      const int expected = state_row[eta];
      // T14: a fragment, smaller than spots in its expected state are; T16: two spots merged
      // into one region, larger than any one spot in that state.
      const bool fragment = size < frag_lim[expected];
      const bool merged = size > merged_lim[expected];
      // T19: a region that moved off its track's prediction and whose size is neither blink
      // state: a spot partly hidden by a passing depth edge, its centroid displaced.
      const bool partial = st[i].shifted && (obs == kNone || obs == kTooSmall);
      // T20: taller than one spot: parts of a cut spot on two surfaces, or two spots.
      const bool tall = st[i].tall;
      // Level 1: only a definite contradiction; level 2: also a size of neither state.
      const bool contradicts = obs >= 0 ? obs != expected : obs != kNoCheck && level2;
      // (Evaluated together, without a branch each: they are cheap and usually all false.)
      if ((contradicts | fragment | merged | partial | tall) ||
          ((kUsual || check_cycle) && cycle_contradicts(cycles, cycle_start, track, eta))) {
        ++inconsistent;
        return kNone;
      }
      return eta;
    };
    const auto all_regions = [&](auto usual) {
      for (std::size_t i = 0; i < n; ++i) {
        SpotResult& r = rs[i];
        const int track = st[i].track;
        const int column = st[i].column;
        r.region = static_cast<int>(i);
        r.x_c = x_c[i];
        r.y_c = y_c[i];
        r.size = st[i].size;
        r.xi = column;
        r.has_point = false;
        r.point = cv::Vec3d();
        r.residual = 0.0;
        // (A region in no column has no track.)
        if (track == kNone) {
          r.eta = kNone;
          continue;
        }
        const int eta = q_star(i, track, usual);
        r.eta = eta;
        if (eta == kNone) continue;
        *listed++ = static_cast<int>(i);
        claimed[static_cast<std::size_t>(column)] |= std::uint64_t{1} << eta;
      }
    };
    if (tau_f != kNone && check_cycle)
      all_regions(std::true_type{});
    else
      all_regions(std::false_type{});
    stats.inconsistent_ids += inconsistent;
    m = static_cast<std::size_t>(listed - identified);
    // Some ID was claimed twice where the columns' claimed rows are fewer than the regions
    // listed (counted once per frame; a flag set per region, GCC kept on the stack: a read and a
    // write per region, each waiting for the one before).
    std::size_t rows = 0;
    for (int c = 0; c < lx; ++c) rows += count_row_bits(claimed[c]);
    return rows < m;
  }

  // Two regions with one ID (a split spot, a ghost): keep the one whose own frame voted for
  // that ID (q'' = q*) if there is exactly one such, else withdraw the ID from all of them.
  // `identified` lists the m regions with an ID, in order; those that keep it stay listed, in
  // order; returns their count.
  std::size_t withdraw_duplicates(int* identified, std::size_t m_in, const PendingFrame& pf,
                                  SpotResult* rs) {
    // Local pointers and constants: the stores below would otherwise reload them for each
    // region.
    const WorkSpot* const st = pf.state.data();
    IdClaims* const claims = id_claims.data();
    const int nx = lx;
    // Each ID's claims: how many regions have it, how many of them voted for it, the last of
    // those.
    const std::uint64_t stamp = ++serial;
    for (std::size_t j = 0; j < m_in; ++j) {
      const std::size_t i = static_cast<std::size_t>(identified[j]);
      IdClaims& c = claims[static_cast<std::size_t>(rs[i].eta * nx + st[i].column)];
      if (c.stamp != stamp) {
        c.stamp = stamp;
        c.count = 0;
        c.voters = 0;
      }
      ++c.count;
      if (st[i].q2 == rs[i].eta) {
        ++c.voters;
        c.owner = static_cast<int>(i);
      }
    }
    std::size_t m = 0;
    std::uint64_t duplicates = 0;
    for (std::size_t j = 0; j < m_in; ++j) {
      const std::size_t i = static_cast<std::size_t>(identified[j]);
      const IdClaims& c = claims[static_cast<std::size_t>(rs[i].eta * nx + st[i].column)];
      if (c.count > 1 && !(c.voters == 1 && c.owner == static_cast<int>(i))) {
        ++duplicates;
        rs[i].eta = kNone;
        continue;
      }
      identified[m++] = static_cast<int>(i);
    }
    stats.duplicate_ids += duplicates;
    return m;
  }

  // T17: whether the track's blink states in the ID frames (τ = 1..Q-2) already seen of the
  // cycle of the pending frame contradict row `eta` in at least kCycleContradictions
  // frames and in more frames than they agree with it. Rows next to each other differ in at
  // least n - 2 of the n bits (docs/host.md P2), so a neighbour's spot on the track contradicts
  // most frames, while a right ID with a frame or two of a partly hidden spot does not.
  // `cycles`: cycle_states' row of the pending frame's slot (cycle_row(pf.cycle_slot)),
  // `cycle_start` its cycle's start (pf.cycle_start): located once per frame by
  // the caller, not through the pending frame per region.
  bool cycle_contradicts(const CycleStates* cycles, std::int64_t cycle_start, int track,
                         int eta) const {
    const CycleStates& c = cycles[static_cast<std::size_t>(track)];
    if (c.start != cycle_start) return false;
    // The frames that contradict row eta; fewer than two (the usual case: none) cannot be
    // enough, which a bit test tells without the two counts' table loads.
    static_assert(kCycleContradictions >= 2);
    const std::uint32_t contradicting = (c.large ^ row_bits[eta]) & c.known;
    if ((contradicting & (contradicting - 1)) == 0) return false;
    const int contradictions = count_bits(contradicting);
    const int agreements = count_bits(c.known) - contradictions;
    return contradictions >= kCycleContradictions && contradictions > agreements;
  }

  // Triangulation (Eq. 3.8-3.9) of the frame's identified regions (tri_spot) in one batch.
  void triangulate_all(const PendingFrame& pf, const SpotResult* rs) {
    const std::size_t m = tri_spot.size();
    for (auto* v : {&tri_cx, &tri_cy, &tri_px, &tri_py, &tri_x, &tri_y, &tri_z, &tri_res})
      v->resize(m);
    tri_ok.resize(m);
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t i = static_cast<std::size_t>(tri_spot[j]);
      tri_cx[j] = pf.ux[i];
      // pf.uy[i] as the region's record holds it: a line final_ids() has just read.
      tri_cy[j] = pf.state[i].uy;
      tri_px[j] = proj_x[static_cast<std::size_t>(pf.state[i].column)];
      tri_py[j] = proj_y[static_cast<std::size_t>(rs[i].eta)];
    }
    tri->triangulate(m, tri_cx.data(), tri_cy.data(), tri_px.data(), tri_py.data(), tri_x.data(),
                     tri_y.data(), tri_z.data(), tri_res.data(), tri_ok.data());
  }

  // One frame, its spots in in_x, in_y, in_size, in_rows; `total` = the sum of in_size in
  // order (Eq. 4.17), added up by the caller's conversion pass.
  void push_frame(std::uint32_t index, bool complete, double total, std::vector<FrameResult>& out) {
    const std::size_t n = in_size.size();
    std::int64_t gap = 1;
    if (started) {
      gap = static_cast<std::int64_t>(static_cast<std::uint32_t>(index - last_index));
      if (gap <= 0 || gap > kMaxFrameGap) {
        // The counter restarted: a new stream.
        flush(out);
        reset_stream();
        gap = 1;
      }
    }
    if (started && gap > 1) stats.dropped_frames += static_cast<std::uint64_t>(gap - 1);
    k += gap;
    update_tau(gap, total, complete);
    if (!(tau != kNone && gap == 1 && prev_tau != kNone && tau == (prev_tau + 1) % q_count))
      tau_since = tau == kNone ? kNoRun : k;
    prev_tau = tau;
    if (tau != kNone) {
      cycle_start = k - tau;
      const std::int64_t n = static_cast<std::int64_t>(cycle_slots);
      cycle_slot = static_cast<std::size_t>(((cycle_start / q_count) % n + n) % n);
    }
    started = true;
    last_index = index;
    last_total = total;
    last_complete = complete;
    ++stats.frames;
    stats.regions += n;

    if (tau == 0 || tau == q_count - 1) {
      double& med = tau == 0 ? med_small : med_large;
      med = median_size(n, med);
      if (tau == q_count - 1)  // T20: the cell rows a whole large spot spans
        med_rows_large = median_rows(n, med_rows_large);
    }
    // Undistort (one batch), assign columns and bucket the regions by column.
    in_ux.resize(n);
    in_uy.resize(n);
    if (tri) {
      tri->undistort_fast(n, in_x.data(), in_y.data(), in_ux.data(), in_uy.data());
    } else {
      std::copy(in_x.begin(), in_x.end(), in_ux.begin());
      std::copy(in_y.begin(), in_y.end(), in_uy.begin());
    }
    work.resize(n);
    const MatchFrame mf = match_frame();
    assign_columns(n, mf.merged_size);
    for (int col = 0; col < lx; ++col) {
      const std::size_t begin = static_cast<std::size_t>(col) * column_stride() + 1;
      int* const cs = by_column.data() + begin;
      int* const ce = by_column.data() + col_end[col];
      // Eq. 4.14: order along the column by Y, an insertion sort (stable) on the keys beside the
      // indices; the regions usually come in Y order already (col_unsorted: not).
      double* const key = by_column_y.data() + begin;
      const std::ptrdiff_t len = col_unsorted[col] ? ce - cs : 0;
      for (std::ptrdiff_t a = 1; a < len; ++a) {
        const double y = key[a];
        if (!(key[a - 1] > y)) continue;
        const int id = cs[a];
        std::ptrdiff_t b = a;
        for (; b > 0 && key[b - 1] > y; --b) {
          key[b] = key[b - 1];
          cs[b] = cs[b - 1];
        }
        key[b] = y;
        cs[b] = id;
      }
      check_column({cs, ce}, match_column(mf, col, cs, ce, key));
    }

    PendingFrame& pf = pending[(pending_head + pending_count) % pending.size()];
    ++pending_count;
    pf.k = k;
    pf.frame_index = index;
    pf.tau = tau;
    pf.complete = complete;
    // The frame's input arrays become the pending frame's (a swap, not a copy); the slot's old
    // arrays, with their capacity, are the next frame's input arrays.
    pf.x_c.swap(in_x);
    pf.y_c.swap(in_y);
    pf.size.swap(in_size);
    pf.ux.swap(in_ux);
    pf.uy.swap(in_uy);
    // The regions' records too (a region in no column kept WorkSpot's defaults: no track, no
    // q'', nothing to check); the slot's old records are the next frame's scratch.
    pf.state.swap(work);
    pf.resize(n);
    pf.med_small = med_small;
    pf.med_large = med_large;
    pf.cycle_start = cycle_start;
    pf.cycle_slot = cycle_slot;
    while (pending_count > 0 && pending[pending_head].k <= k - cfg.tracking.k_f) {
      finalize(pending[pending_head], out);
      pop_pending();
    }
  }

  void pop_pending() {
    if (++pending_head == pending.size()) pending_head = 0;
    --pending_count;
  }

  void flush(std::vector<FrameResult>& out) {
    while (pending_count > 0) {
      finalize(pending[pending_head], out);
      pop_pending();
    }
  }

  // The median of key(i) over the frame's regions with a size (in_size[i] > 0), as select_rank()
  // takes it: the value nth_element would put in the middle (select.hpp: no data-dependent
  // branch per comparison) into `median`; false (median untouched) when no region has a size.
  // `scratch` is reused frame to frame.
  template <typename K, typename Key>
  bool median_key(std::size_t n, std::vector<K>& scratch, Key key, K& median) const {
    scratch.resize(n);
    K* const kept = scratch.data();
    const double* const size = in_size.data();
    // Every key written, the cursor advanced only past the kept ones (no branch per region).
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      kept[count] = key(i);
      count += size[i] > 0 ? 1 : 0;
    }
    if (count == 0) return false;
    median = select_rank(kept, count, count / 2);
    return true;
  }
  // The median region size (T14), or `none` when no region has a size: from a record, the
  // sizes are m00 values, so their keys are those integers (a range of small integers, which
  // select_rank() resolves in one round); a spot list's sizes by their bits (positive doubles).
  double median_size(std::size_t n, double none) {
    const double* const size = in_size.data();
    if (integral_sizes) {
      std::uint32_t m = 0;
      const auto key = [size](std::size_t i) { return static_cast<std::uint32_t>(size[i]); };
      return median_key(n, key32_scratch, key, m) ? m : none;
    }
    std::uint64_t m = 0;
    const auto key = [size](std::size_t i) { return order_key(size[i]); };
    return median_key(n, key64_scratch, key, m) ? from_order_key(m) : none;
  }
  // The median cell rows (T20) of the regions with a size, or `none` when no region has one.
  int median_rows(std::size_t n, int none) {
    const int* const rows = in_rows.data();
    std::uint32_t m = 0;
    const auto key = [rows](std::size_t i) { return order_key(rows[i]); };
    return median_key(n, key32_scratch, key, m) ? from_order_key(m) : none;
  }

  void reset_stream() {
    started = false;
    tau = kNone;
    prev_tau = kNone;
    tau_since = kNoRun;
    missed_in_row = 0;
    last_total = 0;
    med_small = med_large = 0;
    med_rows_large = 0;
    for (auto& l : column_tracks) {
      for (std::size_t a = 0; a < l.size(); ++a) free_tracks.push_back(l.id(a));
      l.resize(0);
    }
  }
};

Reconstructor::Reconstructor(const HostConfig& config, const Calibration& calibration)
    : impl_(std::make_unique<Impl>()) {
  impl_->init(config, &calibration);
}
Reconstructor::Reconstructor(const HostConfig& config) : impl_(std::make_unique<Impl>()) {
  impl_->init(config, nullptr);
}
Reconstructor::~Reconstructor() = default;
Reconstructor::Reconstructor(Reconstructor&&) noexcept = default;
Reconstructor& Reconstructor::operator=(Reconstructor&&) noexcept = default;

void Reconstructor::push(const Record& record, std::vector<FrameResult>& out) {
  Impl& m = *impl_;
  const std::size_t n = record.regions.size();
  m.in_x.resize(n);
  m.in_y.resize(n);
  m.in_size.resize(n);
  m.in_rows.resize(n);
  const double total = spots_from_regions(record.regions.data(), n, m.in_x.data(), m.in_y.data(),
                                          m.in_size.data(), m.in_rows.data());
  m.integral_sizes = true;
  m.push_frame(record.frame_index, record.complete(), total, out);
}
void Reconstructor::push_spots(std::uint32_t frame_index, const std::vector<Spot>& spots,
                               bool complete, std::vector<FrameResult>& out) {
  Impl& m = *impl_;
  const std::size_t n = spots.size();
  m.in_x.resize(n);
  m.in_y.resize(n);
  m.in_size.resize(n);
  m.in_rows.resize(n);
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    m.in_x[i] = spots[i].x;
    m.in_y[i] = spots[i].y;
    m.in_size[i] = spots[i].size;
    m.in_rows[i] = spots[i].cell_rows;
    total += spots[i].size;
  }
  m.integral_sizes = false;
  m.push_frame(frame_index, complete, total, out);
}
void Reconstructor::flush(std::vector<FrameResult>& out) { impl_->flush(out); }
void Reconstructor::recycle(std::vector<FrameResult>& done) {
  auto& spare = impl_->spare_results;
  for (FrameResult& f : done)
    if (spare.size() < kMaxSpareResults && f.spots.capacity() > 0)
      spare.push_back(std::move(f.spots));
  done.clear();
}
double Reconstructor::column_x(int xi, double y) const { return impl_->column_x(xi, y); }
int Reconstructor::row_order() const { return impl_->order; }
int Reconstructor::latency_frames() const { return impl_->cfg.tracking.k_f; }
const ReconstructStats& Reconstructor::stats() const { return impl_->stats; }

}  // namespace blinkspot::host
