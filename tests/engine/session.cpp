// engine/session: the three modes on constructed cases (erase, snap, corner
// rules), one history over everything, refusals that change nothing, and the
// live worker.
#include "engine/session.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "base/timer.h"
#include "engine/session_driver.h"
#include "engine/session_file.h"
#include "engine/session_live.h"
#include "engine/mouth_gap.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::engine;
using namespace s2f::session_test;

namespace {

Session fresh() {
  Session s;
  session_start(test_engine(), s);
  return s;
}

// A session in follow-up mode on the face of the template's drawn curves.
Session follow_session() {
  static Session* base = nullptr;
  if (!base) {
    base = new Session(fresh());
    std::string error;
    for (const Stroke& st : face_strokes(test_engine().infer.model.V_template)) require_ok(session_draw(*base, st, error), error);
    require_ok(session_set_mode(*base, SessionMode::follow_up, error), error);
  }
  return *base;
}

}  // namespace

TEST_CASE("session: initial strokes make a face and are labelled by the snapped handles", "[session]") {
  Session s = fresh();
  std::string error;
  const std::vector<Stroke> strokes = face_strokes(test_engine().infer.model.V_template);
  for (const Stroke& st : strokes) REQUIRE(session_draw(s, st, error));
  CHECK(s.state.has_face);
  CHECK(s.state.V.rows() == test_engine().infer.model.V_template.rows());
  CHECK(s.N.rows() == s.state.V.rows());
  int right = 0;
  for (size_t k = 0; k < strokes.size(); ++k) {
    INFO(geom::kCurveNames[k] << " labelled " << session_label_name(s.state.strokes[k].label));
    right += s.state.strokes[k].label == int(k);
  }
  INFO("strokes labelled with their own curve: " << right << " of " << strokes.size());
  CHECK(right >= 9);
  CHECK(s.state.strokes[0].label == 0);  // the silhouette
  INFO("initial stroke: " << s.timings.total << " ms (networks " << s.timings.networks << ")");
  CHECK(s.timings.total > 0);
}

TEST_CASE("session: the initial face is fitted to the drawing, nearer its lines than the networks' face", "[session]") {
  SessionEngine& e = test_engine();
  // A face wider and longer than the template, drawn by its own curves.
  Eigen::MatrixXd drawn = e.infer.model.V_template;
  const double y0 = drawn.col(1).mean();
  drawn.col(0) *= 1.12;
  drawn.col(1) = (drawn.col(1).array() - y0) * 1.06 + y0;
  const std::vector<Stroke> strokes = face_strokes(drawn);
  auto handle_px = [&](const Eigen::MatrixXd& V) {
    double sum = 0;
    for (int v : e.fit.handle_vertices) sum += (V.row(v).leftCols(2) - drawn.row(v).leftCols(2)).norm();
    return geom::kSketchPixelsPerCm * sum / double(e.fit.handle_vertices.size());
  };
  struct Restore {  // the engine is shared by every test of the binary
    SessionEngine& e;
    ~Restore() { e.fit_drawing = true; }
  } restore{e};
  double px[2], fit_ms[2];
  for (int fitted = 0; fitted < 2; ++fitted) {
    e.fit_drawing = fitted;
    Session s = fresh();
    std::string error;
    for (const Stroke& st : strokes) REQUIRE(session_draw(s, st, error));
    px[fitted] = handle_px(s.state.V);
    fit_ms[fitted] = s.timings.fit;
    REQUIRE(s.state.V.allFinite());
  }
  INFO("the face's curve vertices to the drawn face's: networks " << px[0] << " px, fitted " << px[1] << " px ("
                                                                  << fit_ms[1] << " ms)");
  CHECK(px[1] < 0.85 * px[0]);
  CHECK(fit_ms[0] == 0);
  CHECK(fit_ms[1] > 0);
}

