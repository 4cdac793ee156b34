#include "ui/cli/session_report.h"

#include <chrono>
#include <cstdio>

#include "engine/model_folder.h"
#include "engine/session_file.h"
#include "ui/cli/args.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

int session_replay_file(const char* cmd, const std::string& path, const std::string& model_dir, bool verify,
                        engine::SessionEngine& e, engine::Session& s, double& replay_ms) {
  std::string error;
  std::vector<engine::SessionOp> ops;
  uint64_t hash = 0;
  if (!engine::session_file_read(path, ops, hash, error)) return fail(cmd, error, 3);  // an input file refused
  if (!engine::session_engine_load(engine::model_folder(model_dir), engine::weights_folder(), e, error))
    return fail(cmd, error);
  const auto t0 = std::chrono::steady_clock::now();
  if (!engine::session_replay(e, ops, verify ? &hash : nullptr, s, error)) return fail(cmd, path + ": " + error);
  replay_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return 0;
}

namespace {

// The last face's stage times (ms, 3 decimals).
Json timings_json(const engine::SessionTimings& t) {
  return {{"rasterise", json_fixed(t.rasterise, 3)}, {"label_snap", json_fixed(t.label_snap, 3)},
          {"shape_fit", json_fixed(t.shape_fit, 3)},  {"networks", json_fixed(t.networks, 3)},
          {"bilinear", json_fixed(t.bilinear, 3)},    {"fit", json_fixed(t.fit, 3)},
          {"deform", json_fixed(t.deform, 3)},
          {"normals", json_fixed(t.normals, 3)},      {"total", json_fixed(t.total, 3)}};
}

}  // namespace

Json session_json(const engine::Session& s, double replay_ms) {
  const engine::SessionState& st = s.state;
  Json labels = Json::array();
  for (const auto& stroke : st.strokes) labels.push_back(engine::session_label_name(stroke.label));
  long erased = 0;
  for (const engine::FollowUpCurve& c : st.curves)
    for (uint8_t e : c.erased) erased += e;
  double px = -1;
  std::string error;
  if (s.engine && !engine::session_sketch_distance(s, px, error)) px = -1;
  return {{"mode", engine::session_mode_name(st.mode)}, {"yaw", json_sig(st.yaw, 6)}, {"ops", s.log.size()},
          {"mesh_hash", json_hash(engine::session_mesh_hash(st.V))}, {"replay_ms", json_fixed(replay_ms, 1)},
          {"has_face", st.has_face}, {"u", json_floats(st.u)}, {"v", json_floats(st.v)}, {"labels", labels},
          {"follow_up", {{"wrinkles", st.wrinkles.size()}, {"erased_vertices", erased}}},
          {"last_face_ms", timings_json(s.timings)}, {"sketch_distance_px", json_fixed(px, 3)}};
}

Json session_json(Json head, const engine::Session& s, double replay_ms) {
  head.update(session_json(s, replay_ms));
  return head;
}

int infer_session(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"-o", "--out", "--model"}, {"--json", "--help"}, a, error))
    return fail("infer", error, 2);
  std::string out;
  const bool one_output = output_option(a, out, error);
  if (out.empty()) return fail("infer", "give the output mesh with -o FACE.obj|.ply|.glb|.gltf", 2);
  if (!one_output) return fail("infer", error, 2);
  if (same_file(out, a.positional[0])) return fail("infer", out + " is the input session: choose another output name", 2);
  if (!mesh_output_writable(out, error)) return fail("infer", error);
  engine::SessionEngine e;
  engine::Session s;
  double ms = 0;
  if (int rc = session_replay_file("infer", a.positional[0], a.get("--model"), true, e, s, ms)) return rc;
  if (!engine::write_face_mesh(out, s.state.V, e.infer.model.F, error)) return fail("infer", error);
  if (a.has("--json"))
    print_json(session_json({{"out", out}, {"session", a.positional[0]}}, s, ms));
  else
    std::printf("wrote %s: the face of %zu operations of %s (%s mode at the end)\n", out.c_str(), s.log.size(),
                a.positional[0].c_str(), engine::session_mode_name(s.state.mode));
  return 0;
}

}  // namespace s2f::cli
