#include <catch2/catch.hpp>
#include <cstring>

#include "blinkspot/record.hpp"

using namespace blinkspot;

TEST_CASE("crc32 of the standard check string is the zlib value 0xCBF43926") {
  const char* s = "123456789";
  REQUIRE(crc32_bytes(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s)) == 0xCBF43926u);
}

TEST_CASE("crc32 by words equals crc32 by bytes of the little-endian words") {
  const std::vector<std::uint32_t> words = {0x4B505342u, 7u, 0x02000200u, 0x00013201u};
  std::vector<std::uint8_t> bytes;
  append_bytes(bytes, words);
  std::uint32_t c = kCrcInit;
  for (auto w : words) c = crc32_update_word(c, w);
  REQUIRE((c ^ kCrcXorout) == crc32_bytes(bytes.data(), bytes.size()));
}

TEST_CASE("a serialized record has 8 + 5 N words, the sync words in place and a valid CRC") {
  Record r;
  r.frame_index = 42;
  r.width = 512;
  r.height = 256;
  r.theta_b = 50;
  r.theta_l = 1;
  r.regions.push_back(Region{16, 100, 200, 1, 2, 3, 4});
  r.regions.push_back(Region{3, 7, 9, 5, 6, 5, 6});
  const auto w = serialize_words(r);
  REQUIRE(w.size() == 8 + 5 * 2);
  REQUIRE(w[0] == kSyncHeader);
  REQUIRE(w[1] == 42u);
  REQUIRE(w[2] == (512u | (256u << 16)));
  REQUIRE(w[3] == (1u | (50u << 8) | (1u << 16)));
  REQUIRE(w[4] == 16u);
  REQUIRE(w[7] == (1u | (2u << 16)));
  REQUIRE(w[8] == (3u | (4u << 16)));
  REQUIRE(w[14] == kSyncTrailer);
  REQUIRE(w[15] == 2u);
  REQUIRE(w[16] == 0u);
  std::vector<std::uint8_t> bytes;
  append_bytes(bytes, std::vector<std::uint32_t>(w.begin(), w.end() - 1));
  REQUIRE(w[17] == crc32_bytes(bytes.data(), bytes.size()));
}