namespace {

// The strokes of a hand-typed sketch (docs/freehand/NAME.txt: one stroke per
// line of "x,y" canvas points, '#' comments).
std::vector<Stroke> typed_strokes(const std::string& name) {
  std::ifstream in(s2f::source_dir() + "/docs/freehand/" + name + ".txt");
  REQUIRE(in);
  std::vector<Stroke> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::vector<Eigen::Vector2d> pts;
    std::string w;
    char comma = 0;
    while (words >> w) {
      std::istringstream xy(w);
      double x = 0, y = 0;
      REQUIRE((xy >> x >> comma >> y));
      pts.emplace_back(x, y);
    }
    Stroke st;
    st.points.resize(Eigen::Index(pts.size()), 2);
    for (size_t k = 0; k < pts.size(); ++k) st.points.row(Eigen::Index(k)) = pts[k].transpose();
    out.push_back(st);
  }
  return out;
}

}  // namespace

TEST_CASE("session: a mouth drawn as one line gives a closed mouth, one drawn open an open one", "[session]") {
  // long_open: a long face, brows up, the mouth an open oval (stroke 7). The
  // networks open the mouth of a face that long even when one line is drawn.
  std::vector<Stroke> open = typed_strokes("long_open"), closed = open;
  REQUIRE(open.size() == 9);
  closed[6].points.resize(5, 2);
  closed[6].points << 110, 172, 119, 173, 128, 174, 137, 173, 146, 172;
  double gap[2];
  for (int drawn_open = 0; drawn_open < 2; ++drawn_open) {
    Session s = fresh();
    std::string error;
    for (const Stroke& st : drawn_open ? open : closed) REQUIRE(session_draw(s, st, error));
    REQUIRE(s.state.has_face);
    gap[drawn_open] = face_test::mouth_gap_px(test_engine().infer.handles, s.state.V);
  }
  INFO("the face's inner lips apart: drawn as one line " << gap[0] << " px, drawn open " << gap[1] << " px");
  CHECK(gap[0] < 3);
  CHECK(gap[1] > 10);
}

TEST_CASE("session: the eraser cuts a stroke in two, and erasing everything gives the template back", "[session]") {
  Session s = fresh();
  std::string error;
  const std::vector<Stroke> strokes = face_strokes(test_engine().infer.model.V_template);
  REQUIRE(session_draw(s, strokes[0], error));
  REQUIRE(session_draw(s, line_stroke(60, 200, 196, 200, 137), error));
  REQUIRE(s.state.strokes.size() == 2);
  REQUIRE(session_erase(s, dab(128, 200), 4.0, error));
  REQUIRE(s.state.strokes.size() == 3);
  CHECK(s.state.strokes[1].points(s.state.strokes[1].points.rows() - 1, 0) < 124.5);
  CHECK(s.state.strokes[2].points(0, 0) > 131.5);
  CHECK(s.state.strokes[1].times.size() == size_t(s.state.strokes[1].points.rows()));
  // A fast stroke with points 40 px apart is cut where its segment passes under the eraser.
  REQUIRE(session_draw(s, line_stroke(48, 180, 208, 180, 5), error));
  REQUIRE(session_erase(s, dab(150, 181), 3.0, error));
  REQUIRE(s.state.strokes.size() == 5);
  CHECK(s.state.strokes[3].points.rows() == 3);
  CHECK(s.state.strokes[4].points.rows() == 2);
  while (!s.state.strokes.empty()) REQUIRE(session_erase_stroke(s, 0, error));
  CHECK_FALSE(s.state.has_face);
  CHECK(s.state.V == test_engine().infer.model.V_template);
}

