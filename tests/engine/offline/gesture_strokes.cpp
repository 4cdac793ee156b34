#include "engine/offline/gesture_strokes.h"
#include "geom/sketch/gesture_image.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "geom/sketch/rasterize_sketch.h"
#include "test_util.h"

using namespace s2f;
using namespace s2f::geom;
using namespace s2f::engine;

namespace {

// Net signed turning of a stroke, in full turns (loops add one each).
double turns(const Eigen::MatrixX2d& P) {
  double total = 0;
  for (long i = 1; i + 1 < P.rows(); ++i) {
    const Eigen::Vector2d a = P.row(i) - P.row(i - 1), b = P.row(i + 1) - P.row(i);
    total += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  return std::abs(total) / (2 * M_PI);
}

// Mean height of the points over the line through the stroke's ends
// (canvas rows grow downwards, so above is positive).
double height_over_chord(const Eigen::MatrixX2d& P) {
  const Eigen::RowVector2d a = P.row(0), b = P.row(P.rows() - 1);
  const double slope = (b.y() - a.y()) / (std::abs(b.x() - a.x()) > 1e-9 ? b.x() - a.x() : 1e-9);
  double sum = 0;
  for (long i = 0; i < P.rows(); ++i) sum += a.y() + slope * (P(i, 0) - a.x()) - P(i, 1);
  return sum / double(P.rows());
}

// The same on points at least `gap` px apart (pen noise on dense points
// would add turns of its own).
double turns_spaced(const Eigen::MatrixX2d& P, double gap) {
  std::vector<Eigen::RowVector2d> q;
  for (long i = 0; i < P.rows(); ++i)
    if (q.empty() || (P.row(i) - q.back()).norm() >= gap) q.push_back(P.row(i));
  Eigen::MatrixX2d m(long(q.size()), 2);
  for (size_t i = 0; i < q.size(); ++i) m.row(long(i)) = q[i];
  return turns(m);
}

}  // namespace

TEST_CASE("gesture strokes are deterministic per seed and differ across seeds", "[gesture]") {
  const auto& style = gesture_training_styles()[0];
  Rng a(7), b(7), c(8);
  for (int g = 0; g < kGestureClasses; ++g) {
    const auto sa = gesture_stroke(Gesture(g), style, a), sb = gesture_stroke(Gesture(g), style, b),
               sc = gesture_stroke(Gesture(g), style, c);
    CHECK(sa == sb);
    CHECK((sa.rows() != sc.rows() || sa != sc));
  }
}

TEST_CASE("gesture classes have their defining shapes in every style", "[gesture]") {
  std::vector<GestureStyle> styles = gesture_training_styles();
  styles.push_back(gesture_unseen_style());
  Rng rng(1);
  for (GestureStyle st : styles) {
    INFO(st.name);
    st.jitter = 0;  // pen noise would swamp the turning count; the shape is what is checked
    for (int rep = 0; rep < 20; ++rep) {
      // Rolls: k loops make about k full turns; lines and arrows hardly turn.
      for (int k = 1; k <= 3; ++k) {
        const double up = turns(gesture_stroke(Gesture(3 + k), st, rng));
        const double down = turns(gesture_stroke(Gesture(6 + k), st, rng));
        CHECK(std::abs(up - k) < 0.5);
        CHECK(std::abs(down - k) < 0.5);
      }
      CHECK(turns(gesture_stroke(Gesture::line, st, rng)) < 0.25);
      // A lasso is one turn; one that crosses its start runs on to 1.3.
      CHECK(std::abs(turns(gesture_stroke(Gesture::region, st, rng)) - 1) < 0.4);
      // Up rolls have their loops above the line through the stroke's ends
      // (smaller rows; the baseline may be tilted), down rolls below.
      const auto up = gesture_stroke(Gesture::up_roll_2, st, rng), dn = gesture_stroke(Gesture::down_roll_2, st, rng);
      CHECK(height_over_chord(up) > 0);
      CHECK(height_over_chord(dn) < 0);
      // Arrows: "<" has its apex (leftmost point) inside, ">" its rightmost point.
      const auto la = gesture_stroke(Gesture::left_arrow, st, rng);
      Eigen::Index apex;
      la.col(0).minCoeff(&apex);
      CHECK(apex > 0);
      CHECK(apex < la.rows() - 1);
    }
  }
}

TEST_CASE("rolls run along their baseline, the face-sketch non-gestures have no gesture's shape", "[gesture]") {
  Rng rng(5);
  for (const GestureStyle& st : gesture_training_styles())
    for (int rep = 0; rep < 10; ++rep)
      for (int g = int(Gesture::up_roll_1); g <= int(Gesture::down_roll_3); ++g) {
        const Eigen::MatrixX2d s = gesture_stroke(Gesture(g), st, rng);
        const Eigen::RowVector2d ext = s.colwise().maxCoeff() - s.colwise().minCoeff();
        INFO(st.name << " " << gesture_name(Gesture(g)));
        CHECK((s.row(s.rows() - 1) - s.row(0)).norm() >= 0.35 * ext.maxCoeff());
      }
  for (int rep = 0; rep < 30; ++rep) {
    // A C arc turns more than half a turn and less than one, a jaw line and a
    // nose less than a loop; each is at least a gesture's size.
    const double arc = turns_spaced(non_gesture_stroke(NonGesture::open_arc, rng), 4);
    CHECK(arc > 0.45);
    CHECK(arc < 0.95);
    const Eigen::MatrixX2d jaw = non_gesture_stroke(NonGesture::jaw, rng), nose = non_gesture_stroke(NonGesture::hook, rng);
    CHECK(turns_spaced(jaw, 4) < 0.75);
    CHECK(turns_spaced(nose, 4) < 0.9);
    CHECK((jaw.colwise().maxCoeff() - jaw.colwise().minCoeff()).maxCoeff() >= 100);
    CHECK((nose.colwise().maxCoeff() - nose.colwise().minCoeff()).maxCoeff() >= 30);
  }
}

TEST_CASE("gesture images are centred, keep size, refuse bad strokes", "[gesture]") {
  Rng rng(3);
  Image im;
  std::string error;
  const auto s = gesture_stroke(Gesture::region, gesture_training_styles()[1], rng);
  REQUIRE(gesture_image(s, im, error));
  REQUIRE(im.width == kSketchSize);
  double sx = 0, sy = 0;
  long n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (*im.at(x, y) == kInk) sx += x, sy += y, ++n;
  CHECK(std::abs(sx / n - 128) < 20);
  CHECK(std::abs(sy / n - 128) < 20);
  // Moving the stroke does not change its image.
  Image moved;
  REQUIRE(gesture_image(s.rowwise() + Eigen::RowVector2d(37, -21), moved, error));
  CHECK(moved.pixels == im.pixels);
  // A dot stays small, a huge loop stays huge.
  REQUIRE(gesture_image(non_gesture_stroke(NonGesture::dot, rng), im, error));
  CHECK(test_ink_pixels(im) < 60);
  REQUIRE(gesture_image(non_gesture_stroke(NonGesture::huge_loop, rng), im, error));
  CHECK(test_ink_pixels(im) > 500);
  CHECK_FALSE(gesture_image(Eigen::MatrixX2d(0, 2), im, error));
  CHECK(error.find("empty") != std::string::npos);
  Eigen::MatrixX2d bad = s;
  bad(3, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(gesture_image(bad, im, error));
  CHECK(error.find("non-finite") != std::string::npos);
  if (const char* out = std::getenv("S2F_GESTURE_GALLERY")) {
    // Developer aid: one row per style (training styles, then the unseen one),
    // one column per class; the last row: ten of the non-gesture kinds (no dot).
    std::vector<GestureStyle> styles = gesture_training_styles();
    styles.push_back(gesture_unseen_style());
    Image gallery(kGestureClasses * 128, int(styles.size() + 1) * 128, 3, 255);
    for (size_t r = 0; r <= styles.size(); ++r)
      for (int g = 0; g < kGestureClasses; ++g) {
        const NonGesture kind = g == 0 ? NonGesture::scribble : NonGesture(g + 1);
        REQUIRE(gesture_image(r < styles.size() ? gesture_stroke(Gesture(g), styles[r], rng) : non_gesture_stroke(kind, rng),
                              im, error));
        Image half(128, 128, 1, 255);
        for (int y = 0; y < 128; ++y)
          for (int x = 0; x < 128; ++x)
            *half.at(x, y) = std::min({*im.at(2 * x, 2 * y), *im.at(2 * x + 1, 2 * y), *im.at(2 * x, 2 * y + 1), *im.at(2 * x + 1, 2 * y + 1)});
        image_paste(half, g * 128, int(r) * 128, gallery);
      }
    REQUIRE(write_png(out, gallery, error));
  }
}
