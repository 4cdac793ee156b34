// Checks what a `sketch2face ui --replay` run left behind against the
// recording's NAME.expect.json (tests/ui/desktop/make_recordings.py):
// the screenshot (the face drawn in the 3D pane, ink at the strokes' places on
// the canvas, the mode chip in the mode's colour, a blank canvas and the hint
// after a kiosk reset), the layout file (mode, counts, gesture, message) and
// the session file the app saved (its operations are the recorded strokes,
// exactly, and its checksum is the face the window showed), the ink's width
// where a pen pressed lightly and hard, and lines the app printed.
//   check_window EXPECT.json LAYOUT.json SHOT.png [SESSION.json] [--dir D] [--export-dir D] [--stdout F]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "engine/pictures.h"

using nlohmann::json;

namespace {

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

json read_json(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  json j = json::parse(ss.str(), nullptr, false);
  if (j.is_discarded()) std::fprintf(stderr, "check_window: %s is not JSON\n", path.c_str()), std::exit(2);
  return j;
}

struct Box {
  double x, y, w, h;
};
Box box(const json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>(), a[3].get<double>()}; }

bool near_colour(const uint8_t* p, int r, int g, int b, int tol) {
  return std::abs(p[0] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - b) <= tol;
}

// Fraction of the pixels in `b` (shrunk by `inset`) for which `f` holds.
template <class F>
double fraction(const s2f::engine::Image& img, const Box& b, int inset, F f) {
  long n = 0, hit = 0;
  for (int y = int(b.y) + inset; y < int(b.y + b.h) - inset; ++y)
    for (int x = int(b.x) + inset; x < int(b.x + b.w) - inset; ++x) {
      if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
      ++n, hit += f(img.at(x, y)) ? 1 : 0;
    }
  return n ? double(hit) / double(n) : 0;
}

bool file_size_over(const std::string& p, long bytes) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && st.st_size > bytes;
}

const int kPaper[3] = {252, 252, 248};

double luminance(const uint8_t* p) { return (p[0] + p[1] + p[2]) / 3.0; }

