// engine/gesture_reading: the geometric reading of a stroke and its
// combination with the CNN; the one input path of strokes and pictures; the
// independent gesture set with the shipped weights.
#include "engine/gesture_reading.h"

#include <catch2/catch.hpp>
#include <numeric>

#include <cmath>
#include <fstream>
#include <functional>

#include "engine/gesture_classifier.h"
#include "engine/offline/gesture_independent.h"
#include "engine/offline/gesture_strokes.h"
#include "engine/pictures.h"
#include "geom/sketch/gesture_image.h"
#include "geom/sketch/rasterize_sketch.h"
#include "test_util.h"
#include "base/source_dirs.h"
#include "base/file.h"
#include <nlohmann/json.hpp>

using namespace s2f;
using namespace s2f::engine;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Rolls of a family the training generator does not draw: square loops
// (four straight sides each, the pen going up the left side of each
// square, over and down, then crossing back along the baseline), joined by
// straight connectors on a flat baseline, drawn left to right; `down`
// mirrors them below the baseline, `rtl` reverses the drawing order.
Eigen::MatrixX2d square_loops(int loops, bool down, bool rtl, double size = 30) {
  std::vector<Eigen::Vector2d> p;
  const double s = size;
  double x = 40;
  auto line_to = [&](Eigen::Vector2d q) {
    const Eigen::Vector2d a = p.empty() ? q : p.back();
    for (int i = 1; i <= 10; ++i) p.push_back(a + (q - a) * (i / 10.0));
  };
  p.emplace_back(x - 20, 0);
  for (int k = 0; k < loops; ++k) {
    // Along the baseline past the square's right side, up, left along the top,
    // down the left side, then out along the baseline (crossing nothing but
    // turning a full counter-clockwise turn).
    line_to({x + s, 0});
    line_to({x + s, s});
    line_to({x, s});
    line_to({x, -0.2 * s});
    line_to({x + s + 0.3 * s, -0.2 * s});
    x += 1.8 * s;
  }
  line_to({x, -0.2 * s});
  Eigen::MatrixX2d m(long(p.size()), 2);
  for (size_t i = 0; i < p.size(); ++i) {
    const size_t j = rtl ? p.size() - 1 - i : i;
    m(long(i), 0) = p[j].x();
    m(long(i), 1) = 150 - (down ? -p[j].y() : p[j].y());  // canvas rows grow downwards
  }
  return m;
}

Eigen::MatrixX2d curve(int n, const std::function<Eigen::Vector2d(double)>& f) {
  Eigen::MatrixX2d m(n, 2);
  for (int i = 0; i < n; ++i) m.row(i) = f(double(i) / (n - 1)).transpose();
  return m;
}

GestureResult with_probs(int cls, double p) {
  GestureResult r;
  for (float& v : r.probs) v = float((1 - p) / (kGestureClasses - 1));
  r.probs[cls] = float(p);
  return r;
}

std::string shipped_weights() { return s2f::source_dir() + "/weights/gesture_cnn.s2fw"; }

}  // namespace

TEST_CASE("gesture reading: loops by turning and their side, whatever the curve family", "[gesture]") {
  for (int k = 1; k <= 3; ++k)
    for (int rtl = 0; rtl < 2; ++rtl) {
      INFO("loops " << k << (rtl ? " right to left" : " left to right"));
      const GestureReading up = gesture_read(square_loops(k, false, rtl));
      CHECK(up.valid);
      CHECK(up.loops == k);
      CHECK(up.side == 1);
      const GestureReading dn = gesture_read(square_loops(k, true, rtl));
      CHECK(dn.loops == k);
      CHECK(dn.side == -1);
    }
  // A straight line and a chevron do not loop; a lasso is one closed loop.
  const GestureReading line = gesture_read(curve(30, [](double t) { return Eigen::Vector2d(50 + 120 * t, 80 + 40 * t); }));
  CHECK(line.loops == 0);
  CHECK(line.straightness > 0.99);
  const GestureReading lasso = gesture_read(curve(100, [](double t) {
    return Eigen::Vector2d(128 + 40 * std::cos(2.05 * kPi * t), 128 + 30 * std::sin(2.05 * kPi * t));
  }));
  CHECK(lasso.loops == 1);
  CHECK(lasso.closure < 0.2);
  const GestureReading lt = gesture_read(curve(41, [](double t) { return Eigen::Vector2d(100 + 60 * std::abs(2 * t - 1), 100 + 80 * t); }));
  CHECK(lt.loops == 0);
  CHECK(lt.apex_side == -1);
  const GestureReading gt = gesture_read(curve(41, [](double t) { return Eigen::Vector2d(160 - 60 * std::abs(2 * t - 1), 100 + 80 * t); }));
  CHECK(gt.apex_side == 1);
  // Pen speed does not matter: the same square loops sampled 3 times as densely.
  const Eigen::MatrixX2d sq = square_loops(2, false, false);
  Eigen::MatrixX2d dense(3 * (sq.rows() - 1) + 1, 2);
  for (long i = 0; i + 1 < sq.rows(); ++i)
    for (int j = 0; j < 3; ++j) dense.row(3 * i + j) = sq.row(i) + (sq.row(i + 1) - sq.row(i)) * (j / 3.0);
  dense.row(dense.rows() - 1) = sq.row(sq.rows() - 1);
  CHECK(gesture_read(dense).loops == 2);
  CHECK_FALSE(gesture_read(Eigen::MatrixX2d::Constant(3, 2, 5.0)).valid);
}

