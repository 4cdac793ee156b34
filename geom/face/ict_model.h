// The ICT Face Model (ICT-FaceKit, "FaceXModel"): neutral mesh, 100 identity
// modes and 53 ARKit-named expression blendshapes, all as vertex deltas.
//   V = neutral + sum_i a_i identity_i + sum_j b_j expression_j   (centimetres)
// Read from the packed ict_shapes.bin of ../shared/ict-facekit or from an
// upstream FaceXModel/ folder of OBJ files; both give the same model.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace s2f::geom {

// Template surface of every mesh in the project: ICT vertices 0..11247
// (face, head and neck) and faces 0..11143 of generic_neutral_mesh.obj.
constexpr int kTemplateVertices = 11248;
constexpr int kTemplatePolygons = 11144;

struct IctModel {
  std::string source;                      // the file or folder it came from
  Eigen::MatrixXf neutral;                 // #V by 3 neutral positions (#V = 26719)
  Eigen::MatrixXf modes;                   // 3#V by #modes deltas, xyz interleaved per vertex
  std::vector<std::string> mode_names;     // identity000..identity099, then expressions
  int n_identity = 0;                      // first n_identity columns of `modes`
  int n_expression = 0;                    // the next n_expression columns
  std::vector<std::vector<int>> polygons;  // OBJ faces (0-based), the shared topology
  std::vector<int> landmarks68;            // Multi-PIE 68 landmark vertex ids

  int n_vertices() const { return int(neutral.rows()); }
  // Column of the expression called `name` in `modes`, or -1.
  int expression_index(const std::string& name) const;
};

// Finds the ICT data folder: `cli_dir` if given, else $ICT_FACEKIT_DIR, else
// ../shared/ict-facekit beside the checkout (and beside the working directory).
// On failure `error` says where to get ICT-FaceKit.
bool ict_locate(const std::string& cli_dir, std::string& dir, std::string& error);

// Loads the model from `dir` (ict_shapes.bin + generic_neutral_mesh.obj +
// vertex_indices.json, or an upstream FaceXModel/ of OBJs). Refuses truncated,
// mislabelled or wrong-sized files with a message naming the file.
bool ict_load(const std::string& dir, IctModel& model, std::string& error);

// Triangulated template faces: #F by 3 indices into vertices 0..kTemplateVertices-1.
Eigen::MatrixXi ict_template_faces(const IctModel& model);
// The template a tool draws on: ict_locate + ict_load, then the neutral
// template's #V by 3 vertices V0 (cm) and #F by 3 triangles F.
bool ict_template(const std::string& cli_dir, IctModel& model, Eigen::MatrixXd& V0, Eigen::MatrixXi& F,
                  std::string& error);

// Template vertex positions (#T by 3, double, centimetres) of the face with
// identity weights `id` (n_identity) and expression weights `expr` (n_expression).
Eigen::MatrixXd ict_synthesize(const IctModel& model, const Eigen::VectorXd& id,
                               const Eigen::VectorXd& expr);

}  // namespace s2f::geom