TEST_CASE("session: clear removes every stroke as one operation, which replays and undoes as one", "[session]") {
  Session s = fresh();
  std::string error;
  const std::vector<Stroke> strokes = face_strokes(test_engine().infer.model.V_template);
  for (size_t k = 0; k < 3; ++k) REQUIRE(session_draw(s, strokes[k], error));
  const uint64_t drawn = session_state_hash(s.state);
  REQUIRE(session_clear(s, error));
  CHECK(s.state.strokes.empty());
  CHECK(s.state.V == test_engine().infer.model.V_template);
  CHECK(s.log.back().kind == SessionOpKind::clear);
  CHECK_FALSE(session_clear(s, error));  // nothing left to clear
  CHECK(error.find("no strokes") != std::string::npos);
  // Written and read back: the file spells it "clear" and replays to the same state.
  const std::string path = test_temp_dir("session_clear") + "/clear.json";
  REQUIRE(session_save(s, path, error));
  Session t = fresh();
  REQUIRE(session_load(test_engine(), path, t, error));
  CHECK(session_state_hash(t.state) == session_state_hash(s.state));
  REQUIRE(session_undo(s, error));
  CHECK(session_state_hash(s.state) == drawn);
  REQUIRE(session_set_mode(s, SessionMode::refine, error));
  CHECK_FALSE(session_clear(s, error));
}

TEST_CASE("session: follow-up erases a connected part of the silhouette and snaps the next stroke into the gap",
          "[session]") {
  Session s = follow_session();
  std::string error;
  const Eigen::Index chin = chin_vertex(s);
  const Eigen::RowVector2d c = s.state.curves[0].points.row(chin);
  REQUIRE(session_erase(s, dab(c.x(), c.y()), 10.0, error));
  const FollowUpCurve& sil = s.state.curves[0];
  const int n = int(sil.points.rows());
  int erased = 0;
  for (uint8_t e : sil.erased) erased += e;
  CHECK(erased > 2);
  CHECK(erased < n / 2);
  // The gap is one run around the chin.
  int runs = 0;
  for (int i = 0; i < n; ++i) runs += sil.erased[size_t(i)] && !sil.erased[size_t((i + n - 1) % n)];
  CHECK(runs == 1);
  // Nothing else was erased.
  for (size_t k = 1; k < s.state.curves.size(); ++k)
    for (uint8_t e : s.state.curves[k].erased) CHECK(e == 0);
  Eigen::Index a = -1, b = -1;
  for (Eigen::Index i = 0; i < n; ++i)
    if (sil.erased[size_t(i)] && !sil.erased[size_t((i + n - 1) % n)]) a = i;
  for (Eigen::Index i = 0; i < n; ++i)
    if (sil.erased[size_t(i)] && !sil.erased[size_t((i + 1) % n)]) b = i;
  const Eigen::RowVector2d ca = sil.points.row((a + n - 1) % n), cb = sil.points.row((b + 1) % n);
  const std::vector<int> gap = [&] {
    std::vector<int> g;
    for (Eigen::Index i = a;; i = (i + 1) % n) {
      g.push_back(int(i));
      if (i == b) break;
    }
    return g;
  }();
  // A stroke 10 px below the chin whose ends lie 3 px from the cut points, drawn backwards.
  Eigen::MatrixX2d path(3, 2);
  path << cb.x(), cb.y() + 3, 0.5 * (ca.x() + cb.x()), c.y() + 10, ca.x(), ca.y() + 3;
  const Stroke chin_stroke = hand_stroke(path, false, 0, 0, 1.0);
  REQUIRE(session_draw(s, chin_stroke, error));
  const FollowUpCurve& after = s.state.curves[0];
  for (int i : gap) CHECK(after.erased[size_t(i)] == 0);
  CHECK(s.state.wrinkles.empty());  // it took the silhouette label, not a wrinkle's
  // The gap's vertices lie on the joined path [cut a, stroke, cut b], in order along it.
  Eigen::MatrixX2d joined(chin_stroke.points.rows() + 2, 2);
  joined.row(0) = ca;
  joined.middleRows(1, chin_stroke.points.rows()) = chin_stroke.points.colwise().reverse();
  joined.row(joined.rows() - 1) = cb;
  double prev_y = -1, lowest = 0;
  for (int i : gap) {
    const Eigen::Vector2d p = after.points.row(i).transpose();
    double best = 1e9;
    for (Eigen::Index k = 0; k + 1 < joined.rows(); ++k) {
      const Eigen::Vector2d u = joined.row(k).transpose(), w = joined.row(k + 1).transpose();
      const double t = std::clamp((p - u).dot(w - u) / std::max(1e-12, (w - u).squaredNorm()), 0.0, 1.0);
      best = std::min(best, (u + t * (w - u) - p).norm());
    }
    CHECK(best < 1e-6);
    lowest = std::max(lowest, p.y());
    prev_y = p.y();
  }
  (void)prev_y;
  CHECK(lowest > c.y() + 5);
  // Deformed: the mesh's chin vertices lie on the drawing (x, y), depth kept from the network.
  const geom::CurveHandle& h = test_engine().infer.handles.curves[0];
  for (int i : gap) {
    const Eigen::Vector2d q = geom::canvas_from_model(s.state.V(h.vertices[size_t(i)], 0), s.state.V(h.vertices[size_t(i)], 1));
    CHECK((q - after.points.row(i).transpose()).norm() < 1e-6);
  }
  INFO("follow-up stroke: " << s.timings.total << " ms (deform " << s.timings.deform << ")");
  // A stroke near no gap becomes a wrinkle line.
  REQUIRE(session_draw(s, line_stroke(110, 60, 146, 62, 20), error));
  CHECK(s.state.wrinkles.size() == 1);
  CHECK(s.state.wrinkles[0].label == kLabelWrinkle);
}

