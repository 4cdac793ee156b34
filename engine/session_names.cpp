// The names session.h gives modes and operations (what session files
// spell), apart from session.cpp so the session-file fuzzer links them alone.
#include "engine/session.h"

namespace s2f::engine {

const char* session_mode_name(SessionMode m) {
  switch (m) {
    case SessionMode::initial: return "initial";
    case SessionMode::follow_up: return "follow_up";
    case SessionMode::refine: return "refine";
  }
  return "unknown";
}

bool session_mode_parse(const std::string& name, SessionMode& m) {
  for (SessionMode k : {SessionMode::initial, SessionMode::follow_up, SessionMode::refine})
    if (name == session_mode_name(k)) {
      m = k;
      return true;
    }
  return false;
}

const char* session_op_name(SessionOpKind k) {
  switch (k) {
    case SessionOpKind::stroke: return "stroke";
    case SessionOpKind::erase: return "erase";
    case SessionOpKind::erase_stroke: return "erase_stroke";
    case SessionOpKind::mode: return "mode";
    case SessionOpKind::view: return "view";
    case SessionOpKind::gesture: return "gesture";
    case SessionOpKind::brush: return "brush";
    case SessionOpKind::lasso: return "lasso";
    case SessionOpKind::bulge: return "bulge";
    case SessionOpKind::undo: return "undo";
    case SessionOpKind::redo: return "redo";
    case SessionOpKind::clear: return "clear";
  }
  return "unknown";
}

}  // namespace s2f::engine
