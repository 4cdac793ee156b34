// Mesh writers. Vertex order is kept exactly as given (template order).
#pragma once
#include <Eigen/Core>
#include <string>

namespace s2f::geom {

// OBJ with per-vertex normals ("f a//a b//b c//c"). Written to a temporary
// file and renamed, so a reader never sees half a mesh.
bool write_obj(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
               std::string& error);

// Binary little-endian PLY with float xyz, float normals and int faces.
bool write_ply(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
               std::string& error);

// Picks the writer by extension (.obj, .ply); refuses others.
bool write_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                std::string& error);

}  // namespace s2f::geom
