// spots_continue_in_place() (column_match.hpp), the tracker's shortcut past its matching walk,
// against the walk itself: whenever the shortcut holds, the walk (written out below as the
// tracker runs it: nearest candidate first, a nearer spot taking a claim over, then the losers
// trying the free candidates next to their nearest) gives spot i candidate i for every spot.
// On random columns that mostly continue in place, with ties, distances at the gate, crossed
// predictions, missing and extra spots, and NaN positions.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "blinkspot/host/column_match.hpp"

using namespace blinkspot::host;

namespace {

constexpr int kNone = -1;
const double kInf = std::numeric_limits<double>::infinity();

// The walk of Reconstructor's matching for one column whose spots are all eligible: the
// candidate index each spot ends with (kNone: a new track). `theta_g`: the losers' search gate.
std::vector<int> walk(const std::vector<double>& ys, const std::vector<double>& cy,
                      const std::vector<double>& gate, double theta_g) {
  const std::size_t ns = ys.size(), nt = cy.size();
  std::vector<int> track(ns, kNone), near(ns, kNone), claim(nt, kNone);
  std::vector<double> claim_d(nt, 0.0);
  bool losers = false;
  std::size_t j = 0;
  for (std::size_t si = 0; si < ns && nt > 0; ++si) {
    const double y = ys[si];
    double dj = std::fabs(cy[j] - y);
    bool walked = false;
    for (; j + 1 < nt; ++j) {
      const double next = std::fabs(cy[j + 1] - y);
      if (!(next <= dj)) break;
      dj = next;
      walked = true;
    }
    std::size_t best = j;
    double bd = dj;
    if (!walked && j > 0) {
      const double d = std::fabs(cy[j - 1] - y);
      if (d < bd) {
        bd = d;
        best = j - 1;
      }
    }
    if (bd >= gate[best]) {
      near[si] = static_cast<int>(best);
      losers = true;
      continue;
    }
    if (claim[best] == kNone || bd < claim_d[best]) {
      if (claim[best] != kNone) {
        track[static_cast<std::size_t>(claim[best])] = kNone;
        near[static_cast<std::size_t>(claim[best])] = static_cast<int>(best);
        losers = true;
      }
      claim[best] = static_cast<int>(si);
      claim_d[best] = bd;
      track[si] = static_cast<int>(best);
    } else {
      near[si] = static_cast<int>(best);
      losers = true;
    }
  }
  for (std::size_t si = 0; si < ns && losers; ++si) {
    if (track[si] != kNone || near[si] == kNone) continue;
    const std::size_t lo = near[si] > 0 ? static_cast<std::size_t>(near[si] - 1) : 0;
    const std::size_t hi = std::min(nt, static_cast<std::size_t>(near[si] + 2));
    double bd = theta_g;
    for (std::size_t c = lo; c < hi; ++c) {
      const double d = std::fabs(cy[c] - ys[si]);
      if (claim[c] == kNone && d < bd && d < gate[c]) {
        bd = d;
        track[si] = static_cast<int>(c);
      }
    }
    if (track[si] != kNone) claim[static_cast<std::size_t>(track[si])] = static_cast<int>(si);
  }
  return track;
}

// The shortcut on the column, with the sentinels it expects around the candidates.
bool shortcut(const std::vector<double>& ys, const std::vector<double>& cy,
              const std::vector<double>& gate) {
  std::vector<double> padded;
  padded.push_back(-kInf);
  padded.insert(padded.end(), cy.begin(), cy.end());
  padded.push_back(kInf);
  return spots_continue_in_place(ys.data(), ys.size(), padded.data() + 1, gate.data(), cy.size());
}

bool in_place(const std::vector<int>& track) {
  for (std::size_t i = 0; i < track.size(); ++i)
    if (track[i] != static_cast<int>(i)) return false;
  return !track.empty();
}

}  // namespace

