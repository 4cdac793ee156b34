// libFuzzer target: the PNG path of `infer` and `gesture` (geom::read_png,
// alpha compositing, engine::sketch_check_plausible, the network input).
#include <string>

#include "engine/face_infer.h"
#include "engine/face_regressor.h"
#include "fuzz_util.h"

using namespace s2f;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = fuzz::scratch_path(".png");
  fuzz::write_scratch(path, data, size);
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