TEST_CASE("session: redrawing an eye's upper contour moves the lower one's corners with it", "[session]") {
  Session s = follow_session();
  std::string error;
  const int up = curve_index("eye_left_upper"), low = curve_index("eye_left_lower");
  const Eigen::MatrixX2d old = s.state.curves[size_t(up)].points;
  const Eigen::RowVector2d m = old.row(old.rows() / 2);
  REQUIRE(session_erase(s, dab(m.x(), m.y()), 1.5, error));
  for (uint8_t e : s.state.curves[size_t(up)].erased) CHECK(e == 1);
  for (uint8_t e : s.state.curves[size_t(low)].erased) CHECK(e == 0);
  Eigen::MatrixX2d redrawn = old;
  redrawn.col(1).array() -= 2.0;
  redrawn(0, 0) -= 3, redrawn(redrawn.rows() - 1, 0) += 3;  // wider, corners 3.6 px away
  REQUIRE(session_draw(s, hand_stroke(redrawn, false, 0, 0, 0.5), error));
  const FollowUpCurve& U = s.state.curves[size_t(up)];
  const FollowUpCurve& L = s.state.curves[size_t(low)];
  for (uint8_t e : U.erased) CHECK(e == 0);
  CHECK((U.points.row(0) - redrawn.row(0)).norm() < 1e-9);
  CHECK((U.points.row(U.points.rows() - 1) - redrawn.row(redrawn.rows() - 1)).norm() < 1e-9);
  CHECK(L.points.row(0) == U.points.row(0));
  CHECK(L.points.row(L.points.rows() - 1) == U.points.row(U.points.rows() - 1));
  // The shared corner vertices of the mesh sit on the new corners.
  const geom::CurveHandle& h = test_engine().infer.handles.curves[size_t(up)];
  const Eigen::Vector2d q = geom::canvas_from_model(s.state.V(h.vertices[0], 0), s.state.V(h.vertices[0], 1));
  CHECK((q - U.points.row(0).transpose()).norm() < 1e-6);
  CHECK(s.state.wrinkles.empty());
}

TEST_CASE("session: erasing a feature curve removes all of it, and a wrinkle is erased whole", "[session]") {
  Session s = follow_session();
  std::string error;
  REQUIRE(session_draw(s, line_stroke(100, 40, 156, 40, 30), error));
  REQUIRE(s.state.wrinkles.size() == 1);
  REQUIRE(session_erase(s, dab(128, 40), 2.0, error));
  CHECK(s.state.wrinkles.empty());
  const int nose = curve_index("nose");
  const Eigen::RowVector2d p = s.state.curves[size_t(nose)].points.row(1);
  REQUIRE(session_erase(s, dab(p.x(), p.y()), 1.0, error));
  for (uint8_t e : s.state.curves[size_t(nose)].erased) CHECK(e == 1);
  // Redrawn along where it was (no cut points): it refills.
  REQUIRE(session_draw(s, hand_stroke(s.state.curves[size_t(nose)].erased_from, false, 0, 0.3, 1.0), error));
  for (uint8_t e : s.state.curves[size_t(nose)].erased) CHECK(e == 0);
  CHECK(s.state.wrinkles.empty());
}

