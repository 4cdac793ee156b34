// sketch2face session: replay or check a session file (docs/session_format.md)
// headlessly.
#include <cinttypes>
#include <cstdio>
#include <string>

#include "engine/pictures.h"
#include "engine/session_file.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/session_report.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face session replay FILE [-o MESH.obj|ply|glb] [--model DIR] [--json]\n"
    "       sketch2face session check FILE [--model DIR] [--json]\n"
    "  FILE is a session file (docs/session_format.md): the operations of a sketching\n"
    "  session in order and the checksum of the mesh they give. Both replay every\n"
    "  operation on a fresh session (no window) and compare the final mesh's checksum\n"
    "  with the file's; `replay` also writes the mesh with -o and, with --json, reports\n"
    "  u, v, the strokes' labels and the last face's stage times. Exit 2: the file is\n"
    "  malformed (the reason is printed); 1: it does not replay or its checksum differs.\n";

}  // namespace

int cmd_session(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"-o", "--out", "--model"}, {"--json", "--help"}, a, error))
    return fail("session", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  if (a.positional.size() != 2 || (a.positional[0] != "replay" && a.positional[0] != "check"))
    return fail("session", "give replay FILE or check FILE (see --help)", 2);
  const bool replay = a.positional[0] == "replay";
  const std::string cmd = "session " + a.positional[0];
  const std::string out = a.get("-o", a.get("--out"));
  if (!replay && !out.empty()) return fail(cmd, "check writes nothing; use replay -o", 2);
  engine::SessionEngine e;
  engine::Session s;
  double ms = 0;
  if (int rc = session_replay_file(cmd.c_str(), a.positional[1], a.get("--model"), true, e, s, ms)) return rc;
  if (!out.empty() && !engine::write_face_mesh(out, s.state.V, e.infer.model.F, error)) return fail(cmd, error);
  if (a.has("--json"))
    std::printf("{\"file\": \"%s\", \"checksum\": \"ok\", %s}\n", a.positional[1].c_str(), session_json(s, ms).c_str());
  else
    std::printf("%s: %zu operations replayed in %.0f ms, mesh checksum %016" PRIx64 " matches%s%s\n",
                a.positional[1].c_str(), s.log.size(), ms, engine::session_mesh_hash(s.state.V),
                out.empty() ? "" : "; wrote ", out.c_str());
  return 0;
}

}  // namespace s2f::cli
