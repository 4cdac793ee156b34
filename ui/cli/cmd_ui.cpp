// sketch2face ui: the desktop app (ui/desktop/), or a clear word that this
// build has none (S2F_GUI off: GLFW, OpenGL or Dear ImGui were not found).
#include <cstdio>
#include <filesystem>
#include <string>

#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#if S2F_HAVE_GUI
#include "engine/model_folder.h"
#include "engine/reference_image.h"
#include "ui/desktop/ui_main.h"
#endif

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face ui [--model DIR] [--open SESSION.json] [--reference PICTURE]\n"
    "                      [--kiosk [--idle-reset S] [--export-dir DIR]]\n"
    "                      [--record EVENTS.json | --replay EVENTS.json [--hold]] [--screenshot OUT.png] [--layout OUT.json]\n"
    "                      [--save-session OUT.json] [--export FACE.obj|ply|glb|gltf] [--frame-stats]\n"
    "                      [--autosave FILE | --no-autosave] [--no-live] [--size WxH] [--ui-scale F] [--timeout S]\n"
    "  Opens the sketching window: the canvas and the 3D face side by side (Tab: one of them full size),\n"
    "  the three modes and their tools; F1 lists every shortcut. Needs a display (xvfb-run works).\n"
    "  --kiosk           full screen, large controls, no file menu, cannot be quit; back to a blank\n"
    "                    canvas after --idle-reset seconds (90) without input; exports, when\n"
    "                    --export-dir is given, go there only\n"
    "  --reference PICTURE  a photo or drawing (.png, .jpg) shown under the strokes to trace (Ctrl+I in\n"
    "                    the window; Ctrl+drag moves it, Ctrl+wheel scales it, V hides it); the face is\n"
    "                    read from the strokes only, never from the picture\n"
    "  --record FILE     writes every input event of the run (docs/system.md, \"The desktop app\")\n"
    "  --replay FILE     drives the window by a recording instead of the mouse and keyboard, waiting for\n"
    "                    the engine between events, then ends: --screenshot, --layout (the window's\n"
    "                    rectangles and state as JSON), --save-session and --export write what it made\n"
    "  --layout, --save-session and --export are written when the window closes (with --replay: when the\n"
    "                    replay ends); --screenshot only with --replay. With --record and no --replay the\n"
    "                    app prints `sketch2face ui: ready` once the engine has loaded and the canvas takes strokes\n"
    "  --hold            after the replay the window stays open for the mouse and keyboard (the screenshot\n"
    "                    is taken when the replay ends, the other files when the window closes)\n"
    "  --frame-stats     prints frame times at the end, one line of key=value pairs: every frame's median,\n"
    "                    p99 and max, the start-up frames' max (until the engine is loaded and its first\n"
    "                    face drawn) and the frames' while the engine ran commands\n"
    "  --autosave FILE   rewritten after every operation (default $XDG_STATE_HOME or\n"
    "                    ~/.local/state/sketch2face/autosave.json; none in replays unless given); a file\n"
    "                    left by a session that was not closed is offered for recovery at the next start\n"
    "  --ui-scale F      controls and text F times their size (0.5 to 4; default: the monitor's content\n"
    "                    scale, 2 on a 4K screen set to 200%)\n"
    "  Exit 0; 1: no display, or (replay) the engine did not load; 2: bad command line; 3: a recording\n"
    "  that does not parse, or a --reference picture that does not read.\n";

}  // namespace

int cmd_ui(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1,
                  {"--model", "--open", "--reference", "--idle-reset", "--export-dir", "--record", "--replay", "--screenshot", "--layout",
                   "--save-session", "--export", "--autosave", "--size", "--timeout", "--ui-scale"},
                  {"--kiosk", "--frame-stats", "--hold", "--no-autosave", "--no-live", "--help"}, a, error, 0))
    return fail("ui", error, kExitUsage);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
#if !S2F_HAVE_GUI
  return fail("ui", "this build has no desktop app (configured with S2F_GUI=OFF: GLFW 3.3, OpenGL or Dear ImGui "
                    "were not found); the headless commands (session, infer, demo) work without it");