// The width of the ink crossing column x near row y (window pixels), for a
// line running across: the column's darkness summed over +-10 rows, in units
// of its darkest pixel's (anti-aliased edges count by their coverage).
double ink_width_at(const s2f::engine::Image& img, int x, int y) {
  const double paper = (kPaper[0] + kPaper[1] + kPaper[2]) / 3.0;
  double darkest = paper, sum = 0;
  for (int r = y - 10; r <= y + 10; ++r) darkest = std::min(darkest, luminance(img.at(x, r)));
  if (paper - darkest < 60) return 0;  // no ink here
  for (int r = y - 10; r <= y + 10; ++r) sum += std::max(0.0, paper - luminance(img.at(x, r))) / (paper - darkest);
  return sum;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) return std::fprintf(stderr, "usage: check_window EXPECT.json LAYOUT.json SHOT.png [SESSION.json] [--dir D] [--export-dir D]\n"), 2;
  std::string session_path, dir = ".", export_dir, stdout_path;
  for (int k = 4; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--dir" && k + 1 < argc) dir = argv[++k];
    else if (a == "--stdout" && k + 1 < argc) stdout_path = argv[++k];
    else if (a == "--export-dir" && k + 1 < argc) export_dir = argv[++k];
    else session_path = a;
  }
  const json ex = read_json(argv[1]), lay = read_json(argv[2]);
  s2f::engine::Image img;
  std::string error;
  if (!s2f::engine::read_image(argv[3], 3, img, error)) return std::fprintf(stderr, "check_window: %s\n", error.c_str()), 2;
  check(img.width == lay["window"][0].get<int>() && img.height == lay["window"][1].get<int>(), "screenshot is the window's size");

  // The layout the recording was made for.
  const Box canvas = box(lay["canvas"]);
  const Box want_canvas = box(ex["canvas"]);
  check(canvas.x == want_canvas.x && canvas.y == want_canvas.y && canvas.w == want_canvas.w &&
            lay["canvas_scale"].get<double>() == ex["canvas_scale"].get<double>(),
        "canvas where the recording expects it");
  check(lay["kiosk"] == ex["kiosk"], "kiosk mode as expected");

  // Mode: the layout's, and the status line's chip in its colour.
  const std::string mode = ex["mode"];
  check(lay["mode"] == mode, "mode is " + mode + " (layout says " + lay["mode"].get<std::string>() + ")");
  const int colours[3][3] = {{46, 160, 67}, {40, 100, 220}, {230, 130, 20}};
  const int* mc = colours[mode == "initial" ? 0 : mode == "follow_up" ? 1 : 2];
  const double chip = fraction(img, box(lay["controls"]["mode_chip"]), 3, [&](const uint8_t* p) { return near_colour(p, mc[0], mc[1], mc[2], 12); });
  check(chip > 0.5, "mode chip in the mode's colour (" + std::to_string(chip) + " of its pixels)");

  // The face: the 3D pane is mostly not background, and shaded (not one flat colour).
  if (ex.value("face", false)) {
    const Box v = box(lay["view3d"]);
    const double face = fraction(img, v, 2, [](const uint8_t* p) { return !near_colour(p, 41, 43, 51, 20); });
    check(face > 0.15, "face drawn in the 3D pane (" + std::to_string(face) + " of its pixels)");
    double s = 0, s2 = 0;
    long n = 0;
    for (int y = int(v.y); y < int(v.y + v.h); y += 3)
      for (int x = int(v.x); x < int(v.x + v.w); x += 3) {
        const uint8_t* p = img.at(x, y);
        if (near_colour(p, 41, 43, 51, 20)) continue;
        const double l = (p[0] + p[1] + p[2]) / 3.0;
        s += l, s2 += l * l, ++n;
      }
    const double sd = n ? std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n))) : 0;
    check(sd > 8, "face is shaded (luminance s.d. " + std::to_string(sd) + ")");
  }

  // Ink at the strokes' places.
  const double scale = lay["canvas_scale"].get<double>();
  if (ex.contains("ink")) {
    int found = 0;
    for (const auto& p : ex["ink"]) {
      const int cx = int(std::lround(canvas.x + scale * p[0].get<double>())), cy = int(std::lround(canvas.y + scale * p[1].get<double>()));
      bool ink = false;
      for (int dy = -4; dy <= 4 && !ink; ++dy)
        for (int dx = -4; dx <= 4 && !ink; ++dx) {
          const int x = cx + dx, y = cy + dy;
          if (x >= 0 && y >= 0 && x < img.width && y < img.height) ink = !near_colour(img.at(x, y), kPaper[0], kPaper[1], kPaper[2], 60);
        }
      found += ink;
    }
    check(found == int(ex["ink"].size()), "ink at " + std::to_string(found) + " of " + std::to_string(ex["ink"].size()) + " stroke places");
  }
  // Pen pressure: the ink is (0.5 + p) line widths wide (ui/desktop/tools.h,
  // ink_width_factor); measured where the pen pressed lightly and hard.
  if (ex.contains("ink_width")) {
    const double line = lay["line_width"].get<double>();
    std::vector<double> got, want;
    for (const auto& w : ex["ink_width"]) {
      const double px = w["at"][0].get<double>(), py = w["at"][1].get<double>(), p = w["pressure"].get<double>();
      got.push_back(ink_width_at(img, int(std::lround(canvas.x + scale * px)), int(std::lround(canvas.y + scale * py))));
      want.push_back(line * (0.5 + p));
      char b[160];
      std::snprintf(b, sizeof b, "ink at (%.1f, %.1f), pressure %.3f: %.2f px wide (the mapping says %.2f)", px, py, p,
                    got.back(), want.back());
      check(got.back() > 0 && std::abs(got.back() - want.back()) < 1.0, b);
    }
    for (size_t k = 1; k < got.size(); ++k)
      if (want[k] > want[k - 1] + 1)
        check(got[k] > got[k - 1] + 0.5 * (want[k] - want[k - 1]), "ink thicker where the pen pressed harder");
  }
  if (ex.contains("canvas_colour")) {
    // A picture to trace: its colour through the paper at canvas points (one window pixel each, and its 4 neighbours).
    for (const auto& c : ex["canvas_colour"]) {
      const double px = c["at"][0], py = c["at"][1];
      const int wx = int(std::lround(canvas.x + scale * px)), wy = int(std::lround(canvas.y + scale * py));
      const int r = c["rgb"][0], g = c["rgb"][1], b = c["rgb"][2];
      static const int off[5][2] = {{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      int near = 0;
      for (const auto& o : off) near += near_colour(img.at(wx + o[0], wy + o[1]), r, g, b, 14);
      const uint8_t* q = img.at(wx, wy);
      char msg[160];
      std::snprintf(msg, sizeof msg, "canvas (%.0f, %.0f) shows %d %d %d (want %d %d %d)", px, py, q[0], q[1], q[2], r, g, b);
      check(near == 5, msg);
    }
  }
  if (ex.value("blank", false)) {
    const json& c = lay["controls"];
    const Box hint = c.contains("hint") ? box(c["hint"]) : Box{0, 0, 0, 0};
    long inked = 0;
    for (int y = int(canvas.y) + 2; y < int(canvas.y + canvas.h) - 2; ++y)
      for (int x = int(canvas.x) + 2; x < int(canvas.x + canvas.w) - 2; ++x) {
        if (x >= hint.x - 2 && x < hint.x + hint.w + 2 && y >= hint.y - 2 && y < hint.y + hint.h + 2) continue;
        if (y < canvas.y + 60) continue;  // the mode title and gesture banner sit at the top
        // Ink is dark; the initial mode's guide (the template's curves, faint blue-grey over the paper) is not.
        const uint8_t* q = img.at(x, y);
        inked += !near_colour(q, kPaper[0], kPaper[1], kPaper[2], 30) && 0.299 * q[0] + 0.587 * q[1] + 0.114 * q[2] < 185;
      }
    check(inked < 50, "canvas blank outside the hint (" + std::to_string(inked) + " ink pixels)");
  }
  if (ex.value("hint", false)) {
    const bool has = lay["controls"].contains("hint");
    double grey = 0;
    if (has) grey = fraction(img, box(lay["controls"]["hint"]), 0, [](const uint8_t* p) { return near_colour(p, 120, 120, 130, 40); });
    check(has && grey > 0.02, "kiosk hint shown on the canvas");
  }
  if (ex.contains("strokes")) check(lay["strokes"] == ex["strokes"], "strokes on the canvas: " + lay["strokes"].dump());
  if (ex.contains("gesture")) {
    check(lay["gesture"] == ex["gesture"], "recognised gesture " + lay["gesture"].dump());
    const bool banner = lay["controls"].contains("gesture_banner");
    double orange = 0;
    if (banner) orange = fraction(img, box(lay["controls"]["gesture_banner"]), 3, [](const uint8_t* p) { return near_colour(p, 230, 130, 20, 30); });
    check(banner && orange > 0.3, "gesture shown on the canvas");
  }
  if (ex.value("marked_handles", false)) check(lay["marked_handles"].get<int>() > 0, "marked handles: " + lay["marked_handles"].dump());
  if (ex.contains("message_contains"))
    check(lay["message"].get<std::string>().find(ex["message_contains"].get<std::string>()) != std::string::npos,
          "message: " + lay["message"].get<std::string>());
  if (ex.contains("kiosk_resets")) check(lay["kiosk_resets"] == ex["kiosk_resets"], "kiosk resets: " + lay["kiosk_resets"].dump());
  if (ex.contains("files"))
    for (const auto& f : ex["files"]) check(file_size_over(dir + "/" + f.get<std::string>(), 100), "wrote " + f.get<std::string>());
  if (ex.contains("export_dir_files"))
    for (const auto& f : ex["export_dir_files"])
      check(file_size_over(export_dir + "/" + f.get<std::string>(), 100), "kiosk export " + f.get<std::string>());

  if (ex.contains("stdout_contains")) {
    const std::string out = stdout_path.empty() ? "" : read_text(stdout_path);
    for (const auto& line : ex["stdout_contains"])
      check(out.find(line.get<std::string>()) != std::string::npos, "the app printed \"" + line.get<std::string>() + "\"");
  }

  // The session the app saved: the recorded operations, exactly, and the face shown.
  if (!session_path.empty()) {
    const json s = read_json(session_path);
    check(s["mesh_hash"] == lay["mesh_hash"], "saved session's checksum is the face the window showed");
    const json& got = s["ops"];
    const json& want = ex["ops"];
    bool same = got.size() == want.size();
    std::string why = same ? "" : "count " + std::to_string(got.size()) + " vs " + std::to_string(want.size());
    for (size_t k = 0; same && k < want.size(); ++k) {
      for (const auto& [key, value] : want[k].items()) {
        if (!got[k].contains(key) || got[k][key] != value) {
          same = false, why = "op " + std::to_string(k) + " field " + key;
          break;
        }
      }
    }
    check(same, "the session received the recorded operations" + (why.empty() ? "" : " (" + why + ")"));
  }
  std::printf("%s\n", failures ? "check_window: FAILED" : "check_window: all checks hold");
  return failures ? 1 : 0;
}
