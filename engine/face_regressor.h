// A face network at run time: sketch image and/or shape code -> u, v
// (paper 4.3), through nn::net_build / net_forward.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>

#include "base/thread_pool.h"
#include "geom/mesh/image.h"
#include "nn/net.h"

namespace s2f::engine {

struct FaceRegressor {
  nn::Net net;
  std::string path, variant;  // face.variant of the file
  bool wrinkles = true;       // trained on sketches with wrinkle lines
  int64_t data_seed = 1;
  std::unique_ptr<ThreadPool> pool;  // null: one thread
  bool image() const { return net.config.input_size > 0; }
  bool shape() const { return net.config.shape_dim > 0; }
};
// Loads a face network written by face_train; refuses other networks and
// files without the face metadata.
bool face_regressor_load(const std::string& path, int threads, FaceRegressor& r, std::string& error);
// u (r_id) and v (r_ex) of one sketch: `image` 256 x 256 floats (1 = line)
// when the network reads one, `code` kShapeCodeSize floats when it reads the
// shape code (each may be null when the network does not use it).
bool face_regress(FaceRegressor& r, const float* image, const float* code, Eigen::VectorXf& u, Eigen::VectorXf& v,
                  std::string& error);

// Network input of a sketch image (1 where a pixel is darker than 128).
void sketch_image_input(const geom::Image& sketch, float* out);

}  // namespace s2f::engine