#else
  desktop::UiOptions o;
  o.app.kiosk = a.has("--kiosk");
  o.app.live = !a.has("--no-live");
  if (a.values.count("--idle-reset")) {
    double s = 0;
    if (!parse_float("--idle-reset", a.get("--idle-reset"), s, error)) return fail("ui", error, kExitUsage);
    if (s < 1 || s > 86400) return fail("ui", "--idle-reset must be 1 to 86400 seconds", kExitUsage);
    o.app.idle_reset_s = s;
  }
  if (!o.app.kiosk && (a.values.count("--idle-reset") || a.values.count("--export-dir")))
    return fail("ui", "--idle-reset and --export-dir are kiosk settings (add --kiosk)", kExitUsage);
  o.app.export_dir = a.get("--export-dir");
  if (!o.app.export_dir.empty() && !output_folder_writable(o.app.export_dir, error)) return fail("ui", error, kExitUsage);
  if (!o.app.export_dir.empty()) std::filesystem::create_directories(o.app.export_dir);
  o.model_dir = engine::model_folder(a.get("--model"));
  o.weights_dir = engine::weights_folder();
  o.open_path = a.get("--open");
  o.reference_path = a.get("--reference");
  if (!o.reference_path.empty()) {
    if (o.app.kiosk) return fail("ui", "--reference is not offered in kiosk mode", kExitUsage);
    // Read here, so a bad file stops before the window opens.
    if (!engine::reference_image_read(o.reference_path, o.reference, error)) return fail("ui", error, kExitBadInput);
  }
  o.record_path = a.get("--record");
  o.replay_path = a.get("--replay");
  if (!o.record_path.empty() && !o.replay_path.empty()) return fail("ui", "give --record or --replay, not both", kExitUsage);
  o.screenshot_path = a.get("--screenshot");
  o.layout_path = a.get("--layout");
  o.save_session_path = a.get("--save-session");
  o.export_path = a.get("--export");
  for (const std::string& p : {o.screenshot_path, o.layout_path, o.save_session_path, o.export_path, o.record_path})
    if (!p.empty() && !output_writable(p, error)) return fail("ui", error, kExitUsage);
  if (o.replay_path.empty() && !o.screenshot_path.empty())
    return fail("ui", "--screenshot is written at the end of a --replay (F12 saves one by hand)", kExitUsage);
  o.frame_stats = a.has("--frame-stats");
  o.hold = a.has("--hold");
  if (o.hold && o.replay_path.empty()) return fail("ui", "--hold keeps the window open after a --replay (add one)", kExitUsage);
  if (a.values.count("--size")) {
    // Two integers each checked in range (sscanf's %d would overflow on a long one).
    const std::string s = a.get("--size");
    const size_t x = s.find('x');
    long w = 0, h = 0;
    std::string why;
    if (x == std::string::npos || !parse_int("--size", s.substr(0, x), w, why, 640, 8192) ||
        !parse_int("--size", s.substr(x + 1), h, why, 480, 8192))
      return fail("ui", "--size must be WxH, 640x480 to 8192x8192, got '" + s + "'", kExitUsage);
    o.width = int(w), o.height = int(h);
  }
  if (a.values.count("--ui-scale")) {
    double f = 0;
    if (!parse_float("--ui-scale", a.get("--ui-scale"), f, error)) return fail("ui", error, kExitUsage);
    if (f < 0.5 || f > 4) return fail("ui", "--ui-scale must be 0.5 to 4", kExitUsage);
    o.app.ui_scale = float(f);
  }
  if (a.values.count("--timeout")) {
    long t = 0;
    if (!parse_int("--timeout", a.get("--timeout"), t, error, 1, 86400)) return fail("ui", error, kExitUsage);
    o.replay_timeout_s = double(t);
  }
  if (a.has("--no-autosave") && a.values.count("--autosave")) return fail("ui", "give --autosave or --no-autosave", kExitUsage);
  if (a.values.count("--autosave")) o.autosave_path = a.get("--autosave");
  else if (!a.has("--no-autosave") && o.replay_path.empty()) o.autosave_path = desktop::default_autosave_path();
  if (!o.autosave_path.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(o.autosave_path).parent_path(), ec);
  }
  return desktop::ui_run(o);
#endif
}

}  // namespace s2f::cli