TEST_CASE("gesture reading decides the roll: k loops are up_roll_k whatever the CNN's k", "[gesture]") {
  // The CNN is sure it is a roll but says one loop below; the stroke has two loops above.
  const GestureReading two_up = gesture_read(square_loops(2, false, false));
  GestureResult r = with_probs(int(Gesture::down_roll_1), 0.9);
  gesture_reading_combine(two_up, 0.5, r);
  CHECK(r.cls == int(Gesture::up_roll_2));
  // The CNN splits the roll kind over three classes: the kind's probability counts.
  GestureResult split;
  for (float& v : split.probs) v = 0.02f;
  split.probs[int(Gesture::up_roll_1)] = 0.3f, split.probs[int(Gesture::up_roll_2)] = 0.3f;
  split.probs[int(Gesture::up_roll_3)] = 0.24f;
  gesture_reading_combine(gesture_read(square_loops(3, true, true)), 0.7, split);
  CHECK(split.cls == int(Gesture::down_roll_3));
  // The reading tells lasso from roll, so the region's probability pools in.
  CHECK(split.confidence == Approx(0.84 + 4 * 0.02).epsilon(1e-5));
  // An open stroke with loops is a roll even when the picture looked like a lasso.
  GestureResult reg = with_probs(int(Gesture::region), 0.95);
  gesture_reading_combine(gesture_read(square_loops(1, false, false)), 0.5, reg);
  CHECK(reg.cls == int(Gesture::up_roll_1));
  // A chevron's apex side names the arrow.
  GestureResult ar = with_probs(int(Gesture::right_arrow), 0.9);
  gesture_reading_combine(gesture_read(curve(41, [](double t) { return Eigen::Vector2d(100 + 60 * std::abs(2 * t - 1), 100 + 80 * t); })), 0.5, ar);
  CHECK(ar.cls == int(Gesture::left_arrow));
  // Below the kind threshold, and marks smaller than a gesture: not gestures.
  GestureResult low = with_probs(int(Gesture::line), 0.45);
  gesture_reading_combine(gesture_read(curve(20, [](double t) { return Eigen::Vector2d(50 + 90 * t, 50); })), 0.5, low);
  CHECK(low.cls == -1);
  CHECK(low.best == int(Gesture::line));
  GestureResult tiny = with_probs(int(Gesture::line), 0.99);
  gesture_reading_combine(gesture_read(curve(20, [](double t) { return Eigen::Vector2d(50 + 12 * t, 50); })), 0.5, tiny);
  CHECK(tiny.cls == -1);
}

