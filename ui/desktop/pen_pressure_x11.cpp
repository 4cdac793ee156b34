// The pen's pressure on X11 through XInput 2 (libXi), beside GLFW.
//
// GLFW's event loop drops the XI events it does not use, so this reader has
// its own connection to the same display. It selects raw pointer events
// (XI_RawMotion, XI_RawButtonPress, XI_RawButtonRelease) on the root window:
// the XI2 protocol sends raw events to root windows only, and from XI 2.1 on
// at all times, even while another client (GLFW's, during a drag) holds the
// pointer's implicit grab. Selecting XI_Motion or XI_ButtonPress on GLFW's
// window instead would take those events away from GLFW's core selection
// (an event delivered as an XI event is not delivered again as a core one).
// A raw event's sourceid is the physical (slave) device, and its valuators
// are in that device's numbering and native range (XIQueryDevice's
// XIValuatorClassInfo), so pen_pressure.cpp decodes them.
// Devices plugged in, removed or changed (XI_HierarchyChanged,
// XI_DeviceChanged with reason XIDeviceChange) make it list them again.
//
// Built only where CMake finds libXi (S2F_HAVE_XI); elsewhere, and on
// Wayland without an X display, pen_source_open says there is no pressure.
#include "ui/desktop/pen_pressure.h"

#if S2F_HAVE_XI
#include <X11/Xlib.h>
#include <X11/extensions/XInput2.h>
#endif

namespace s2f::desktop {

#if S2F_HAVE_XI

namespace {

// Xlib's default error handler ends the process; requests of this reader
// run under this one (Xlib's handler is process-wide, so it is put back after).
int g_x_error = 0;
int note_x_error(Display*, XErrorEvent* e) {
  g_x_error = e->error_code;
  return 0;
}

struct ErrorTrap {
  Display* dpy;
  int (*previous)(Display*, XErrorEvent*);
  explicit ErrorTrap(Display* d) : dpy(d), previous(XSetErrorHandler(note_x_error)) { g_x_error = 0; }
  // Waits for the server's answers, so that their errors have arrived.
  bool failed() {
    XSync(dpy, False);
    return g_x_error != 0;
  }
  ~ErrorTrap() { XSetErrorHandler(previous); }
};

class X11PenSource : public PenSource {
 public:
  X11PenSource(Display* dpy, int opcode, int major, int minor) : dpy_(dpy), opcode_(opcode), major_(major), minor_(minor) {}
  ~X11PenSource() override { XCloseDisplay(dpy_); }

  bool start(std::string& why) {
    unsigned char bits[XIMaskLen(XI_LASTEVENT)] = {0};
    XISetMask(bits, XI_RawMotion);
    XISetMask(bits, XI_RawButtonPress);
    XISetMask(bits, XI_RawButtonRelease);
    XISetMask(bits, XI_HierarchyChanged);  // may only be selected for XIAllDevices
    XISetMask(bits, XI_DeviceChanged);
    XIEventMask mask;
    mask.deviceid = XIAllDevices, mask.mask_len = sizeof bits, mask.mask = bits;
    ErrorTrap trap(dpy_);
    XISelectEvents(dpy_, DefaultRootWindow(dpy_), &mask, 1);
    if (trap.failed()) return why = "the X server refused the raw pointer events", false;
    list_devices();
    return true;
  }

  void poll() override {
    while (XPending(dpy_) > 0) {
      XEvent ev;
      XNextEvent(dpy_, &ev);
      XGenericEventCookie* c = &ev.xcookie;
      if (c->type != GenericEvent || c->extension != opcode_ || !XGetEventData(dpy_, c)) continue;
      switch (c->evtype) {
        case XI_RawMotion:
        case XI_RawButtonPress:
        case XI_RawButtonRelease: {
          const auto* r = static_cast<const XIRawEvent*>(c->data);
          pen_pressure_event(state_, r->sourceid, r->valuators.mask, r->valuators.mask_len, r->valuators.values);
          break;
        }
        case XI_HierarchyChanged: list_devices(); break;
        case XI_DeviceChanged:
          // SlaveSwitch: a master now follows another device, which changes no device's axes.
          if (static_cast<const XIDeviceChangedEvent*>(c->data)->reason == XIDeviceChange) list_devices();
          break;
        default: break;
      }
      XFreeEventData(dpy_, c);
    }
  }

  double pressure() const override { return pen_pressure_current(state_); }
  std::string summary() const override {
    return "XInput " + std::to_string(major_) + "." + std::to_string(minor_) + ", " + pen_pressure_summary(state_);
  }

 private:
  // The physical pointer devices and their valuators (masters copy the classes
  // of the device they follow, so they are left out).
  void list_devices() {
    ErrorTrap trap(dpy_);
    int n = 0;
    XIDeviceInfo* info = XIQueryDevice(dpy_, XIAllDevices, &n);
    std::map<int, std::vector<Valuator>> devices;
    for (int i = 0; info && i < n; ++i) {
      const XIDeviceInfo& d = info[i];
      if (d.use != XISlavePointer && d.use != XIFloatingSlave) continue;
      std::vector<Valuator>& vs = devices[d.deviceid];
      for (int k = 0; k < d.num_classes; ++k) {
        if (d.classes[k]->type != XIValuatorClass) continue;
        const auto* v = reinterpret_cast<const XIValuatorClassInfo*>(d.classes[k]);
        Valuator out;
        out.number = v->number, out.min = v->min, out.max = v->max;
        if (v->label != None) {
          if (char* name = XGetAtomName(dpy_, v->label)) out.label = name, XFree(name);
        }
        vs.push_back(out);
      }
    }
    if (info) XIFreeDeviceInfo(info);
    if (trap.failed()) return;  // a device went away meanwhile: the hierarchy event that follows lists them again
    pen_pressure_set_devices(state_, devices);
  }

  Display* dpy_;
  int opcode_, major_, minor_;
  PenPressure state_;
};

}  // namespace

std::unique_ptr<PenSource> pen_source_open(std::string& why) {
  Display* dpy = XOpenDisplay(nullptr);
  if (!dpy) return why = "no X display (pressure is read on X11 only)", nullptr;
  int opcode = 0, event = 0, error = 0, major = 2, minor = 2;
  if (!XQueryExtension(dpy, "XInputExtension", &opcode, &event, &error)) {
    XCloseDisplay(dpy);
    return why = "the X server has no XInput extension", nullptr;
  }
  // Raw events during another client's grab need 2.1; ask for 2.2, take what the server has.
  if (XIQueryVersion(dpy, &major, &minor) != Success || major < 2 || (major == 2 && minor < 1)) {
    XCloseDisplay(dpy);
    return why = "the X server's XInput is older than 2.1", nullptr;
  }
  auto src = std::make_unique<X11PenSource>(dpy, opcode, major, minor);
  if (!src->start(why)) return nullptr;
  return src;
}

#else

std::unique_ptr<PenSource> pen_source_open(std::string& why) {
  why = "this build has no XInput 2 (libXi was not found)";
  return nullptr;
}

#endif

}  // namespace s2f::desktop
