#include "ui/cli/session_report.h"

#include <chrono>
#include <cinttypes>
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
  if (!engine::session_file_read(path, ops, hash, error)) return fail(cmd, error, 2);
  if (!engine::session_engine_load(engine::model_folder(model_dir), engine::weights_folder(), e, error))
    return fail(cmd, error);
  const auto t0 = std::chrono::steady_clock::now();
  if (!engine::session_replay(e, ops, verify ? &hash : nullptr, s, error)) return fail(cmd, path + ": " + error);
  replay_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return 0;
}

std::string session_json(const engine::Session& s, double replay_ms) {
  const engine::SessionState& st = s.state;
  char b[512];
  std::snprintf(b, sizeof b, "\"mode\": \"%s\", \"yaw\": %.6g, \"ops\": %zu, \"mesh_hash\": \"%016" PRIx64 "\", \"replay_ms\": %.1f, ",
                engine::session_mode_name(st.mode), st.yaw, s.log.size(), engine::session_mesh_hash(st.V), replay_ms);
  std::string out = b;
  out += "\"has_face\": " + std::string(st.has_face ? "true" : "false") + ", \"u\": " + json_floats(st.u) +
         ", \"v\": " + json_floats(st.v) + ", \"labels\": [";
  for (size_t k = 0; k < st.strokes.size(); ++k)
    out += (k ? ", \"" : "\"") + engine::session_label_name(st.strokes[k].label) + "\"";
  out += "], \"follow_up\": {\"wrinkles\": " + std::to_string(st.wrinkles.size()) + ", \"erased_vertices\": ";
  long erased = 0;
  for (const engine::FollowUpCurve& c : st.curves)
    for (uint8_t e : c.erased) erased += e;
  out += std::to_string(erased) + "}, ";
  const engine::SessionTimings& t = s.timings;
  std::snprintf(b, sizeof b,
                "\"last_face_ms\": {\"rasterise\": %.3f, \"label_snap\": %.3f, \"shape_fit\": %.3f, \"networks\": %.3f, "
                "\"bilinear\": %.3f, \"deform\": %.3f, \"normals\": %.3f, \"total\": %.3f}, ",
                t.rasterise, t.label_snap, t.shape_fit, t.networks, t.bilinear, t.deform, t.normals, t.total);
  out += b;
  double px = -1;
  std::string error;
  if (s.engine && !engine::session_sketch_distance(s, px, error)) px = -1;
  std::snprintf(b, sizeof b, "\"sketch_distance_px\": %.3f", px);
  return out + b;
}

int infer_session(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"-o", "--out", "--model"}, {"--json", "--help"}, a, error))
    return fail("infer", error, 2);
  const std::string out = a.get("-o", a.get("--out"));
  if (out.empty()) return fail("infer", "give the output mesh with -o FACE.obj|.ply|.glb", 2);
  engine::SessionEngine e;
  engine::Session s;
  double ms = 0;
  if (int rc = session_replay_file("infer", a.positional[0], a.get("--model"), true, e, s, ms)) return rc;
  if (!engine::write_face_mesh(out, s.state.V, e.infer.model.F, error)) return fail("infer", error);
  if (a.has("--json"))
    std::printf("{\"out\": \"%s\", \"session\": \"%s\", %s}\n", out.c_str(), a.positional[0].c_str(),
                session_json(s, ms).c_str());
  else
    std::printf("wrote %s: the face of %zu operations of %s (%s mode at the end)\n", out.c_str(), s.log.size(),
                a.positional[0].c_str(), engine::session_mode_name(s.state.mode));
  return 0;
}

}  // namespace s2f::cli
