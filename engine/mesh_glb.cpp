#include "engine/mesh_glb.h"

#include <tiny_gltf.h>

#include <cstring>
#include <sstream>

#include "base/file.h"
#include "geom/mesh/per_vertex_normals.h"

namespace s2f::engine {

namespace {

template <class T>
size_t append(std::vector<unsigned char>& buf, const std::vector<T>& v) {
  while (buf.size() % 4) buf.push_back(0);  // accessors need 4-byte alignment
  const size_t at = buf.size();
  buf.resize(at + v.size() * sizeof(T));
  std::memcpy(buf.data() + at, v.data(), v.size() * sizeof(T));
  return at;
}

int add_view(tinygltf::Model& m, size_t offset, size_t bytes, int target) {
  tinygltf::BufferView bv;
  bv.buffer = 0, bv.byteOffset = offset, bv.byteLength = bytes, bv.target = target;
  m.bufferViews.push_back(bv);
  return int(m.bufferViews.size()) - 1;
}

int add_accessor(tinygltf::Model& m, int view, int component, size_t count, int type) {
  tinygltf::Accessor a;
  a.bufferView = view, a.componentType = component, a.count = count, a.type = type;
  m.accessors.push_back(a);
  return int(m.accessors.size()) - 1;
}

}  // namespace

// .gltf: the JSON form with its buffer embedded; anything else is written as .glb.
static bool is_gltf_json(const std::string& path) {
  return path.size() > 5 && path.compare(path.size() - 5, 5, ".gltf") == 0;
}

bool write_face_glb(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, std::string& error) {
  if (V.rows() == 0 || V.cols() != 3 || F.rows() == 0 || F.cols() != 3 || !V.allFinite() || F.minCoeff() < 0 ||
      F.maxCoeff() >= V.rows()) {
    error = path + ": write_face_glb needs a non-empty finite mesh with valid triangles";
    return false;
  }
  const Eigen::MatrixXd N = geom::per_vertex_normals(V, F);
  std::vector<float> pos(size_t(V.size())), nrm(size_t(V.size()));
  std::vector<uint32_t> idx(size_t(F.size()));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int c = 0; c < 3; ++c) pos[size_t(3 * i + c)] = float(V(i, c)), nrm[size_t(3 * i + c)] = float(N(i, c));
  for (Eigen::Index i = 0; i < F.rows(); ++i)
    for (int c = 0; c < 3; ++c) idx[size_t(3 * i + c)] = uint32_t(F(i, c));
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "sketch2face";
  m.buffers.emplace_back();
  std::vector<unsigned char>& buf = m.buffers[0].data;
  const size_t op = append(buf, pos), on = append(buf, nrm), oi = append(buf, idx);
  const int ap = add_accessor(m, add_view(m, op, pos.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                              TINYGLTF_COMPONENT_TYPE_FLOAT, size_t(V.rows()), TINYGLTF_TYPE_VEC3);
  const int an = add_accessor(m, add_view(m, on, nrm.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                              TINYGLTF_COMPONENT_TYPE_FLOAT, size_t(V.rows()), TINYGLTF_TYPE_VEC3);
  const int ai = add_accessor(m, add_view(m, oi, idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                              TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, idx.size(), TINYGLTF_TYPE_SCALAR);
  // POSITION needs its bounds (glTF 2.0, 3.6.2.4).
  for (int c = 0; c < 3; ++c) {
    m.accessors[size_t(ap)].minValues.push_back(double(V.col(c).cast<float>().minCoeff()));
    m.accessors[size_t(ap)].maxValues.push_back(double(V.col(c).cast<float>().maxCoeff()));
  }
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = ap;
  prim.attributes["NORMAL"] = an;
  prim.indices = ai;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.name = "face";
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.scale = {0.01, 0.01, 0.01};  // centimetres to glTF's metres
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  std::ostringstream out;
  tinygltf::TinyGLTF gltf;
  if (!gltf.WriteGltfSceneToStream(&m, out, false, !is_gltf_json(path))) {
    error = path + ": tinygltf could not write the model";
    return false;
  }
  return write_file_atomically(path, out.str(), error);
}

bool read_face_glb(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXd& N, Eigen::MatrixXi& F,
                   std::string& error) {
  tinygltf::Model m;
  tinygltf::TinyGLTF gltf;
  std::string err, warn;
  const bool json = is_gltf_json(path);
  if (!(json ? gltf.LoadASCIIFromFile(&m, &err, &warn, path) : gltf.LoadBinaryFromFile(&m, &err, &warn, path))) {
    error = path + ": " + (err.empty() ? (json ? "not a glTF file" : "not a glTF binary") : err);
    return false;
  }
  if (m.meshes.empty() || m.meshes[0].primitives.empty()) {
    error = path + ": no mesh";
    return false;
  }
  const tinygltf::Primitive& p = m.meshes[0].primitives[0];
  auto floats = [&](const char* name, Eigen::MatrixXd& out) {
    auto it = p.attributes.find(name);
    if (it == p.attributes.end()) return false;
    const tinygltf::Accessor& a = m.accessors[size_t(it->second)];
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.type != TINYGLTF_TYPE_VEC3) return false;
    const tinygltf::BufferView& bv = m.bufferViews[size_t(a.bufferView)];
    const size_t off = bv.byteOffset + a.byteOffset, stride = bv.byteStride ? bv.byteStride : 12;
    const std::vector<unsigned char>& d = m.buffers[size_t(bv.buffer)].data;
    if (a.count == 0 || off + stride * (a.count - 1) + 12 > d.size()) return false;
    out.resize(Eigen::Index(a.count), 3);
    for (size_t i = 0; i < a.count; ++i) {
      float xyz[3];
      std::memcpy(xyz, d.data() + off + stride * i, 12);
      out.row(Eigen::Index(i)) << xyz[0], xyz[1], xyz[2];
    }
    return true;
  };
  if (!floats("POSITION", V) || !floats("NORMAL", N) || p.indices < 0) {
    error = path + ": the primitive needs float32 POSITION, NORMAL and indices";
    return false;
  }
  const tinygltf::Accessor& a = m.accessors[size_t(p.indices)];
  const tinygltf::BufferView& bv = m.bufferViews[size_t(a.bufferView)];
  const std::vector<unsigned char>& d = m.buffers[size_t(bv.buffer)].data;
  const size_t off = bv.byteOffset + a.byteOffset;
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT || a.count % 3 || off + a.count * 4 > d.size()) {
    error = path + ": indices must be uint32 triangles";
    return false;
  }
  F.resize(Eigen::Index(a.count / 3), 3);
  for (size_t i = 0; i < a.count; ++i) {
    uint32_t v;
    std::memcpy(&v, d.data() + off + 4 * i, 4);
    if (v >= uint32_t(V.rows())) {
      error = path + ": index out of range";
      return false;
    }
    F(Eigen::Index(i / 3), Eigen::Index(i % 3)) = int(v);
  }
  return true;
}

}  // namespace s2f::engine