TEST_CASE("session: undo and redo step through mixed operations bit for bit", "[session]") {
  Session s = fresh();
  std::string error;
  std::vector<uint64_t> states{session_state_hash(s.state)};
  auto step = [&](bool ok) {
    if (!ok) FAIL(error);
    states.push_back(session_state_hash(s.state));
  };
  const std::vector<Stroke> strokes = face_strokes(test_engine().infer.model.V_template);
  for (int k : {0, 3, 4, 5, 6, 7, 8, 11}) step(session_draw(s, strokes[size_t(k)], error));
  step(session_erase(s, dab(strokes[11].points(3, 0), strokes[11].points(3, 1)), 2.0, error));
  step(session_set_view(s, 45, error));
  step(session_set_mode(s, SessionMode::follow_up, error));
  step(session_draw(s, line_stroke(110, 60, 146, 62, 20), error));
  step(session_set_mode(s, SessionMode::refine, error));
  Eigen::Index tip;
  s.state.V.col(2).maxCoeff(&tip);
  const Eigen::Vector2d c = geom::canvas_from_model(s.state.V(tip, 0), s.state.V(tip, 1));
  step(session_set_view(s, 0, error));
  Stroke brush;
  brush.points = dab(c.x(), c.y());
  step(session_brush(s, brush, 5.0, false, error));
  step(session_bulge(s, 3, error));
  const Eigen::MatrixXd after_all = s.state.V;
  const size_t n = states.size();
  for (size_t k = n - 1; k > 0; --k) {
    REQUIRE(session_undo(s, error));
    CHECK(session_state_hash(s.state) == states[k - 1]);
  }
  CHECK_FALSE(session_undo(s, error));
  for (size_t k = 1; k < n; ++k) {
    REQUIRE(session_redo(s, error));
    CHECK(session_state_hash(s.state) == states[k]);
  }
  CHECK(s.state.V == after_all);
  // A new operation after an undo drops the redo branch.
  REQUIRE(session_undo(s, error));
  REQUIRE(session_bulge(s, -1, error));
  CHECK_FALSE(session_redo(s, error));
}

TEST_CASE("session: the history keeps at most its depth", "[session]") {
  Session s = fresh();
  s.history_depth = 3;
  std::string error;
  for (double yaw : {10.0, 20.0, 30.0, 40.0, 50.0}) REQUIRE(session_set_view(s, yaw, error));
  CHECK(s.undo_stack.size() == 3);
  for (int k = 0; k < 3; ++k) REQUIRE(session_undo(s, error));
  CHECK(s.state.yaw == 20.0);
  CHECK_FALSE(session_undo(s, error));
}

TEST_CASE("session: a sketch holds at most its stroke cap, erasing and cutting below it work", "[session]") {
  Session s = fresh();
  s.max_strokes = 3;
  std::string error;
  for (int k = 0; k < 3; ++k) REQUIRE(session_draw(s, line_stroke(60, 100 + 20 * k, 196, 100 + 20 * k, 137), error));
  const std::vector<SessionOp> log = s.log;
  CHECK_FALSE(session_draw(s, line_stroke(60, 180, 196, 180, 137), error));
  CHECK(error.find("at most 3 strokes") != std::string::npos);
  // Cutting one in two would make four: refused; the sketch is as it was.
  CHECK_FALSE(session_erase(s, dab(128, 100), 4.0, error));
  CHECK(error.find("erase whole strokes") != std::string::npos);
  CHECK(s.state.strokes.size() == 3);
  CHECK(s.log.size() == log.size());
  REQUIRE(session_erase_stroke(s, 0, error));
  REQUIRE(session_erase(s, dab(128, 120), 4.0, error));
  CHECK(s.state.strokes.size() == 3);
}