TEST_CASE("gesture reading: one loop whose ends meet is a lasso, a chevron points left or right", "[gesture]") {
  const Eigen::MatrixX2d lasso = curve(100, [](double t) {
    return Eigen::Vector2d(128 + 40 * std::cos(2.05 * kPi * t), 128 + 30 * std::sin(2.05 * kPi * t));
  });
  // The CNN calls the closed loop a one-loop roll (0.5) with some region (0.3):
  // the reading makes it a region, held to the kind threshold with both pooled.
  GestureResult r;
  for (float& v : r.probs) v = 0.025f;
  r.probs[int(Gesture::up_roll_1)] = 0.5f, r.probs[int(Gesture::region)] = 0.3f;
  gesture_reading_combine(gesture_read(lasso), 0.75, r);
  CHECK(r.cls == int(Gesture::region));
  CHECK(r.confidence == Approx(0.3 + 0.5 + 5 * 0.025).epsilon(1e-5));
  // A "V" (apex below the middle of its chord) is no arrow, however sure the CNN is.
  GestureResult v = with_probs(int(Gesture::left_arrow), 0.99);
  gesture_reading_combine(gesture_read(curve(41, [](double t) { return Eigen::Vector2d(80 + 80 * t, 100 + 70 * (1 - std::abs(2 * t - 1))); })), 0.5, v);
  CHECK(v.cls == -1);
  CHECK(v.best == int(Gesture::left_arrow));
}

TEST_CASE("gesture reading: a clear reading is held to the clear kind threshold, others to the kind threshold", "[gesture]") {
  const Eigen::MatrixX2d chevron = curve(41, [](double t) { return Eigen::Vector2d(100 + 60 * std::abs(2 * t - 1), 100 + 80 * t); });
  const Eigen::MatrixX2d lasso = curve(100, [](double t) {
    return Eigen::Vector2d(128 + 40 * std::cos(2.02 * kPi * t), 128 + 30 * std::sin(2.02 * kPi * t));
  });
  const Eigen::MatrixX2d line = curve(30, [](double t) { return Eigen::Vector2d(50 + 120 * t, 80 + 40 * t); });
  CHECK(gesture_reading_clear(gesture_read(chevron), 2));
  CHECK(gesture_reading_clear(gesture_read(lasso), 1));
  CHECK(gesture_reading_clear(gesture_read(line), 0));
  CHECK(gesture_reading_clear(gesture_read(square_loops(2, false, true)), 3));
  // Not clear: a reading of another kind, a tick whose apex is not its tip,
  // a bowed line, a mark under the gesture size.
  CHECK_FALSE(gesture_reading_clear(gesture_read(chevron), 1));
  CHECK_FALSE(gesture_reading_clear(gesture_read(lasso), 3));
  const Eigen::MatrixX2d tick = curve(41, [](double t) {
    return t < 0.25 ? Eigen::Vector2d(60 + 120 * t, 100 + 160 * t) : Eigen::Vector2d(90 + 100 * (t - 0.25), 140 - 120 * (t - 0.25));
  });
  CHECK(gesture_read(tick).apex_side == -1);
  CHECK_FALSE(gesture_reading_clear(gesture_read(tick), 2));
  CHECK_FALSE(gesture_reading_clear(gesture_read(curve(30, [](double t) { return Eigen::Vector2d(50 + 120 * t, 80 + 30 * std::sin(kPi * t)); })), 0));
  CHECK_FALSE(gesture_reading_clear(gesture_read(curve(30, [](double t) { return Eigen::Vector2d(50 + 20 * t, 80); })), 0));
  // The same CNN output (arrow kind at 0.7): accepted on a clear chevron
  // with a clear threshold of 0.6, refused on a shallow one (kind threshold 0.8).
  GestureResult a = with_probs(int(Gesture::left_arrow), 0.7), b = a;
  gesture_reading_combine(gesture_read(chevron), 0.8, 0.6, a);
  CHECK(a.clear);
  CHECK(a.cls == int(Gesture::left_arrow));
  const Eigen::MatrixX2d shallow = curve(41, [](double t) { return Eigen::Vector2d(100 + 20 * std::abs(2 * t - 1), 100 + 80 * t); });
  gesture_reading_combine(gesture_read(shallow), 0.8, 0.6, b);
  CHECK_FALSE(b.clear);
  CHECK(b.cls == -1);
  CHECK(b.best == int(Gesture::left_arrow));
}

