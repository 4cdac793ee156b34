// The built face model: what `sketch2face db build` writes to the model folder
// and every other command loads.
//   <model>/face_model.bin   bilinear model (modes + core C, 33,744 x 50 x 16)
//   <model>/face_factor.bin  C factored as B K (geom/face/bilinear_factor.h), what faces are made with
//   <model>/meshes.pack      the 15,000 database meshes (float32, checksummed)
//   <model>/template.obj     template topology (ICT neutral, triangulated)
//   <model>/interpolated.bin u, v of the 10,000 interpolated faces (C x2 u x3 v)
//   <model>/shape_model.bin  the 2D shape-code model (geom/sketch/shape_code.h)
//   <model>/linear_model.bin ICT's linear face space on the template, what infer's fit moves in
//                            (geom/face/linear_face_model.h)
//   <model>/jaw.txt          the jaw contour's template vertex ids (Multi-PIE landmarks 0-16,
//                            from the ICT data): the fit's second reading of a drawn outline
//   <model>/db.json          what was built, with which settings, and its figures
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "geom/face/bilinear_factor.h"
#include "geom/face/bilinear_factor_half.h"
#include "geom/face/bilinear_model.h"
#include "geom/face/linear_face_model.h"

namespace s2f::engine {

struct FaceModel {
  geom::BilinearModel bilinear;
  geom::BilinearFactor factor;  // B (K (v kron u)): K, and B for the handle rows and offline work
  geom::BilinearFactorHalf factor_half;  // B in half precision: the run time's faces (made at load)
  Eigen::MatrixXd V_template;  // #V by 3 neutral template (cm)
  Eigen::MatrixXi F;           // #F by 3 template triangles
  geom::LinearFaceModel linear;  // the fit to the drawing's face space
  geom::BilinearFactorHalf linear_half;  // its [mean, basis] in half precision: the fit's whole faces (made at load)
  std::vector<int> jaw;        // the jaw contour, 17 template vertex ids from ear to ear through the chin
};

// The committed mode matrices in the checkout: <source>/weights/face_modes.txt,
// and the fingerprint of the core they were made with: weights/face_core_check.txt.
std::string default_modes_path();
std::string default_core_check_path();
std::string default_handles_path();
std::string default_shape_modes_path();

bool face_model_load(const std::string& model_dir, FaceModel& model, std::string& error);

// <model>/jaw.txt: a comment line, "jaw 1 <template vertices> <count>", then
// the ids. Written atomically; read refuses a wrong header, a count other
// than 17, ids out of range or repeated, and anything after them.
constexpr int kJawContourPoints = 17;
bool write_jaw_contour(const std::string& path, const std::vector<int>& jaw, long n_vertices, std::string& error);
bool read_jaw_contour(const std::string& path, long n_vertices, std::vector<int>& jaw, std::string& error);

// #V by 3 positions of xyz-interleaved coordinates (a bilinear_eval result or a
// database mesh).
Eigen::MatrixXd vertices_from_coords(const float* xyz, long n_vertices);
// The face of codes u (r_id) and v (r_ex): #V by 3 template-order vertices,
// from the factored core's half-precision basis on `threads` threads (the
// same face for any count and any SIMD level).
Eigen::MatrixXd face_model_vertices(const FaceModel& m, const Eigen::VectorXf& u, const Eigen::VectorXf& v,
                                    int threads = 1);

}  // namespace s2f::engine
