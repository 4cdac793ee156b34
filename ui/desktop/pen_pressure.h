// Pen pressure. GLFW 3.3 reports none, so on X11 the app reads it from the
// X server itself (XInput 2, pen_pressure_x11.cpp): a second connection that
// takes raw pointer events on the root window, which XI 2.1 and later deliver
// whatever window or grab the pointer is in, beside GLFW's own events.
//
// The platform-neutral part (pen_pressure.cpp, unit-tested): which valuator of
// a device is its pressure (by its label, "Abs Pressure"), its values
// normalised to [0, 1], and the pressure of the device that sent the latest
// pointer event, or none when that device has no pressure valuator (a mouse).
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace s2f::desktop {

// The label the X server's input drivers give a pressure axis
// (AXIS_LABEL_PROP_ABS_PRESSURE in xserver-properties.h).
constexpr const char* kPressureLabel = "Abs Pressure";

// One valuator (axis) of a device as XIQueryDevice describes it.
struct Valuator {
  int number = 0;      // its index in the device's events
  std::string label;   // the label atom's name ("" for none)
  double min = 0, max = 0;
};

struct PressureAxis {
  int number = -1;     // -1: the device has no pressure valuator
  double min = 0, max = 0;
};

// The pressure valuator among a device's: labelled kPressureLabel, with a
// finite, non-empty range. False (and `out` none) when there is none.
bool pressure_axis_find(const std::vector<Valuator>& valuators, PressureAxis& out);
// A raw value of `axis` in [0, 1]; values outside the range clamp (drivers
// may overshoot), a non-finite value or an axis with no range gives false.
bool pressure_normalise(const PressureAxis& axis, double raw, double& out);
// The value of valuator `number` in an XI2 event's valuators: `mask` has one
// bit per valuator (mask_len bytes), `values` holds only the set ones, in
// order. False when the event does not carry that valuator.
bool valuator_value(const unsigned char* mask, int mask_len, const double* values, int number, double& out);

// What the pointer devices report, kept between events.
struct PenPressure {
  std::map<int, PressureAxis> axes;   // devices with a pressure valuator, by device id
  std::map<int, double> last;         // their last pressure in [0, 1]
  int source = -1;                    // the device of the latest pointer event
};
// After the devices were (re)listed: their pressure valuators, by device id.
// Devices gone or changed lose their last value.
void pen_pressure_set_devices(PenPressure& p, const std::map<int, std::vector<Valuator>>& devices);
// A pointer event (motion, press, release) from device `device` with its valuators.
void pen_pressure_event(PenPressure& p, int device, const unsigned char* mask, int mask_len, const double* values);
// The pressure of the latest pointer event's device in [0, 1], or -1 when
// that device reports none (a mouse) or has not reported a value yet.
double pen_pressure_current(const PenPressure& p);
// A line for the log: how many devices report pressure.
std::string pen_pressure_summary(const PenPressure& p);

// The platform's reader (X11 with libXi: pen_pressure_x11.cpp; elsewhere none).
struct PenSource {
  virtual ~PenSource() = default;
  // Takes the device events waiting (pointer events, devices added, removed or changed).
  virtual void poll() = 0;
  virtual double pressure() const = 0;     // pen_pressure_current of what it read
  virtual std::string summary() const = 0; // what it found, for the log
};
// Opens the reader for the display GLFW uses ($DISPLAY); nullptr with the
// reason in `why` where there is none (no X11, no XInput 2.1, a build without libXi).
std::unique_ptr<PenSource> pen_source_open(std::string& why);

}  // namespace s2f::desktop