TEST_CASE("one input path: a stroke and its rasterised PNG give the same picture and class", "[gesture]") {
  GestureClassifier c;
  std::string error;
  if (!std::ifstream(shipped_weights())) {
    WARN("weights/gesture_cnn.s2fw not present: run `sketch2face gesture train`");
    return;
  }
  REQUIRE(gesture_classifier_load(shipped_weights(), c, error));
  Rng rng(4242);
  int same = 0, n = 0;
  for (int rep = 0; rep < 3; ++rep)
    for (int g = 0; g < kGestureClasses; ++g) {
      const Eigen::MatrixX2d s = gesture_stroke(Gesture(g), gesture_training_styles()[size_t(rep)], rng);
      // The PNG a front end would save: the stroke drawn where it was, not centred.
      geom::Image drawn = geom::sketch_canvas();
      geom::rasterize_stroke(s, false, drawn);
      const std::string png = test_temp_dir("gesture_png") + "/g" + std::to_string(n) + ".png";
      REQUIRE(write_image(png, drawn, error));
      geom::Image back;
      REQUIRE(read_image(png, 1, back, error));
      geom::Image a, b;
      REQUIRE(geom::gesture_image(s, a, error));
      REQUIRE(geom::gesture_image_normalize(back, b, error));
      CHECK(a.pixels == b.pixels);
      GestureResult rs, ri;
      REQUIRE(gesture_classify_stroke(c, s, rs, error));
      REQUIRE(gesture_classify_image(c, back, ri, error));
      for (int k = 0; k < kGestureClasses; ++k) CHECK(rs.probs[k] == ri.probs[k]);
      same += rs.cls == ri.cls, ++n;
    }
  // The stroke adds its reading (loops, apex side; a clear reading needs less
  // of the CNN's confidence), so a class may differ where the picture alone
  // is refused; on the generator's own strokes they agree for 9 in 10.
  CHECK(same >= 0.9 * n);
}

TEST_CASE("a whole face sketch through the gesture path is not a gesture", "[gesture]") {
  GestureClassifier c;
  std::string error;
  if (!std::ifstream(shipped_weights())) return;
  REQUIRE(gesture_classifier_load(shipped_weights(), c, error));
  geom::Image face;
  REQUIRE(read_image(s2f::source_dir() + "/docs/freehand/smile.png", 1, face, error));
  CHECK(geom::gesture_ink_components(face, 15) > 2);
  GestureResult r;
  REQUIRE(gesture_classify_image(c, face, r, error));
  CHECK(r.cls == -1);
}

namespace {

// The shipped classifier on a stroke set: right answers per class, and the
// non-gestures that trigger.
struct SetScore {
  int right[kGestureClasses] = {}, count[kGestureClasses] = {}, none = 0, none_trig = 0;
  int total() const { return std::accumulate(count, count + kGestureClasses, 0); }
  int ok() const { return std::accumulate(right, right + kGestureClasses, 0); }
};

bool score_set(const std::string& path, size_t strokes, SetScore& out, int per_class = 40, double class_share = 0.9) {
  GestureStrokeSet set;
  std::string error;
  REQUIRE(gesture_stroke_set_read(path, set, error));
  REQUIRE(set.strokes.size() == strokes);
  GestureClassifier c;
  if (!std::ifstream(shipped_weights())) {
    WARN("weights/gesture_cnn.s2fw not present");
    return false;
  }
  REQUIRE(gesture_classifier_load(shipped_weights(), c, error));
  for (size_t i = 0; i < set.strokes.size(); ++i) {
    GestureResult r;
    REQUIRE(gesture_classify_stroke(c, set.strokes[i], r, error));
    const int l = set.labels[i];
    if (l < 0) {
      ++out.none, out.none_trig += r.cls >= 0;
      continue;
    }
    ++out.count[l], out.right[l] += r.cls == l;
  }
  for (int g = 0; g < kGestureClasses; ++g) {
    INFO(gesture_name(Gesture(g)) << ": " << out.right[g] << " of " << out.count[g]);
    CHECK(out.count[g] == per_class);
    CHECK(out.right[g] >= class_share * out.count[g]);
  }
  WARN(path << ": " << out.ok() << " of " << out.total() << " right; " << out.none_trig << " of " << out.none
            << " non-gestures trigger");
  return true;
}

}  // namespace

// The targets are 95% overall and 90% per class; the shipped weights reach
// 96.75% (387 of 400, every class at least 38 of 40) with 17 of 120
// non-gestures triggering. A change that loses them fails.
TEST_CASE("independent gesture set: the shipped classifier keeps its measured accuracy", "[gesture]") {
  SetScore s;
  if (!score_set(gesture_independent_default_path(), 520, s)) return;
  CHECK(double(s.ok()) / s.total() >= 0.95);
  CHECK(s.none_trig <= 0.15 * s.none);
}

