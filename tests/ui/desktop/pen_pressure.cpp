// Pen pressure's platform-neutral part (ui/desktop/pen_pressure.h): a
// device's pressure valuator by its label and range, XI2's packed valuator
// values, and which device's pressure a pointer event gets.
#include "ui/desktop/pen_pressure.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

using namespace s2f::desktop;

namespace {

Valuator axis(int number, const char* label, double min, double max) {
  Valuator v;
  v.number = number, v.label = label, v.min = min, v.max = max;
  return v;
}

// A Wacom-like pen: pressure is the third axis, 0..2047; and a mouse.
const std::vector<Valuator> kPen = {axis(0, "Abs X", 0, 44704), axis(1, "Abs Y", 0, 27940),
                                    axis(2, "Abs Pressure", 0, 2047), axis(3, "Abs Tilt X", -64, 63)};
const std::vector<Valuator> kMouse = {axis(0, "Rel X", -1, -1), axis(1, "Rel Y", -1, -1)};

}  // namespace

TEST_CASE("the pressure valuator is found by its label, and only with a range") {
  PressureAxis a;
  REQUIRE(pressure_axis_find(kPen, a));
  CHECK(a.number == 2);
  CHECK(a.min == 0);
  CHECK(a.max == 2047);
  CHECK_FALSE(pressure_axis_find(kMouse, a));
  CHECK(a.number == -1);
  CHECK_FALSE(pressure_axis_find({}, a));
  CHECK_FALSE(pressure_axis_find({axis(2, "Abs Pressure", 0, 0)}, a));       // no range
  CHECK_FALSE(pressure_axis_find({axis(2, "Abs Pressure", 10, 5)}, a));      // reversed
  CHECK_FALSE(pressure_axis_find({axis(2, "Abs Pressure", 0, std::numeric_limits<double>::infinity())}, a));
  CHECK_FALSE(pressure_axis_find({axis(2, "", 0, 1023)}, a));                // unlabelled
  CHECK_FALSE(pressure_axis_find({axis(2, "Abs Distance", 0, 63)}, a));
  // An axis range not starting at 0 is taken as it is.
  REQUIRE(pressure_axis_find({axis(0, "Abs X", 0, 100), axis(5, "Abs Pressure", 100, 300)}, a));
  CHECK(a.number == 5);
  CHECK(a.min == 100);
}

TEST_CASE("pressure values normalise to [0, 1] over the axis range, clamped outside it") {
  PressureAxis a;
  REQUIRE(pressure_axis_find({axis(2, "Abs Pressure", 100, 300)}, a));
  double p = -1;
  REQUIRE(pressure_normalise(a, 100, p));
  CHECK(p == 0);
  REQUIRE(pressure_normalise(a, 300, p));
  CHECK(p == 1);
  REQUIRE(pressure_normalise(a, 150, p));
  CHECK(p == Approx(0.25));
  REQUIRE(pressure_normalise(a, 20, p));    // below the range (a driver's overshoot)
  CHECK(p == 0);
  REQUIRE(pressure_normalise(a, 5000, p));  // above it
  CHECK(p == 1);
  CHECK_FALSE(pressure_normalise(a, std::nan(""), p));
  CHECK_FALSE(pressure_normalise(a, std::numeric_limits<double>::infinity(), p));
  CHECK_FALSE(pressure_normalise(PressureAxis(), 10, p));  // no axis
}

TEST_CASE("an event's valuator values are packed: the Nth value belongs to the Nth set bit") {
  double v = 0;
  const unsigned char all[1] = {0x07};  // axes 0, 1, 2
  const double xyp[3] = {10, 20, 512};
  REQUIRE(valuator_value(all, 1, xyp, 2, v));
  CHECK(v == 512);
  REQUIRE(valuator_value(all, 1, xyp, 0, v));
  CHECK(v == 10);
  const unsigned char no_y[1] = {0x05};  // axes 0 and 2: the pressure is the second value
  const double xp[2] = {10, 700};
  REQUIRE(valuator_value(no_y, 1, xp, 2, v));
  CHECK(v == 700);
  CHECK_FALSE(valuator_value(no_y, 1, xp, 1, v));   // not in this event
  CHECK_FALSE(valuator_value(no_y, 1, xp, 8, v));   // beyond the mask
  CHECK_FALSE(valuator_value(no_y, 1, xp, -1, v));
  CHECK_FALSE(valuator_value(nullptr, 0, nullptr, 0, v));
  // Across bytes: axes 1, 7 and 9 set; axis 9 is the third value.
  const unsigned char wide[2] = {0x82, 0x02};
  const double three[3] = {1, 7, 9};
  REQUIRE(valuator_value(wide, 2, three, 9, v));
  CHECK(v == 9);
  REQUIRE(valuator_value(wide, 2, three, 7, v));
  CHECK(v == 7);
}

TEST_CASE("a pointer event gets the pressure of the device that sent it, a mouse gives none") {
  PenPressure p;
  pen_pressure_set_devices(p, {{6, kMouse}, {9, kPen}});
  CHECK(p.axes.size() == 1);
  CHECK(pen_pressure_summary(p) == "1 device reports pressure");
  CHECK(pen_pressure_current(p) == -1);  // no event yet

  const unsigned char xyp[1] = {0x07}, xy[1] = {0x03};
  const double pen_hard[3] = {100, 200, 2047}, pen_moved[2] = {110, 210}, mouse[2] = {3, -1};
  pen_pressure_event(p, 9, xy, 1, pen_moved);  // the pen, before any pressure value
  CHECK(pen_pressure_current(p) == -1);
  pen_pressure_event(p, 9, xyp, 1, pen_hard);
  CHECK(pen_pressure_current(p) == 1);
  pen_pressure_event(p, 9, xy, 1, pen_moved);  // pressure unchanged: drivers send changed axes only
  CHECK(pen_pressure_current(p) == 1);
  pen_pressure_event(p, 6, xy, 1, mouse);      // the mouse moves: no pressure
  CHECK(pen_pressure_current(p) == -1);
  pen_pressure_event(p, 9, xy, 1, pen_moved);  // back to the pen: its last value
  CHECK(pen_pressure_current(p) == 1);
  pen_pressure_set_devices(p, {{6, kMouse}, {9, kPen}});  // listed again, unchanged: the value stays
  CHECK(pen_pressure_current(p) == 1);
  pen_pressure_event(p, 12, xyp, 1, pen_hard); // a device not listed (yet)
  CHECK(pen_pressure_current(p) == -1);

  // Hot-plug: the pen's range changed (a DeviceChanged), so its old value is dropped.
  std::vector<Valuator> pen2 = kPen;
  pen2[2].max = 8191;
  pen_pressure_set_devices(p, {{6, kMouse}, {9, pen2}});
  pen_pressure_event(p, 9, xy, 1, pen_moved);
  CHECK(pen_pressure_current(p) == -1);
  const double pen_half[3] = {100, 200, 8191 / 2.0};
  pen_pressure_event(p, 9, xyp, 1, pen_half);
  CHECK(pen_pressure_current(p) == Approx(0.5));
  // Unplugged: its events (late ones) give none.
  pen_pressure_set_devices(p, {{6, kMouse}});
  CHECK(pen_pressure_summary(p) == "no pressure device");
  pen_pressure_event(p, 9, xyp, 1, pen_half);
  CHECK(pen_pressure_current(p) == -1);
}
