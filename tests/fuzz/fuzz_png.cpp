// libFuzzer target: the PNG path of `infer` and `gesture` (geom::read_png,
// alpha compositing, engine::sketch_check_plausible, the network input).
#include <string>
#include <vector>

#include "engine/face_infer.h"
#include "engine/face_regressor.h"
#include "geom/mesh/image.h"
#include "fuzz_util.h"

using namespace s2f;

namespace {

// Mutations nearly always break a chunk's CRC, which read_png refuses first:
// restamp every whole chunk's CRC (as libpng's fuzzers skip the check) so
// the inputs reach the chunk walk's other tests and the decoder.
std::vector<uint8_t> with_crcs(const uint8_t* data, size_t size) {
  std::vector<uint8_t> b(data, data + size);
  for (size_t at = 8; size >= 8 && at + 12 <= b.size();) {
    const uint64_t n = (uint64_t(b[at]) << 24) | (uint64_t(b[at + 1]) << 16) | (uint64_t(b[at + 2]) << 8) | b[at + 3];
    if (at + 12 + n > b.size()) break;
    const uint32_t c = geom::png_crc(b.data() + at + 4, 4 + size_t(n));
    for (int k = 0; k < 4; ++k) b[at + 8 + n + size_t(k)] = uint8_t(c >> (24 - 8 * k));
    at += 12 + size_t(n);
  }
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = fuzz::scratch_path(".png");
  // Half the inputs as they are (the CRC test itself), half restamped.
  const std::vector<uint8_t> fixed = with_crcs(data, size);
  const bool restamp = size > 0 && (data[size - 1] & 1);
  fuzz::write_scratch(path, restamp ? fixed.data() : data, size);
  for (int channels : {1, 3}) {
    engine::Image img;
    std::string error;
    const bool ok = engine::read_image(path, channels, img, error);
    fuzz::check_refusal(ok, error);
    if (!ok) continue;
    if (img.pixels.size() != size_t(img.width) * img.height * channels) std::abort();
    if (channels != 1) continue;
    std::string note;
    const bool plausible = engine::sketch_check_plausible(img, note, error);
    fuzz::check_refusal(plausible, error);
    if (plausible) {
      std::vector<float> x(img.pixels.size());
      engine::sketch_image_input(img, x.data());
    }
  }
  return 0;
}
