// Faces as glTF 2.0 through tinygltf: binary (.glb), or JSON with the
// buffer embedded as a base64 data URI (.gltf, one self-contained file):
// what `infer` writes for viewers and engines that read glTF. One mesh, one
// primitive: float32 positions and normals, uint32 triangle indices, all in
// one buffer.
// Positions stay in ICT centimetres like the OBJ and PLY files; the node
// carries a 0.01 scale, so glTF viewers (metres) show the head at its size.
#pragma once
#include <Eigen/Core>
#include <string>

namespace s2f::engine {

// V: #V by 3, F: #F by 3 (ids < #V). A path ending in .gltf is written as
// JSON, any other as binary. Written atomically; refuses empty or non-finite
// meshes and out-of-range ids.
bool write_face_glb(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, std::string& error);
// Reads what write_face_glb writes (.gltf as JSON, else binary) (the first primitive of the first mesh):
// V (#V by 3, the float32 values), N (#V by 3 normals), F (#F by 3).
bool read_face_glb(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXd& N, Eigen::MatrixXi& F,
                   std::string& error);

}  // namespace s2f::engine
