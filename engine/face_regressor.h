// A face network at run time: sketch image and/or shape code -> u, v
// (paper 4.3), through nn::net_build / net_forward.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>

#include <vector>

#include "base/thread_pool.h"
#include "geom/sketch/shape_code.h"
#include "geom/mesh/image.h"
#include "nn/net.h"

namespace s2f::engine {

struct FaceRegressor {
  nn::Net net;
  std::string path, variant;  // face.variant of the file
  bool wrinkles = true;       // trained on sketches with wrinkle lines
  int64_t data_seed = 1;
  std::unique_ptr<ThreadPool> pool;  // null: one thread
  // What the shape input is (face.shape_input): the 66-number shape code of
  // the labelled curves (shape_code_fit), or their samples themselves
  // (shape_samples, 2 * shape_sample_total numbers), which keep what the
  // code's bilinear fit loses on faces outside the database; a missing
  // curve's samples are NaN and read as the network's shape.fill (nn/net.h:
  // the training mean).
  bool shape_samples = false;
  // Trained on shape inputs made by snapping PixelCNN's curves onto the ink
  // (face.shape_labels "snapped", train --snapped-from: what infer gives it)
  // rather than from the renderer's exact labels ("exact", or no key).
  bool snapped_labels = false;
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

// The shape input `r` reads for labelled `lines` (curves carrying their
// handle): the shape code, or the samples with NaN where a curve is missing.
// `rms_px` (may be null) gets the code fit's RMS, 0 for samples.
bool face_shape_input(const FaceRegressor& r, const geom::ShapeModel& shape, const geom::SketchLines& lines,
                      std::vector<float>& out, double* rms_px, std::string& error);

// Network input of a sketch image (1 where a pixel is darker than 128).
void sketch_image_input(const geom::Image& sketch, float* out);

}  // namespace s2f::engine
