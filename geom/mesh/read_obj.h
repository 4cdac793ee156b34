// Wavefront OBJ reading: positions and polygons (any arity), 0-based.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace s2f::geom {

// Reads vertex positions (#V by 3) and faces (0-based vertex indices, any arity;
// "v/vt/vn" references keep only v). Refuses malformed lines and out-of-range
// indices with the file name and line number in `error`.
bool read_obj(const std::string& path, Eigen::MatrixXd& V, std::vector<std::vector<int>>& polygons,
              std::string& error);

// Triangulated faces of a mesh file: reads with read_obj and fans polygons.
bool read_obj_triangles(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F,
                        std::string& error);

}  // namespace s2f::geom