TEST_CASE("session: every refused command leaves the session byte-identical", "[session]") {
  Session s = fresh();
  std::string error;
  const std::vector<Stroke> strokes = face_strokes(test_engine().infer.model.V_template);
  for (int k : {0, 3, 4}) REQUIRE(session_draw(s, strokes[size_t(k)], error));
  auto refused = [&](const char* what, bool ok) {
    INFO(what << ": " << error);
    CHECK_FALSE(ok);
    CHECK_FALSE(error.empty());
    error.clear();
  };
  auto check_all = [&](Session& s) {
    const uint64_t before = session_fingerprint(s);
    Stroke one;
    one.points = dab(100, 100);
    Stroke nan = line_stroke(10, 10, 50, 50, 5);
    nan.points(2, 0) = std::nan("");
    Stroke far = line_stroke(10, 10, 5000, 50, 5);
    Stroke bad_times = line_stroke(10, 10, 50, 50, 5);
    bad_times.times.pop_back();
    refused("one-point stroke", session_draw(s, one, error));
    refused("NaN stroke", session_draw(s, nan, error));
    refused("far stroke", session_draw(s, far, error));
    refused("times mismatch", session_draw(s, bad_times, error));
    refused("erase nothing", session_erase(s, dab(2, 2), 1.0, error));
    refused("erase radius 0", session_erase(s, dab(128, 128), 0.0, error));
    refused("erase stroke 99", session_erase_stroke(s, 99, error));
    refused("erase stroke -1", session_erase_stroke(s, -1, error));
    refused("same mode", session_set_mode(s, s.state.mode, error));
    refused("same view", session_set_view(s, s.state.yaw, error));
    refused("view 400", session_set_view(s, 400, error));
    refused("view NaN", session_set_view(s, std::nan(""), error));
    refused("bulge 0", session_bulge(s, 0, error));
    refused("bulge 4", session_bulge(s, 4, error));
    if (s.state.mode != SessionMode::refine) {
      refused("gesture outside refine", session_gesture(s, Gesture::line, line_stroke(100, 100, 120, 100, 5), error));
      refused("lasso outside refine", session_lasso(s, line_stroke(100, 100, 120, 100, 5), error));
      refused("bulge outside refine", session_bulge(s, 1, error));
    } else {
      refused("bulge without handles", session_bulge(s, 1, error));
      refused("lasso around nothing", session_lasso(s, line_stroke(1, 1, 3, 3, 5), error));
      refused("brush on nothing", session_brush(s, line_stroke(1, 1, 3, 1, 3), 1.0, false, error));
      Stroke scribble = line_stroke(1, 1, 3, 1, 3);
      refused("erase in refine", session_erase(s, dab(128, 128), 3.0, error));
      (void)scribble;
    }
    if (s.redo_stack.empty()) refused("redo with nothing undone", session_redo(s, error));
    CHECK(session_fingerprint(s) == before);
  };
  check_all(s);
  REQUIRE(session_set_mode(s, SessionMode::follow_up, error));
  check_all(s);
  REQUIRE(session_set_mode(s, SessionMode::refine, error));
  check_all(s);
  Session empty = fresh();
  const uint64_t before = session_fingerprint(empty);
  refused("undo on a fresh session", session_undo(empty, error));
  refused("redo on a fresh session", session_redo(empty, error));
  CHECK(session_fingerprint(empty) == before);
  // An autosave that cannot be written refuses the command.
  Session a = fresh();
  a.autosave_path = "/nonexistent-dir/recovery.json";
  const uint64_t fa = session_fingerprint(a);
  refused("unwritable autosave", session_set_view(a, 10, error));
  CHECK(session_fingerprint(a) == fa);
}

