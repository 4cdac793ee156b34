// The ICT model's own linear face space on the template, for fitting a face
// to a drawing: V = mean + basis w, w = (identity weights, expression
// weights). ICT's identity weights are N(0, 1) by construction; its
// blendshape weights lie in [0, 1] and are mostly 0. The bilinear model is what the networks regress; this is what
// the fit to the drawing moves in (engine/face_fit.h), because its identity
// space is ICT's whole one and not the database's 50 modes.
//   <model>/linear_model.bin: header, mean, basis, checksum (built by `db build`).
#pragma once
#include <Eigen/Core>
#include <string>

#include "geom/face/bilinear_factor_half.h"
#include "geom/face/ict_model.h"

namespace s2f::geom {

struct LinearFaceModel {
  Eigen::VectorXf mean;      // 3 #T, xyz interleaved (cm)
  Eigen::MatrixXf basis;     // 3 #T by k: identity modes, then expression blendshapes
  int n_identity = 0;        // the first n_identity columns
  long n() const { return long(mean.size()); }
  int k() const { return int(basis.cols()); }
};

// The template rows (kTemplateVertices) of `ict`'s identity modes and blendshapes.
LinearFaceModel linear_face_from_ict(const IctModel& ict);

// #T by 3 vertices of weights w.
Eigen::MatrixXd linear_face_vertices(const LinearFaceModel& m, const Eigen::VectorXd& w);

// [mean, basis] in half precision (the mean first, so it is among the
// columns kept to 22 bits): a whole face streams half the bytes, through the
// bilinear factor's SIMD kernels. linear_face_half_vertices(h, w) is
// linear_face_vertices(m, w) to a few thousandths of a millimetre.
BilinearFactorHalf linear_face_half(const LinearFaceModel& m);
Eigen::MatrixXd linear_face_half_vertices(const BilinearFactorHalf& h, const Eigen::VectorXd& w);
// basis dw alone (#T by 3, no mean): how far the weights dw move a face.
Eigen::MatrixXd linear_face_half_offsets(const BilinearFactorHalf& h, const Eigen::VectorXd& dw);

// Written atomically; read refuses a wrong magic or version, implausible
// sizes, a truncated file, a bad checksum and non-finite values, naming the file.
bool write_linear_face(const std::string& path, const LinearFaceModel& m, std::string& error);
bool read_linear_face(const std::string& path, LinearFaceModel& m, std::string& error);

}  // namespace s2f::geom