// The validation set (scripts/draw_gestures_validation.py) is where choices
// are checked; this guards what the shipped weights reach on it (99.0%,
// every class at least 38 of 40, 4 of 156 non-gestures triggering).
TEST_CASE("validation gesture set: the shipped classifier keeps its measured accuracy", "[gesture]") {
  SetScore s;
  if (!score_set(gesture_validation_default_path(), 556, s)) return;
  CHECK(s.none == 156);
  CHECK(double(s.ok()) / s.total() >= 0.98);
  CHECK(s.none_trig <= 0.03 * s.none);
}

// The independent set's strokes drawn with the gesture pen in the app's
// window (scripts/record_app_sessions.py --only app_gestures): 4 per class and
// 19 non-gestures as the window took them. The shipped weights get 38 of 40
// (an up_roll_1 read as a region, a down_roll_3 refused, as their source
// strokes are) with 5 of 19 non-gestures triggering.
TEST_CASE("gestures drawn in the app's window: the shipped classifier keeps its measured accuracy", "[gesture]") {
  SetScore s;
  if (!score_set(gesture_recorded_default_path(), 59, s, 4, 0.75)) return;
  CHECK(s.none == 19);
  CHECK(double(s.ok()) / s.total() >= 0.95);
  CHECK(s.none_trig <= 5);
}

// The window's input path (X pointer positions at a third of a canvas pixel,
// the app's sampling, clamping and repeat removal) must not change what a
// stroke is read as: each recorded stroke against its source stroke.
TEST_CASE("a stroke drawn in the app's window reads as its source stroke", "[gesture]") {
  std::string text, error;
  REQUIRE(read_whole_file(gesture_recorded_default_path(), text, error));
  const nlohmann::json j = nlohmann::json::parse(text);
  GestureStrokeSet rec, src;
  REQUIRE(gesture_stroke_set_read(gesture_recorded_default_path(), rec, error));
  REQUIRE(gesture_stroke_set_read(gesture_independent_default_path(), src, error));
  GestureClassifier c;
  if (!std::ifstream(shipped_weights())) {
    WARN("weights/gesture_cnn.s2fw not present");
    return;
  }
  REQUIRE(gesture_classifier_load(shipped_weights(), c, error));
  int same = 0;
  for (size_t i = 0; i < rec.strokes.size(); ++i) {
    const size_t k = j["strokes"][i]["index"].get<size_t>();
    REQUIRE(k < src.strokes.size());
    REQUIRE(src.labels[k] == rec.labels[i]);
    GestureResult a, b;
    REQUIRE(gesture_classify_stroke(c, rec.strokes[i], a, error));
    REQUIRE(gesture_classify_stroke(c, src.strokes[k], b, error));
    same += a.cls == b.cls;
    // The same path through the window: within a canvas pixel of the source.
    CHECK((rec.strokes[i].row(0) - src.strokes[k].row(0)).norm() < 2.0);
  }
  WARN(same << " of " << rec.strokes.size() << " read as their source strokes");
  CHECK(same >= int(rec.strokes.size()) - 2);
}

TEST_CASE("independent set reader refuses malformed files", "[gesture]") {
  GestureStrokeSet s;
  std::string error;
  const std::string dir = test_temp_dir("gesture_set");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  REQUIRE(gesture_stroke_set_read(write("ok.json", R"({"strokes": [{"class": "up_roll_2", "style": "x", "points": [[1, 2], [3, 4]]},
                                                                   {"class": "none", "points": [[0, 0]]}]})"), s, error));
  CHECK(s.labels == std::vector<int>{int(Gesture::up_roll_2), -1});
  CHECK(s.strokes[0](1, 1) == 4);
  CHECK_FALSE(gesture_stroke_set_read(write("a.json", R"({"strokes": [{"class": "spiral", "points": [[1, 2]]}]})"), s, error));
  CHECK(error.find("unknown class") != std::string::npos);
  CHECK_FALSE(gesture_stroke_set_read(write("b.json", R"({"strokes": [{"class": "line", "points": [[1]]}]})"), s, error));
  CHECK_FALSE(gesture_stroke_set_read(write("c.json", R"({"strokes": [{"class": "line", "points": []}]})"), s, error));
  CHECK_FALSE(gesture_stroke_set_read(write("d.json", "not json"), s, error));
}