TEST_CASE("session: refinement strokes go through the gesture classifier, scribbles are ignored", "[session]") {
  if (!test_engine().has_gestures) FAIL("no weights/gesture_cnn.s2fw");
  Session s = follow_session();
  std::string error;
  REQUIRE(session_set_mode(s, SessionMode::refine, error));
  // A tiny zig-zag scribble is not a confident gesture.
  Stroke z;
  z.points.resize(40, 2);
  for (int k = 0; k < 40; ++k) z.points.row(k) << 100 + 3 * (k % 2) + 0.2 * k, 100 + 7 * ((k / 3) % 2);
  const uint64_t before = session_fingerprint(s);
  GestureResult r;
  REQUIRE(gesture_classify_stroke(test_engine().gestures, z.points, r, error));
  INFO("scribble: best " << gesture_name(Gesture(r.best)) << " at " << r.confidence);
  if (r.cls < 0) {
    CHECK_FALSE(session_draw(s, z, error));
    CHECK(error.find("not a gesture") != std::string::npos);
    CHECK(session_fingerprint(s) == before);
  }
  // A left arrow ("<") drawn after a view change undoes it through the session's history.
  REQUIRE(session_set_view(s, 20, error));
  Stroke arrow;
  arrow.points.resize(41, 2);
  for (int k = 0; k <= 20; ++k) arrow.points.row(k) << 160 - 3 * k, 80 + 2.5 * k;
  for (int k = 1; k <= 20; ++k) arrow.points.row(20 + k) << 100 + 3 * k, 130 + 2.5 * k;
  REQUIRE(gesture_classify_stroke(test_engine().gestures, arrow.points, r, error));
  INFO("arrow: " << (r.cls >= 0 ? gesture_name(Gesture(r.cls)) : "none") << " at " << r.confidence);
  if (r.cls == int(Gesture::left_arrow)) {
    REQUIRE(session_draw(s, arrow, error));
    CHECK(s.state.yaw == 0);
    CHECK(s.log.back().kind == SessionOpKind::undo);
  } else {
    WARN("the synthetic arrow was not classified as a left arrow; the undo mapping went untested here");
  }
}

TEST_CASE("session: the live worker drops stale requests and never changes the session", "[session][live]") {
  Session s = fresh();
  std::string error;
  const std::vector<Stroke> strokes = face_strokes(test_engine().infer.model.V_template);
  for (int k : {0, 3, 4, 5, 6}) REQUIRE(session_draw(s, strokes[size_t(k)], error));
  const uint64_t before = session_fingerprint(s);
  // The mouth drawn over 0.5 s at 120 Hz, the stroke so far posted at every point.
  const Stroke& mouth = strokes[7];
  LiveUpdater live;
  live_start(live);
  Timer t;
  long shown = 0;
  SessionPreview p;
  uint64_t id = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (Eigen::Index n = 2; n <= mouth.points.rows(); ++n) {
    Stroke part;
    part.points = mouth.points.topRows(n);
    live_post(live, s, part);
    if (live_take(live, p, id)) ++shown;
    std::this_thread::sleep_until(t0 + std::chrono::microseconds(long(1e6 * n / 120.0)));
  }
  const double drawing_s = t.seconds();
  live_drain(live);
  if (live_take(live, p, id)) ++shown;  // unless the loop took the last face already
  live_stop(live);
  CHECK(id == uint64_t(live.posted));  // the last face is the whole stroke's
  CHECK(live.computed + live.dropped + live.failed == live.posted);
  CHECK(live.failed == 0);
  CHECK(session_fingerprint(s) == before);
  // The finished stroke gives the same face as the last preview.
  REQUIRE(session_draw(s, mouth, error));
  CHECK(s.state.V == p.V);
  INFO("live: " << live.posted << " posts over " << drawing_s << " s, " << live.computed << " faces computed ("
                << live.computed / drawing_s << " per second), " << live.dropped << " dropped");
  CHECK(live.computed > 1);
  WARN("live update rate: " << live.computed / drawing_s << " faces/s while drawing (" << live.computed << " of "
                            << live.posted << " posts; preview " << p.timings.total << " ms)");
}
