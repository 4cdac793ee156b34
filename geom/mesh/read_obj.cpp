#include "geom/mesh/read_obj.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace s2f::geom {

bool read_obj(const std::string& path, Eigen::MatrixXd& V, std::vector<std::vector<int>>& polygons,
              std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  std::vector<double> xyz;
  polygons.clear();
  std::string line;
  long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const char* s = line.c_str();
    while (*s == ' ' || *s == '\t') ++s;
    if (s[0] == 'v' && (s[1] == ' ' || s[1] == '\t')) {
      char* end = nullptr;
      const char* p = s + 2;
      for (int k = 0; k < 3; ++k) {
        double x = std::strtod(p, &end);
        if (end == p) {
          error = path + ":" + std::to_string(line_no) + ": vertex needs 3 coordinates";
          return false;
        }
        if (!std::isfinite(x)) {
          error = path + ":" + std::to_string(line_no) + ": vertex coordinate is not a finite number";
          return false;
        }
        xyz.push_back(x);
        p = end;
      }
    } else if (s[0] == 'f' && (s[1] == ' ' || s[1] == '\t')) {
      std::istringstream ss(s + 2);
      std::string tok;
      std::vector<int> poly;
      while (ss >> tok) {
        // "i", "i/t", "i//n", "i/t/n"; 64-bit parse, then bounded: no wrap to int.
        errno = 0;
        char* end = nullptr;
        long long idx = std::strtoll(tok.c_str(), &end, 10);
        const bool parsed = end != tok.c_str() && (*end == '\0' || *end == '/') && errno == 0;
        if (parsed && idx < 0) idx = (long long)(xyz.size() / 3) + idx + 1;  // relative index
        if (!parsed || idx < 1 || idx > 2147483647LL) {
          error = path + ":" + std::to_string(line_no) + ": bad face index '" + tok + "'";
          return false;
        }
        poly.push_back(int(idx - 1));
      }
      if (poly.size() < 3) {
        error = path + ":" + std::to_string(line_no) + ": face with fewer than 3 vertices";
        return false;
      }
      polygons.push_back(std::move(poly));
    }
  }
  const long n = long(xyz.size() / 3);
  for (size_t f = 0; f < polygons.size(); ++f)
    for (int i : polygons[f])
      if (i >= n) {
        error = path + ": face " + std::to_string(f) + " refers to vertex " +
                std::to_string(i + 1) + " of " + std::to_string(n);
        return false;
      }
  V.resize(n, 3);
  for (long i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) V(i, k) = xyz[size_t(3 * i + k)];
  return true;
}

bool read_obj_triangles(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F,
                        std::string& error) {
  std::vector<std::vector<int>> polygons;
  if (!read_obj(path, V, polygons, error)) return false;
  size_t n_tri = 0;
  for (const auto& p : polygons) n_tri += p.size() - 2;
  F.resize(long(n_tri), 3);
  long t = 0;
  for (const auto& p : polygons)
    for (size_t k = 1; k + 1 < p.size(); ++k) F.row(t++) << p[0], p[k], p[k + 1];
  return true;
}

}  // namespace s2f::geom
