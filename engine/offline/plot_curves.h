// Training-curve pictures for the README: one panel per training step of
// each log (face_train's CSV), loss on a log scale against the step, the
// end-of-epoch test figure as dots. Numbers in a 3 x 5 pixel digit font.
#pragma once
#include <string>
#include <vector>

#include "engine/pictures.h"

namespace s2f::engine {

struct CurveLog {
  std::string label;  // drawn nowhere; the caller's legend
  std::vector<int> stage;
  std::vector<double> step, loss, val;
};
bool read_curve_log(const std::string& path, CurveLog& log, std::string& error);
// Digits, '.', '-' and 'e' in black at (x, y), `scale` pixels per font pixel.
void draw_text(geom::Image& img, int x, int y, const std::string& s, int scale = 2);
// Panels: columns = the three steps, rows = the logs.
geom::Image plot_curves(const std::vector<CurveLog>& logs);

}  // namespace s2f::engine
