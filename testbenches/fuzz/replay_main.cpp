// A main() for the fuzz target without libFuzzer (any compiler): replays the seed corpus this
// file generates, then a fixed number of deterministic mutations of it, so that CTest runs the
// same harness as `scripts/fuzz.sh` on every build. With --write-corpus DIR it only writes the
// seeds (scripts/fuzz.sh starts libFuzzer from them).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "blinkspot/record.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::vector<std::uint8_t>> seeds() {
  using namespace blinkspot;
  std::vector<std::vector<std::uint8_t>> out;
  std::vector<std::uint8_t> stream;
  for (int f = 0; f < 6; ++f) {
    Record r;
    r.frame_index = static_cast<std::uint32_t>(f);
    r.width = 512;
    r.height = 512;
    r.theta_b = 50;
    r.theta_l = 1;
    for (int i = 0; i < 2 + f; ++i) {
      const std::uint32_t m00 = 28 + 60 * ((f + i) % 2);
      const std::uint32_t x = 76 + 24 * i, y = 60 + 26 * (i % 3);
      r.regions.push_back(Region{m00, m00 * x, m00 * y, static_cast<std::uint16_t>(x / 4 - 1),
                                 static_cast<std::uint16_t>(y / 4 - 1),
                                 static_cast<std::uint16_t>(x / 4 + 1),
                                 static_cast<std::uint16_t>(y / 4 + 1)});
    }
    if (f == 3) r.flags = 1u << kFlagRegionsDropped;
    std::vector<std::uint8_t> one{7};  // chunk-size byte
    append_bytes(one, serialize_words(r));
    out.push_back(one);
    append_bytes(stream, serialize_words(r));
  }
  std::vector<std::uint8_t> all{13};
  all.insert(all.end(), stream.begin(), stream.end());
  out.push_back(all);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const auto corpus = seeds();
  if (argc == 3 && std::strcmp(argv[1], "--write-corpus") == 0) {
    for (std::size_t i = 0; i < corpus.size(); ++i) {
      const std::string path = std::string(argv[2]) + "/seed_" + std::to_string(i);
      std::FILE* f = std::fopen(path.c_str(), "wb");
      if (!f) return 1;
      std::fwrite(corpus[i].data(), 1, corpus[i].size(), f);
      std::fclose(f);
    }
    return 0;
  }
  const long runs = argc > 1 ? std::atol(argv[1]) : 20000;
  for (const auto& s : corpus) LLVMFuzzerTestOneInput(s.data(), s.size());
  std::mt19937 rng(12345);
  for (long r = 0; r < runs; ++r) {
    std::vector<std::uint8_t> d = corpus[rng() % corpus.size()];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !d.empty(); ++e) {
      const std::size_t at = rng() % d.size();
      switch (rng() % 5) {
        case 0:
          d[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
          break;  // bit flip
        case 1:
          d.resize(at + 1);
          break;  // truncate
        case 2:
          d.erase(d.begin() + static_cast<long>(at));
          break;  // drop a byte
        case 3:
          d.insert(d.begin() + static_cast<long>(at), static_cast<std::uint8_t>(rng()));
          break;
        default: {  // duplicate a slice (glued, repeated data)
          const std::size_t len = std::min<std::size_t>(d.size() - at, 1 + rng() % 64);
          std::vector<std::uint8_t> slice(d.begin() + static_cast<long>(at),
                                          d.begin() + static_cast<long>(at + len));
          d.insert(d.begin() + static_cast<long>(rng() % d.size()), slice.begin(), slice.end());
        }
      }
    }
    LLVMFuzzerTestOneInput(d.data(), d.size());
  }
  std::printf("fuzz replay: %zu seeds and %ld mutations, all invariants held\n", corpus.size(),
              runs);
  return 0;
}
