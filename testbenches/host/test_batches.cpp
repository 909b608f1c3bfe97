// The tracker's per-frame batch kernels against their one-at-a-time definitions, bit for bit:
// the record conversion (spots_from_regions() against spot_from_region(), SSE2 and AVX-512) and the
// column assignment of Eq. 4.13 (column_model.hpp: the batch against ColumnModel::assign(),
// including ties, edge columns, points off every column and non-finite centroids), and the rank
// selection of the frames' median sizes (select.hpp, against std::nth_element).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "blinkspot/host/column_model.hpp"
#include "blinkspot/host/reconstruct.hpp"
#include "blinkspot/host/select.hpp"

using namespace blinkspot::host;
using bsp::kUnknown;

namespace {

struct Columns {
  std::vector<double> x, slope;
  ColumnModel model(double y_ref, double pitch, double theta_d) const {
    const int lx = static_cast<int>(x.size());
    return {x.data(), slope.data(), y_ref, 1.0 / pitch, theta_d, lx, lx + 0.5};
  }
};

// Every batch path this CPU runs, and the scalar loop, against assign(), point by point.
void require_batch_matches(const ColumnModel& m, const std::vector<double>& ux,
                           const std::vector<double>& uy) {
  const std::size_t n = ux.size();
  std::vector<int> scalar(n, -7);
  assign_columns_scalar(m, n, ux.data(), uy.data(), scalar.data());
  for (std::size_t i = 0; i < n; ++i) {
    INFO("point " << i << " of " << n << " at (" << ux[i] << ", " << uy[i] << "), lx " << m.lx);
    REQUIRE(scalar[i] == m.assign(ux[i], uy[i]));
  }
  for (ColumnPath path : {ColumnPath::kScalar, ColumnPath::kAvx2, ColumnPath::kAvx512}) {
    if (path > assign_columns_path()) continue;
    std::vector<int> fast(n, -7);
    assign_columns_on(path, m, n, ux.data(), uy.data(), fast.data());
    INFO("path " << static_cast<int>(path) << ", lx " << m.lx << ", " << n << " points");
    REQUIRE(fast == scalar);
  }
  std::vector<int> dispatched(n, -7);
  assign_columns(m, n, ux.data(), uy.data(), dispatched.data());
  REQUIRE(dispatched == scalar);
}

}  // namespace

TEST_CASE(
    "column batch: the nearest column within theta_D on a hand-made model, ties to the "
    "right-hand column") {
  const Columns c{{100, 110, 120, 130}, {0, 0, 0, 0}};
  const ColumnModel m = c.model(0, 10, 4);
  // Midway between two columns both are 5 away, beyond theta_D = 4: none; with theta_D 6 the
  // later column wins the tie (the scalar loop's `<=`).
  const std::vector<double> ux = {100, 103.9, 104.1, 115, 126, 130, 134, 134.1, 95.9, 96.5, 0, 1e9};
  const std::vector<double> uy(ux.size(), 0.0);
  std::vector<int> col(ux.size());
  assign_columns(m, ux.size(), ux.data(), uy.data(), col.data());
  const std::vector<int> want = {0, 0,        kUnknown, kUnknown, 3,        3,
                                 3, kUnknown, kUnknown, 0,        kUnknown, kUnknown};
  REQUIRE(col == want);
  const ColumnModel wide = c.model(0, 10, 6);
  int tie = -7;
  const double mid = 115, y0 = 0;
  assign_columns(wide, 1, &mid, &y0, &tie);
  REQUIRE(tie == 2);
  require_batch_matches(wide, ux, uy);
}

