// Shape-level input (paper 4.3): a fixed number of 2D points along the
// silhouette and feature lines, encoded by a second bilinear model (same
// 600 x 25 database, 50 identity + 16 expression modes) as 66 numbers.
//
// Samples: for each handle curve that is not a wrinkle line, in handle order,
// shape_sample_count(h) points by arc length along the curve in canvas pixels
// (x then y, interleaved). Curves are first put in a canonical direction, so
// a stroke drawn either way gives the same samples: closed curves start at
// their topmost point and run counter-clockwise on screen (first towards the
// image's left), open curves run from the end with smaller x to the other
// (ears: from the top down).
#pragma once
#include <Eigen/Core>
#include <string>

#include "geom/sketch/augment_sketch.h"
#include "geom/face/bilinear_model.h"
#include "geom/sketch/curve_handles.h"
#include "geom/face/face_database.h"

namespace s2f::geom {

constexpr int kShapeCodeIdentity = 50, kShapeCodeExpression = 16;
constexpr int kShapeCodeSize = kShapeCodeIdentity + kShapeCodeExpression;  // 66
constexpr int kShapeSamplesSilhouette = 40, kShapeSamplesFeature = 8;

// Samples taken on handle curve h (0 for wrinkle lines); total over all curves.
int shape_sample_count(const CurveHandles& handles, int h);
int shape_sample_total(const CurveHandles& handles);

// Sample vector (2 * total) of `lines`, whose curves carry their handle index
// (SketchCurve::handle; curves with handle -1 are ignored; several curves
// for one handle are joined in order). `present` (2 * total) is 1 where the
// curve was there, 0 where it is missing (samples 0). False with `error` when
// a curve has non-finite points or a handle index out of range.
bool shape_samples(const CurveHandles& handles, const SketchLines& lines, Eigen::VectorXf& samples,
                   Eigen::VectorXf& present, std::string& error);

struct ShapeModel {
  CurveHandles handles;            // the curves it samples
  BilinearModel bilinear;          // n = 2 * shape_sample_total, r_id = 50, r_ex = 16
  Eigen::VectorXf u_mean, v_mean;  // mean identity / expression mode rows (fit start and prior)
  // Fit set-up from `bilinear` (shape_model_prepare): the core as
  // (n * r_id) by r_ex and (n * r_ex) by r_id, so C x3 v and C x2 u are one product each.
  Eigen::MatrixXf core_by_v, core_by_u;
};

// Fills u_mean, v_mean and the fit layouts from `bilinear`.
void shape_model_prepare(ShapeModel& model);

// Builds the shape model from the database: samples of every mesh's projected
// handles, N-mode SVD (hosvd_modes), core (bilinear_core).
bool shape_model_build(const FaceDatabase& db, const CurveHandles& handles, ShapeModel& model,
                       std::string& error, int r_id = kShapeCodeIdentity,
                       int r_ex = kShapeCodeExpression, int threads = 2);

// Rebuilds from committed mode matrices (the core from the database again).
bool shape_model_from_modes(const FaceDatabase& db, const CurveHandles& handles,
                            const Eigen::MatrixXd& mode_id, const Eigen::MatrixXd& mode_ex,
                            ShapeModel& model, std::string& error, int threads = 2);

// The whole model in one file (write_bilinear format); handles are given on load.
bool write_shape_model(const std::string& path, const ShapeModel& model, std::string& error);
bool read_shape_model(const std::string& path, const CurveHandles& handles, ShapeModel& model,
                      std::string& error);

struct ShapeFitResult {
  Eigen::VectorXf code;   // kShapeCodeSize: u (r_id) then v (r_ex)
  double rms_pixels = 0;  // RMS distance of the fitted samples to the given ones
  int curves_present = 0;
};

// Least-squares u, v of the sketch's labelled curves: alternating solves from
// the mean code, `iterations` rounds, ridge towards the mean (`lambda`
// relative to the normal matrices' mean diagonal). The code is then scaled so
// |v| = |v_mean| (u, v are only defined up to u s, v / s). False with
// `error` when no silhouette or feature curve is present or a curve is bad.
bool shape_code_fit(const ShapeModel& model, const SketchLines& lines, ShapeFitResult& result,
                    std::string& error, int iterations = 4, double lambda = 1e-6);

// Samples (2 * total) of a code (kShapeCodeSize).
Eigen::VectorXf shape_code_eval(const ShapeModel& model, const Eigen::VectorXf& code);

}  // namespace s2f::geom
