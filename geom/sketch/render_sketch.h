// Sketch rendering (paper 4.1): the 256 x 256 binary sketch of a mesh in
// template order. Silhouette and feature lines are the projected curve
// handles; wrinkle lines are suggestive contours in the face region (eyes,
// nose and lips left out) plus the outer lip contour. Front view, canvas of
// rasterize_sketch.h. Set-up once per template (render_sketch_precompute),
// then render_sketch per mesh.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "geom/sketch/augment_sketch.h"
#include "geom/sketch/drawing_conventions.h"
#include "geom/sketch/curve_handles.h"
#include "geom/mesh/image.h"
#include "geom/mesh/principal_curvature.h"
#include "geom/sketch/suggestive_contours.h"

namespace s2f::geom {

struct SketchRenderData {
  CurveHandles handles;
  Eigen::MatrixXi F;  // #F by 3 template triangles
  int n_vertices = 0;
  Eigen::VectorXi wrinkle_faces;     // triangles searched for suggestive contours
  Eigen::VectorXi normal_faces;      // triangles around their vertices (for exact normals there)
  Eigen::VectorXi normal_vertices;   // vertices of curvature_faces
  PrincipalCurvatureData curvature;  // over the triangles around wrinkle_faces' vertices
  SuggestiveContourParams contour;   // min_strength set relative to the neutral
  double min_line_length = 1.2;      // cm: shorter wrinkle lines are dropped
  long neutral_segments = 0;         // wrinkle segments the neutral template keeps (for reports)
  long static_faces = 0;  // region triangles left out because the neutral has lines there
  // The face's jaw contour as template vertex ids (Multi-PIE landmarks 0-16),
  // for the jaw_outline convention; empty when the caller has no landmarks.
  std::vector<int> jaw;
};

// V0: #V by 3 neutral template positions, F: #F by 3 template triangles,
// handles: validated curve handles of that template. Thresholds are relative
// to the neutral: the strength threshold is the `strength_quantile` of the
// neutral's suggestive-contour strengths in the face region, and triangles
// where the neutral has contours of half that strength or more (with their
// vertices' neighbours) are left out, so lines that come with the face's
// shape rather than its expression are not drawn.
bool render_sketch_precompute(const Eigen::MatrixXd& V0, const Eigen::MatrixXi& F,
                              const CurveHandles& handles, SketchRenderData& data,
                              std::string& error, double strength_quantile = 0.6);

// SketchRenderData::jaw from the Multi-PIE 68 landmark ids (their first 17);
// empty when there are fewer.
std::vector<int> jaw_landmarks(const std::vector<int>& landmarks68);

struct SketchOptions {
  bool wrinkles = true;  // suggestive contours and the outer lip contour
  bool augment = false;  // view noise, line removal, stroke deformation
  uint64_t seed = 0;     // augmentation seed
  AugmentParams augment_params;
  // With augment: drawing_conventions on the lines (drawing_strokes is the
  // caller's, after any shape-code fit: see drawing_conventions.h).
  bool conventions = false;
  ConventionParams convention_params;
};

// The lines of the sketch of V (#V by 3, template order, centimetres): handle
// curves first (in handle order, the outer lip contour last of them when
// wrinkles are on), then wrinkle lines. False with `error` for a wrong vertex
// count or non-finite vertices.
bool sketch_lines(const SketchRenderData& data, const Eigen::MatrixXd& V,
                  const SketchOptions& options, SketchLines& lines, std::string& error);

// The conventions' stroke pass (drawing_strokes) when options.augment and
// options.conventions, else nothing: after any shape-code fit, before rasterising.
void sketch_strokes(const SketchRenderData& data, const SketchOptions& options, SketchLines& lines);

// Strokes `lines` into `sketch` (a kSketchSize canvas from sketch_canvas()).
void rasterize_sketch_lines(const SketchLines& lines, Image& sketch);

// sketch_lines + sketch_strokes + rasterize_sketch_lines into a fresh canvas.
bool render_sketch(const SketchRenderData& data, const Eigen::MatrixXd& V,
                   const SketchOptions& options, Image& sketch, std::string& error);

// Only the projected curve handles (silhouette and feature lines, no
// wrinkles, no augmentation): what the shape code samples. Handle curves are
// projected and lightly smoothed (3 rounds of 1/4, 1/2, 1/4; open ends fixed).
bool sketch_handle_lines(const CurveHandles& handles, const Eigen::MatrixXd& V, SketchLines& lines,
                         std::string& error);

}  // namespace s2f::geom