TEST_CASE(
    "column batch: the AVX-512, AVX2 and scalar paths agree point for point on random models "
    "of 1 to 64 columns (one to four 16-column permute blocks), sizes that are no multiple of "
    "four or eight, edges, ties and non-finite points") {
  INFO("widest path on this CPU: " << static_cast<int>(assign_columns_path()));
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int lx : {1, 2, 3, 4, 5, 8, 9, 16, 17, 31, 32, 33, 48, 49, 64}) {
    for (int trial = 0; trial < 20; ++trial) {
      const double pitch = 5 + 30 * unit(rng);
      const double y_ref = 500 * unit(rng);
      Columns c;
      double x = 50 * unit(rng);
      for (int xi = 0; xi < lx; ++xi) {
        c.x.push_back(x);
        c.slope.push_back((unit(rng) - 0.5) * 0.2);
        x += pitch * (0.8 + 0.4 * unit(rng));
      }
      const double theta_d = trial % 5 == 0 ? 1e6 : pitch * (0.2 + 0.6 * unit(rng));
      const ColumnModel m = c.model(y_ref, pitch, theta_d);
      for (std::size_t n : {0u, 1u, 3u, 4u, 5u, 7u, 8u, 9u, 13u, 15u, 16u, 17u, 1001u}) {
        std::vector<double> ux(n), uy(n);
        for (std::size_t i = 0; i < n; ++i) {
          const double y = 1000 * unit(rng);
          uy[i] = y;
          switch (i % 7) {
            case 0:  // anywhere from three pitches left of the first column to right of the last
              ux[i] = c.x[0] - 3 * pitch + (lx + 6) * pitch * unit(rng);
              break;
            case 1: {  // exactly on a column
              const int xi = static_cast<int>(unit(rng) * lx) % lx;
              ux[i] = m.column_x(xi, y);
              break;
            }
            case 2: {  // exactly midway between two columns (a tie where they are parallel)
              const int xi = static_cast<int>(unit(rng) * lx) % lx;
              const int next = std::min(xi + 1, lx - 1);
              ux[i] = 0.5 * (m.column_x(xi, y) + m.column_x(next, y));
              break;
            }
            case 3:  // around the range limits of the guess
              ux[i] = m.column_x(0, y) + pitch * (unit(rng) < 0.5 ? -1.5 : lx + 0.5) +
                      (unit(rng) - 0.5) * 1e-9 * pitch;
              break;
            case 4:
              ux[i] = (i / 7) % 3 == 0 ? nan : (i / 7) % 3 == 1 ? inf : -inf;
              break;
            case 5:
              uy[i] = (i / 7) % 2 == 0 ? nan : inf;
              ux[i] = c.x[0];
              break;
            default:  // far off
              ux[i] = (unit(rng) - 0.5) * 1e12;
              break;
          }
        }
        require_batch_matches(m, ux, uy);
      }
    }
  }
}

