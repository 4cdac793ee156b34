// sketch2face session: replay or check a session file (docs/session_format.md)
// headlessly.
#include <cinttypes>
#include <cstdio>
#include <string>

#include "engine/model_folder.h"
#include "engine/pictures.h"
#include "engine/session_file.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/json_out.h"
#include "ui/cli/session_report.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face session replay FILE [-o MESH.obj|ply|glb|gltf] [--model DIR] [--json]\n"
    "       sketch2face session check FILE [--model DIR] [--json]\n"
    "       sketch2face session restamp FILE... [--model DIR] [--json]\n"
    "  FILE is a session file (docs/session_format.md): the operations of a sketching\n"
    "  session in order and the checksum of the mesh they give. Both replay every\n"
    "  operation on a fresh session (no window) and compare the final mesh's checksum\n"
    "  with the file's; `replay` also writes the mesh with -o and, with --json, reports\n"
    "  u, v, the strokes' labels and the last face's stage times. Exit 2: the file is\n"
    "  malformed (the reason is printed); 1: it does not replay or its checksum differs.\n"
    "  `restamp` is for after a change of the engine's numerics: it replays each file's\n"
    "  operations without checking the old checksum and rewrites only the checksum (the\n"
    "  16 hex digits of \"mesh_hash\"; every other byte stays), atomically. A file that is\n"
    "  malformed or does not replay is refused and left as it was (exit 2 or 1).\n";

// session restamp FILE...: the checksums re-stamped by replaying each file's own operations.
int session_restamp(const Args& a) {
  if (a.positional.size() < 2) return fail("session restamp", "give one or more session files", 2);
  if (a.values.count("-o") || a.values.count("--out")) return fail("session restamp", "restamp writes only FILE", 2);
  std::string error;
  // Every file is read and validated before the engine loads (a malformed one is bad input, exit 3).
  for (size_t k = 1; k < a.positional.size(); ++k) {
    std::vector<engine::SessionOp> ops;
    uint64_t hash = 0;
    if (!engine::session_file_read(a.positional[k], ops, hash, error)) return fail("session restamp", error, 3);
  }
  engine::SessionEngine e;
  if (!engine::session_engine_load(engine::model_folder(a.get("--model")), engine::weights_folder(), e, error))
    return fail("session restamp", error);
  for (size_t k = 1; k < a.positional.size(); ++k) {
    const std::string& path = a.positional[k];
    uint64_t was = 0, now = 0;
    if (!engine::session_file_restamp(e, path, was, now, error)) return fail("session restamp", error);
    if (a.has("--json"))
      print_json({{"file", path}, {"was", json_hash(was)}, {"mesh_hash", json_hash(now)}, {"changed", was != now}});
    else if (was != now)
      std::printf("%s: checksum %016" PRIx64 " (was %016" PRIx64 ")\n", path.c_str(), now, was);
    else
      std::printf("%s: checksum %016" PRIx64 " (unchanged)\n", path.c_str(), now);
  }
  return 0;
}

}  // namespace

int cmd_session(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"-o", "--out", "--model"}, {"--json", "--help"}, a, error))
    return fail("session", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  if (!a.positional.empty() && a.positional[0] == "restamp") return session_restamp(a);
  if (a.positional.size() != 2 || (a.positional[0] != "replay" && a.positional[0] != "check"))
    return fail("session", "give replay FILE or check FILE (see --help)", 2);
  const bool replay = a.positional[0] == "replay";
  const std::string cmd = "session " + a.positional[0];
  std::string out;
  const bool one_output = output_option(a, out, error);
  if (!replay && !out.empty()) return fail(cmd, "check writes nothing; use replay -o", 2);
  if (!one_output) return fail(cmd, error, 2);
  if (!out.empty() && same_file(out, a.positional[1]))
    return fail(cmd, out + " is the input session: choose another output name", 2);
  if (!out.empty() && !mesh_output_writable(out, error)) return fail(cmd, error);
  engine::SessionEngine e;
  engine::Session s;
  double ms = 0;
  if (int rc = session_replay_file(cmd.c_str(), a.positional[1], a.get("--model"), true, e, s, ms)) return rc;
  if (!out.empty() && !engine::write_face_mesh(out, s.state.V, e.infer.model.F, error)) return fail(cmd, error);
  if (a.has("--json"))
    print_json(session_json({{"file", a.positional[1]}, {"checksum", "ok"}}, s, ms));
  else
    std::printf("%s: %zu operations replayed in %.0f ms, mesh checksum %016" PRIx64 " matches%s%s\n",
                a.positional[1].c_str(), s.log.size(), ms, engine::session_mesh_hash(s.state.V),
                out.empty() ? "" : "; wrote ", out.c_str());
  return 0;
}

}  // namespace s2f::cli