TEST_CASE(
    "spots_continue_in_place: whenever it holds, the matching walk gives every spot the "
    "candidate at its own place (random columns with ties, gates, crossings, NaN)",
    "[host][tracking]") {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double theta_g = 15.0;
  int held = 0, walked_in_place = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const int nt = 1 + static_cast<int>(unit(rng) * 18);
    const double pitch = 4.0 + unit(rng) * 30.0;
    std::vector<double> cy(static_cast<std::size_t>(nt)), gate(cy.size());
    double y = unit(rng) * 100.0;
    for (int c = 0; c < nt; ++c) {
      // Ties between neighbours now and then (equal predictions, or half-way spots below).
      y += unit(rng) < 0.05 ? 0.0 : pitch * (0.5 + unit(rng));
      cy[static_cast<std::size_t>(c)] = y;
      gate[static_cast<std::size_t>(c)] = unit(rng) < 0.5 ? theta_g : 6.0 + unit(rng) * 4.0;
    }
    // Crossed predictions: the candidates are sorted by prediction, so a swap of two only
    // reorders their gates.
    if (unit(rng) < 0.05 && nt > 1) {
      const std::size_t a = static_cast<std::size_t>(unit(rng) * (nt - 1));
      std::swap(gate[a], gate[a + 1]);
    }
    // Spots: one per candidate (sometimes one fewer or more), moved by up to about a gate.
    int ns = nt;
    const double r = unit(rng);
    if (r < 0.1) ns = nt - 1;
    if (r > 0.95) ns = nt + 1;
    std::vector<double> ys;
    for (int i = 0; i < ns; ++i) {
      const double base = cy[static_cast<std::size_t>(std::min(i, nt - 1))];
      const double kind = unit(rng);
      double v = base + (unit(rng) - 0.5) * (kind < 0.8 ? 4.0 : 2.2 * pitch);
      if (kind > 0.98 && i + 1 < nt)  // exactly half-way to the next candidate
        v = 0.5 * (cy[static_cast<std::size_t>(i)] + cy[static_cast<std::size_t>(i + 1)]);
      if (kind > 0.995) v = std::numeric_limits<double>::quiet_NaN();
      ys.push_back(v);
    }
    // The spots in Y order, as the tracker sorts them (NaN last).
    std::sort(ys.begin(), ys.end(),
              [](double a, double b) { return std::isnan(b) ? !std::isnan(a) : a < b; });
    const bool fast = shortcut(ys, cy, gate);
    const std::vector<int> track = walk(ys, cy, gate, theta_g);
    if (in_place(track)) ++walked_in_place;
    if (!fast) continue;
    ++held;
    INFO("trial " << trial << ": " << ns << " spots, " << nt << " candidates");
    REQUIRE(in_place(track));
  }
  // The cases are not vacuous: the shortcut holds in most of the columns that the walk keeps
  // in place (not in all: a spot that loses its nearest candidate to a nearer spot and then
  // takes the next one free, in the losers' pass, ends in place too).
  CHECK(held > 50000);
  CHECK(held > walked_in_place * 6 / 10);
}

TEST_CASE("spots_continue_in_place: empty columns, more spots than candidates and NaN fail",
          "[host][tracking]") {
  const std::vector<double> cy{10.0, 40.0}, gate{15.0, 15.0};
  CHECK(shortcut({11.0, 39.0}, cy, gate));
  CHECK_FALSE(shortcut({}, cy, gate));
  CHECK_FALSE(shortcut({11.0, 39.0, 70.0}, cy, gate));
  CHECK_FALSE(shortcut({11.0, std::numeric_limits<double>::quiet_NaN()}, cy, gate));
  // Beyond the gate; nearer to the other candidate; a tie with the next (the walk steps on).
  CHECK_FALSE(shortcut({26.0, 39.0}, cy, gate));
  CHECK_FALSE(shortcut({30.0, 39.0}, cy, gate));
  CHECK_FALSE(shortcut({25.0}, cy, gate));
  CHECK(shortcut({24.9}, cy, gate));
}
