// What `session` and `infer SESSION.json` share: replaying a session file
// headlessly and describing the result as JSON.
#pragma once
#include <string>

#include "engine/session.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

// Loads the engine (model folder `model_dir`, the checkout's weights) and
// replays `path` into `s`. Returns 0, or the exit code after printing the
// reason as `cmd`: 2 for a file that does not parse, 1 for one that does not
// replay or does not match its checksum, or a missing model.
int session_replay_file(const char* cmd, const std::string& path, const std::string& model_dir, bool verify,
                        engine::SessionEngine& e, engine::Session& s, double& replay_ms);

// The JSON members describing the session's result: mode, ops, checksum, u,
// v, the labels of the strokes, the last face's stage times and the distance
// of the face's curves to the drawing.
Json session_json(const engine::Session& s, double replay_ms);

// `head` followed by the members of session_json (the output of `session
// replay|check --json` and `infer SESSION.json --json`).
Json session_json(Json head, const engine::Session& s, double replay_ms);

inline bool is_session_file(const std::string& path) {
  return path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0;
}

// `sketch2face infer SESSION.json -o FACE.obj|ply|glb|gltf [--model DIR] [--json]`.
int infer_session(int argc, char** argv);

}  // namespace s2f::cli
