// make_fixture DIR [FRAMES]: writes a synthetic measurement for the CLI tests and the
// benchmark: DIR/calib.yaml, DIR/config.yaml and DIR/records.bin (frames of the moving-plane
// scene of synthetic.hpp as pipeline records), plus DIR/bad_records.bin (the same stream with
// garbage, a truncated record and a flipped bit), DIR/restart_records.bin (the first half of the
// frames twice: frame_index goes back), DIR/calib_other_size.yaml (the calibration with a
// camera_image_size 8 px wider than the records') and DIR/garbage.bin.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "synthetic.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_fixture DIR [FRAMES]\n");
    return 2;
  }
  const std::string dir = argv[1];
  const int frames = argc > 2 ? std::atoi(argv[2]) : 240;
  using namespace synth;
  const Rig rig = make_rig();
  write_calibration(dir + "/calib.yaml", rig.calib);
  Calibration other = rig.calib;
  other.camera_size.width += 8;
  write_calibration(dir + "/calib_other_size.yaml", other);
  HostConfig cfg = config_for(rig);
  cfg.tracking.k_f = 6;
  cfg.tracking.k_p = 6;
  save_config(dir + "/config.yaml", cfg);
  Motion m;
  m.amplitude = 10;
  m.period = 100;
  Faults f;
  f.missing = 0.01;
  f.xy_jitter = 0.2;
  f.size_jitter = 3;
  Generator gen(rig, m, f, 7);
  std::vector<std::uint8_t> bytes, bad;
  std::size_t half = 0;
  for (int k = 0; k < frames; ++k) {
    const auto words = serialize_words(Generator::to_record(gen.frame(k)));
    append_bytes(bytes, words);
    if (k + 1 == frames / 2) half = bytes.size();
    std::vector<std::uint8_t> one;
    append_bytes(one, words);
    if (k == 50) bad.insert(bad.end(), 37, 0xAB);  // garbage
    if (k == 80) one.resize(one.size() / 2);       // truncated
    if (k == 120) one[40] ^= 0x10;                 // flipped bit
    bad.insert(bad.end(), one.begin(), one.end());
  }
  std::ofstream(dir + "/records.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  std::ofstream(dir + "/bad_records.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(bad.data()), static_cast<std::streamsize>(bad.size()));
  std::ofstream restart(dir + "/restart_records.bin", std::ios::binary);
  for (int twice = 0; twice < 2; ++twice)
    restart.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(half));
  std::ofstream(dir + "/garbage.bin", std::ios::binary) << "this is not a records file\n";
  return 0;
}