TEST_CASE(
    "record conversion: spots_from_regions gives spot_from_region's spot for every region, "
    "bit for bit, and the exact total size, on each path (scalar, SSE2, AVX-512) the CPU runs") {
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::uint32_t> any;
  std::uniform_int_distribution<int> cell(0, 511);
  for (std::size_t n : {0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 9u, 15u, 16u, 17u, 253u, 4097u}) {
    std::vector<blinkspot::Region> regions(n);
    for (std::size_t i = 0; i < n; ++i) {
      blinkspot::Region& r = regions[i];
      // Small and full-range moments, an empty region, the largest m00, an empty cell box.
      const int kind = static_cast<int>(i % 5);
      r.m00 = kind == 0 ? 0u : kind == 1 ? 0xFFFFFFFFu : kind == 2 ? 1u + any(rng) % 300 : any(rng);
      r.m10 = kind == 2 ? r.m00 * (any(rng) % 2048) : any(rng);
      r.m01 = any(rng);
      r.cell_x0 = static_cast<std::uint16_t>(cell(rng));
      r.cell_x1 = static_cast<std::uint16_t>(cell(rng));
      r.cell_y0 = static_cast<std::uint16_t>(kind == 3 ? 65535 : cell(rng));
      r.cell_y1 = static_cast<std::uint16_t>(kind == 4 ? 65535 : cell(rng));
    }
    double want_total = 0;
    for (const blinkspot::Region& r : regions) want_total += spot_from_region(r).size;
    for (int p = 0; p <= static_cast<int>(spots_from_regions_path()) + 1; ++p) {
      // Each path this CPU runs, then the dispatching call.
      const bool dispatched = p > static_cast<int>(spots_from_regions_path());
      INFO("path " << p << (dispatched ? " (dispatched)" : "") << ", " << n << " regions");
      std::vector<double> x(n, -1), y(n, -1), size(n, -1);
      std::vector<int> rows(n, -1);
      const double total =
          dispatched
              ? spots_from_regions(regions.data(), n, x.data(), y.data(), size.data(), rows.data())
              : spots_from_regions_on(static_cast<SpotPath>(p), regions.data(), n, x.data(),
                                      y.data(), size.data(), rows.data());
      for (std::size_t i = 0; i < n; ++i) {
        INFO("region " << i << " of " << n);
        const Spot s = spot_from_region(regions[i]);
        REQUIRE(std::memcmp(&x[i], &s.x, sizeof(double)) == 0);
        REQUIRE(std::memcmp(&y[i], &s.y, sizeof(double)) == 0);
        REQUIRE(size[i] == s.size);
        REQUIRE(rows[i] == s.cell_rows);
      }
      REQUIRE(total == want_total);
    }
  }
}

namespace {

// select_rank() against nth_element at every rank of `values` (as order keys).
template <class T>
void require_ranks_match(const std::vector<T>& values) {
  using K = decltype(order_key(T{}));
  std::vector<K> keys(values.size()), scratch;
  for (std::size_t i = 0; i < values.size(); ++i) keys[i] = order_key(values[i]);
  for (std::size_t rank = 0; rank < values.size(); ++rank) {
    std::vector<T> sorted = values;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(rank),
                     sorted.end());
    scratch = keys;
    const T got = from_order_key(select_rank(scratch.data(), scratch.size(), rank));
    INFO("rank " << rank << " of " << values.size());
    REQUIRE(std::memcmp(&got, &sorted[rank], sizeof(T)) == 0);
  }
}

}  // namespace

TEST_CASE(
    "rank selection: select_rank gives nth_element's value at every rank, for positive doubles "
    "(integral sizes, clustered, spread over many binades, with outliers, ties, +inf) and ints "
    "of either sign") {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> small(1, 60), jitter(-3, 3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t n : {1u, 2u, 3u, 4u, 5u, 8u, 31u, 253u, 600u}) {
    std::vector<double> clustered(n), spread(n), outliers(n), tied(n, 49.0), real(n);
    std::vector<int> rows(n), wide(n);
    for (std::size_t i = 0; i < n; ++i) {
      // A frame of large spots (49 +- 3 pixels), one of every size, one with merged regions.
      clustered[i] = 49 + jitter(rng);
      spread[i] = std::ldexp(1.0 + unit(rng), small(rng) - 30);
      outliers[i] = i % 17 == 0 ? 4.0e9 : i % 23 == 0 ? (i % 2 ? inf : 1.0) : 20 + small(rng);
      real[i] = 1e-300 + unit(rng) * 1e6;
      rows[i] = small(rng) % 5;
      wide[i] = static_cast<int>(rng()) / (i % 3 == 0 ? 1 : 65536);
    }
    for (const auto* v : {&clustered, &spread, &outliers, &tied, &real}) require_ranks_match(*v);
    require_ranks_match(rows);
    require_ranks_match(wide);
  }
  require_ranks_match(std::vector<int>{std::numeric_limits<int>::min(), -1, 0, 1,
                                       std::numeric_limits<int>::max(), 0, -1});
  require_ranks_match(std::vector<double>{std::numeric_limits<double>::denorm_min(),
                                          std::numeric_limits<double>::max(), inf, 1.0, 1.0});
}
