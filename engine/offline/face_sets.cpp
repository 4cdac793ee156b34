#include "engine/offline/face_sets.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "base/file.h"
#include "base/json_strict.h"
#include "base/source_dirs.h"
#include "base/thread_pool.h"
#include "engine/face_model.h"
#include "engine/pictures.h"
#include "geom/face/exaggerate.h"
#include "geom/sketch/rasterize_sketch.h"

namespace s2f::engine {

namespace {

using json = nlohmann::ordered_json;  // the header in the order written

// Stored numbers are rounded so the file stays small; the faces are made from
// the rounded weights, so the file says exactly which mesh each one is.
// round(x * scale) / scale: the nearest double to a short decimal, printed as one.
double round_to(double x, double scale) { return std::round(x * scale) / scale; }
constexpr double kWeightScale = 1e6, kPixelScale = 1e3;

json points_json(const Eigen::MatrixX2d& P) {
  json a = json::array();
  for (long i = 0; i < P.rows(); ++i) a.push_back({round_to(P(i, 0), kPixelScale), round_to(P(i, 1), kPixelScale)});
  return a;
}

json vector_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (long i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

bool finite_number(const json& j) { return j.is_number() && std::isfinite(j.get<double>()); }

bool read_vector(const json& j, long n, Eigen::VectorXd& v) {
  if (!j.is_array() || long(j.size()) != n) return false;
  v.resize(n);
  for (long i = 0; i < n; ++i) {
    if (!finite_number(j[size_t(i)])) return false;
    v(i) = j[size_t(i)].get<double>();
  }
  return true;
}

bool read_points(const json& j, long min_rows, Eigen::MatrixX2d& P) {
  if (!j.is_array() || long(j.size()) < min_rows) return false;
  P.resize(long(j.size()), 2);
  for (size_t i = 0; i < j.size(); ++i) {
    const json& p = j[i];
    if (!p.is_array() || p.size() != 2 || !finite_number(p[0]) || !finite_number(p[1])) return false;
    P(long(i), 0) = p[0].get<double>(), P(long(i), 1) = p[1].get<double>();
  }
  return true;
}

json header_json() {
  json c;
  c["width"] = geom::kSketchSize, c["height"] = geom::kSketchSize;
  c["ink"] = geom::kInk, c["paper"] = geom::kPaper;
  c["view"] = "orthographic, from the front (the face looks towards the viewer, z dropped)";
  c["pixels_per_cm"] = geom::kSketchPixelsPerCm;
  c["centre_px"] = {geom::kSketchCentreX, geom::kSketchCentreY};
  c["model_y0_cm"] = geom::kSketchModelY0;
  c["from_model"] = "model point (x, y) in ICT centimetres -> (column, row) = (128 + 9 x, 128 - 9 (y - 2))";
  c["axes"] = "columns grow to the right, rows downwards; +x is the face's own left, the right of the picture";
  c["pixel"] = "pixel (column, row) is the unit square centred on the integer point (column, row)";
  c["reader"] = "the network reads a pixel darker than 128 as ink, anything else as paper";
  json l;
  l["scheme"] = "Multi-PIE 68 (iBUG 300-W order, 0-based); left and right are the face's own";
  l["groups"] = {{"jaw", {0, 16}},          {"brow_right", {17, 21}}, {"brow_left", {22, 26}},
                 {"nose_bridge", {27, 30}}, {"nose_base", {31, 35}},  {"eye_right", {36, 41}},
                 {"eye_left", {42, 47}},    {"lips_outer", {48, 59}}, {"lips_inner", {60, 67}}};
  l["note"] = "groups are inclusive index ranges; the face's right eye is on the picture's left";
  json h;
  h["canvas"] = c;
  h["landmarks"] = l;
  h["outline"] = "the frontal outline: the template's silhouette curve handle (crown, temples, cheeks, chin) "
                 "projected, in order; when outline_closed the last point joins the first";
  return h;
}

}  // namespace

std::string face_set_independent_dir() { return s2f::source_dir() + "/tests/data/faces_independent"; }

Eigen::MatrixX2d face_set_project(const Eigen::MatrixXd& V, const std::vector<int>& ids) {
  Eigen::MatrixX2d P(long(ids.size()), 2);
  for (size_t i = 0; i < ids.size(); ++i) P.row(long(i)) = geom::canvas_from_model(V(ids[i], 0), V(ids[i], 1));
  return P;
}

bool face_set_meshes(const geom::IctModel& ict, const FaceSet& set, int threads, std::vector<Eigen::MatrixXd>& meshes,
                     std::string& error) {
  if (set.n_identity != ict.n_identity || set.n_expression != ict.n_expression) {
    error = "face_set_meshes: the set has " + std::to_string(set.n_identity) + " identity and " +
            std::to_string(set.n_expression) + " expression weights, the ICT model " +
            std::to_string(ict.n_identity) + " and " + std::to_string(ict.n_expression);
    return false;
  }
  bool any_exaggerated = false;
  for (const FaceSetFace& f : set.faces) any_exaggerated |= f.sample.exaggeration != 1.0;
  geom::ExaggerateData ex;
  if (any_exaggerated && !geom::face_sample_exaggeration(ict, ex, error)) return false;
  meshes.assign(set.faces.size(), Eigen::MatrixXd());
  parallel_for_each(int(set.faces.size()), threads, [&](int i) {
    meshes[size_t(i)] = geom::face_sample_mesh(ict, any_exaggerated ? &ex : nullptr, set.faces[size_t(i)].sample);
  });
  return true;
}

bool face_set_make(const geom::IctModel& ict, const geom::CurveHandles& handles, const geom::FaceSampleSpec& spec,
                   long first, int count, int threads, FaceSet& out, std::string& error) {
  const int s = handles.find("silhouette");
  if (s < 0) {
    error = "face_set_make: the curve handles have no silhouette";
    return false;
  }
  if (int(ict.landmarks68.size()) != 68) {
    error = "face_set_make: the ICT model has no 68 landmarks";
    return false;
  }
  FaceSet set;
  set.spec = spec;
  set.n_identity = ict.n_identity, set.n_expression = ict.n_expression;
  for (int k = 0; k < count; ++k) {
    FaceSetFace f;
    f.index = first + k;
    char id[32];
    std::snprintf(id, sizeof id, "face_%03ld", f.index);
    f.id = id;
    f.sample = geom::face_sample(ict, spec, f.index);
    for (long i = 0; i < f.sample.identity.size(); ++i) f.sample.identity(i) = round_to(f.sample.identity(i), kWeightScale);
    for (long i = 0; i < f.sample.expression.size(); ++i)
      f.sample.expression(i) = round_to(f.sample.expression(i), kWeightScale);
    f.sample.sigma = round_to(f.sample.sigma, kWeightScale);
    f.sample.exaggeration = round_to(f.sample.exaggeration, kWeightScale);
    set.faces.push_back(f);
  }
  std::vector<Eigen::MatrixXd> meshes;
  if (!face_set_meshes(ict, set, threads, meshes, error)) return false;
  for (size_t i = 0; i < set.faces.size(); ++i) {
    FaceSetFace& f = set.faces[i];
    f.landmarks = face_set_project(meshes[i], ict.landmarks68);
    f.outline = face_set_project(meshes[i], handles.curves[size_t(s)].vertices);
    f.outline_closed = handles.curves[size_t(s)].closed;
  }
  out = std::move(set);
  return true;
}

bool face_set_sample(const std::string& ict_dir, const geom::FaceSampleSpec& spec, long first, int count, int threads,
                     const std::string& meshes_dir, FaceSet& out, std::string& error) {
  geom::IctModel ict;
  Eigen::MatrixXd V0;
  Eigen::MatrixXi F;
  geom::CurveHandles handles;
  if (!geom::ict_template(ict_dir, ict, V0, F, error) ||
      !geom::read_curve_handles(default_handles_path(), F, handles, error) ||
      !face_set_make(ict, handles, spec, first, count, threads, out, error))
    return false;
  if (meshes_dir.empty()) return true;
  std::vector<Eigen::MatrixXd> meshes;
  if (!face_set_meshes(ict, out, threads, meshes, error)) return false;
  for (size_t i = 0; i < meshes.size(); ++i)
    if (!write_face_mesh(meshes_dir + "/" + out.faces[i].id + ".obj", meshes[i], F, error)) return false;
  return true;
}

bool face_set_write(const std::string& path, const FaceSet& set, std::string& error) {
  json j;
  j["format"] = "sketch2face face set";
  j["version"] = kFaceSetVersion;
  j["header"] = header_json();
  const geom::FaceSampleSpec& p = set.spec;
  j["sampling"] = {{"generator", "geom::face_sample (ICT Face Model: identity ~ N(0, sigma^2), sparse blendshape "
                                 "mixtures or named recipes, Sela exaggeration)"},
                   {"stream_seed", p.seed},
                   {"strong_fraction", p.strong_fraction},
                   {"strong_sigma", {p.strong_sigma[0], p.strong_sigma[1]}},
                   {"neutral_fraction", p.neutral_fraction},
                   {"recipe_fraction", p.recipe_fraction},
                   {"recipe_scale", {p.recipe_scale[0], p.recipe_scale[1]}},
                   {"max_blendshapes", p.max_blendshapes},
                   {"intensity", {p.intensity[0], p.intensity[1]}},
                   {"exaggerated_fraction", p.exaggerated_fraction},
                   {"exaggeration", {p.exaggeration[0], p.exaggeration[1]}}};
  j["n_identity"] = set.n_identity, j["n_expression"] = set.n_expression;
  json faces = json::array();
  for (const FaceSetFace& f : set.faces) {
    json e;
    e["id"] = f.id, e["index"] = f.index;
    e["sigma"] = f.sample.sigma, e["strong"] = f.sample.sigma != 1.0;
    e["exaggeration"] = f.sample.exaggeration, e["recipe"] = f.sample.recipe;
    e["identity"] = vector_json(f.sample.identity);
    e["expression"] = vector_json(f.sample.expression);
    e["landmarks"] = points_json(f.landmarks);
    e["outline"] = points_json(f.outline);
    e["outline_closed"] = f.outline_closed;
    faces.push_back(e);
  }
  // The header indented for a reader, then one face per line: a third of the size.
  std::string text = j.dump(1);
  text.resize(text.size() - 2);  // reopen the object: drop "\n}"
  text += ",\n \"faces\": [\n";
  for (size_t i = 0; i < faces.size(); ++i) text += "  " + faces[i].dump() + (i + 1 < faces.size() ? ",\n" : "\n");
  text += " ]\n}\n";
  return write_file_atomically(path, text, error);
}

bool face_set_read(const std::string& path, FaceSet& out, std::string& error) {
  std::string text;
  if (!read_whole_file(path, text, error)) return false;
  json j;
  if (!json_parse_strict(text, j, error)) return error = path + ": " + error, false;
  if (!j.is_object()) {
    error = path + ": not a JSON object";
    return false;
  }
  if (!j.contains("format") || j["format"] != "sketch2face face set" || !j.contains("version") || !j["version"].is_number_integer() ||
      j["version"].get<int>() != kFaceSetVersion) {
    error = path + ": not a sketch2face face set of version " + std::to_string(kFaceSetVersion);
    return false;
  }
  FaceSet set;
  if (!j.contains("n_identity") || !j["n_identity"].is_number_integer() || !j.contains("n_expression") ||
      !j["n_expression"].is_number_integer() || j["n_identity"].get<int>() < 1 || j["n_expression"].get<int>() < 1 ||
      j["n_identity"].get<int>() > 10000 || j["n_expression"].get<int>() > 10000) {
    error = path + ": needs n_identity and n_expression (positive integers)";
    return false;
  }
  set.n_identity = j["n_identity"].get<int>(), set.n_expression = j["n_expression"].get<int>();
  if (j.contains("sampling") && j["sampling"].is_object() && j["sampling"].contains("stream_seed") &&
      j["sampling"]["stream_seed"].is_number_unsigned())
    set.spec.seed = j["sampling"]["stream_seed"].get<uint64_t>();
  if (!j.contains("faces") || !j["faces"].is_array() || j["faces"].empty()) {
    error = path + ": needs a non-empty \"faces\" array";
    return false;
  }
  for (size_t i = 0; i < j["faces"].size(); ++i) {
    const json& e = j["faces"][i];
    const std::string where = path + ": face " + std::to_string(i) + ": ";
    FaceSetFace f;
    if (!e.is_object() || !e.contains("id") || !e["id"].is_string() || e["id"].get<std::string>().empty()) {
      error = where + "needs an \"id\" (a non-empty string)";
      return false;
    }
    f.id = e["id"].get<std::string>();
    if (f.id.find_first_of("/\\") != std::string::npos || f.id[0] == '.') {
      error = where + "id \"" + f.id + "\" is not a plain file name";
      return false;
    }
    for (const FaceSetFace& g : set.faces)
      if (g.id == f.id) {
        error = where + "id \"" + f.id + "\" is used twice";
        return false;
      }
    if (!e.contains("sigma") || !finite_number(e["sigma"]) || !(e["sigma"].get<double>() > 0) ||
        !e.contains("exaggeration") || !finite_number(e["exaggeration"]) || !(e["exaggeration"].get<double>() >= 1) ||
        e["exaggeration"].get<double>() > 3) {
      error = where + "needs \"sigma\" (> 0) and \"exaggeration\" (1 to 3)";
      return false;
    }
    f.sample.sigma = e["sigma"].get<double>(), f.sample.exaggeration = e["exaggeration"].get<double>();
    if (e.contains("index") && e["index"].is_number_integer()) f.index = e["index"].get<long>();
    if (e.contains("recipe") && e["recipe"].is_number_integer()) f.sample.recipe = e["recipe"].get<int>();
    if (!e.contains("identity") || !read_vector(e["identity"], set.n_identity, f.sample.identity) ||
        !e.contains("expression") || !read_vector(e["expression"], set.n_expression, f.sample.expression)) {
      error = where + "needs \"identity\" (" + std::to_string(set.n_identity) + " numbers) and \"expression\" (" +
              std::to_string(set.n_expression) + " numbers)";
      return false;
    }
    if (!e.contains("landmarks") || !read_points(e["landmarks"], 68, f.landmarks) || f.landmarks.rows() != 68 ||
        !e.contains("outline") || !read_points(e["outline"], 3, f.outline)) {
      error = where + "needs \"landmarks\" (68 [column, row] pairs) and \"outline\" (at least 3 pairs)";
      return false;
    }
    if (e.contains("outline_closed") && e["outline_closed"].is_boolean()) f.outline_closed = e["outline_closed"].get<bool>();
    set.faces.push_back(f);
  }
  out = std::move(set);
  return true;
}

}  // namespace s2f::engine
