#include "engine/offline/plot_curves.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "geom/sketch/rasterize_sketch.h"

namespace s2f::engine {

namespace {

// 3 x 5 glyphs, rows top to bottom, 3 bits each (MSB left).
const std::map<char, int> kGlyphs = {
    {'0', 075557}, {'1', 026222}, {'2', 071747}, {'3', 071717}, {'4', 055711}, {'5', 074717},
    {'6', 074757}, {'7', 071111}, {'8', 075757}, {'9', 075717}, {'.', 000002}, {'-', 000700}, {'e', 074647}};

}  // namespace

void draw_text(geom::Image& img, int x, int y, const std::string& s, int scale) {
  for (char ch : s) {
    auto it = kGlyphs.find(ch);
    if (it != kGlyphs.end())
      for (int r = 0; r < 5; ++r)
        for (int c = 0; c < 3; ++c)
          if ((it->second >> (3 * (4 - r) + (2 - c))) & 1)
            for (int dy = 0; dy < scale; ++dy)
              for (int dx = 0; dx < scale; ++dx) {
                const int px = x + c * scale + dx, py = y + r * scale + dy;
                if (px >= 0 && py >= 0 && px < img.width && py < img.height)
                  for (int k = 0; k < 3; ++k) img.at(px, py)[k] = 0;
              }
    x += 4 * scale;
  }
}

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, v >= 100 || v < 0.01 ? "%.0e" : "%.3g", v);
  return b;
}

void line(geom::Image& img, double x0, double y0, double x1, double y1, const uint8_t* c, double w = 1.5) {
  Eigen::MatrixX2d P(2, 2);
  P << x0, y0, x1, y1;
  geom::rasterize_polyline(P, false, w, img, c);
}

// A value the log-scale axis can show: finite, within 1e-30 .. 1e30 (so the
// axis spans at most 60 decades and its grid loop is bounded).
bool plottable(double v) { return std::isfinite(v) && v >= 1e-30 && v <= 1e30; }

}  // namespace

bool read_curve_log(const std::string& path, CurveLog& log, std::string& error) {
  std::ifstream f(path);
  if (!f) return error = "cannot read " + path, false;
  std::string row;
  std::getline(f, row);
  if (row.rfind("stage,step,", 0) != 0) return error = path + ": not a training log (header)", false;
  std::map<std::pair<int, long>, std::pair<double, double>> rows;  // a resumed run repeats steps: last wins
  while (std::getline(f, row)) {
    std::stringstream ss(row);
    std::string c[7];
    int n = 0;
    while (n < 7 && std::getline(ss, c[n], ',')) ++n;
    if (n < 5) continue;
    try {
      rows[{std::stoi(c[0]), std::stol(c[1])}] = {std::stod(c[3]), std::stod(c[4])};
    } catch (...) {
      return error = path + ": malformed row '" + row + "'", false;
    }
  }
  log = CurveLog{};
  log.label = path;
  for (const auto& [k, v] : rows)
    if (std::isfinite(v.first) && v.first > 0)
      log.stage.push_back(k.first), log.step.push_back(double(k.second)), log.loss.push_back(v.first),
          log.val.push_back(v.second);
  if (log.step.empty()) return error = path + ": no rows", false;
  return true;
}

geom::Image plot_curves(const std::vector<CurveLog>& logs) {
  const int pw = 300, ph = 170, ml = 44, mb = 20, mt = 8;
  geom::Image img(3 * (pw + ml), int(logs.size()) * (ph + mb + mt) + 4, 3, 255);
  const uint8_t axis[3] = {0, 0, 0}, curve[3] = {30, 90, 200}, val[3] = {220, 60, 30}, grid[3] = {225, 225, 225};
  for (size_t r = 0; r < logs.size(); ++r) {
    const CurveLog& L = logs[r];
    for (int s = 1; s <= 3; ++s) {
      std::vector<size_t> idx;
      for (size_t i = 0; i < L.step.size(); ++i)
        if (L.stage[i] == s) idx.push_back(i);
      const int x0 = (s - 1) * (pw + ml) + ml, y0 = int(r) * (ph + mb + mt) + mt;
      line(img, x0, y0 + ph, x0 + pw, y0 + ph, axis), line(img, x0, y0, x0, y0 + ph, axis);
      if (idx.size() < 2) continue;
      double lo = 1e30, hi = 1e-30, smax = L.step[idx.back()], smin = L.step[idx.front()];
      for (size_t i : idx) {
        if (plottable(L.loss[i])) lo = std::min(lo, L.loss[i]), hi = std::max(hi, L.loss[i]);
        const double v2 = L.val[i] * L.val[i];
        if (L.val[i] > 0 && plottable(v2)) lo = std::min(lo, v2), hi = std::max(hi, v2);
      }
      if (lo > hi) continue;  // nothing to plot
      const double llo = std::floor(std::log10(lo) * 2) / 2, lhi = std::ceil(std::log10(hi) * 2) / 2 + 1e-9;
      auto X = [&](double st) { return x0 + pw * (st - smin) / std::max(1.0, smax - smin); };
      auto Y = [&](double v) { return y0 + ph - ph * (std::log10(v) - llo) / std::max(1e-9, lhi - llo); };
      for (int k = 0, nk = int((lhi - llo) / 0.5); k <= nk; ++k) {
        const double g = llo + 0.5 * k;
        line(img, x0 + 1, Y(std::pow(10, g)), x0 + pw, Y(std::pow(10, g)), grid, 1);
        draw_text(img, x0 - 42, int(Y(std::pow(10, g))) - 5, num(std::pow(10, g)));
      }
      for (size_t j = 1; j < idx.size(); ++j)
        if (plottable(L.loss[idx[j - 1]]) && plottable(L.loss[idx[j]]))
          line(img, X(L.step[idx[j - 1]]), Y(L.loss[idx[j - 1]]), X(L.step[idx[j]]), Y(L.loss[idx[j]]), curve);
      // Validation RMS (mm) squared so it shares the mm^2 axis of step 3's loss.
      for (size_t i : idx)
        if (L.val[i] > 0 && plottable(L.val[i] * L.val[i])) line(img, X(L.step[i]) - 3, Y(L.val[i] * L.val[i]), X(L.step[i]) + 3, Y(L.val[i] * L.val[i]), val, 5);
      draw_text(img, x0, y0 + ph + 4, num(smin));
      const std::string e = num(smax);
      draw_text(img, x0 + pw - 8 * int(e.size()), y0 + ph + 4, e);
    }
  }
  return img;
}

}  // namespace s2f::engine
