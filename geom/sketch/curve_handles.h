// Curve handles (paper 3 and 5.1): vertex sequences on the template that are
// the silhouette line and the feature lines of a sketch. Projecting them from
// any mesh in template order gives its silhouette and feature lines, and in
// deformation they are the handles. Also the outer lip contour, which the
// paper draws as a wrinkle line.
//
// File (weights/curve_handles.txt), text:
//   # comment lines
//   curve_handles 1 <n_vertices> <n_curves>
//   <name> <silhouette|feature|wrinkle> <open|closed> <count> v_0 ... v_count-1
// Consecutive vertices (and last-first for closed curves) are mesh edges.
// Upper and lower eye and mouth contours run from the same corner (smaller x)
// to the same corner (larger x), so both share their end vertices.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace s2f::geom {

enum class CurveKind { silhouette, feature, wrinkle };

struct CurveHandle {
  std::string name;
  CurveKind kind = CurveKind::feature;
  bool closed = false;
  std::vector<int> vertices;  // template vertex ids in order
};

struct CurveHandles {
  int n_vertices = 0;               // template vertex count the ids refer to
  std::vector<CurveHandle> curves;  // in kCurveNames order after read/generate
  // Index of the curve called `name` in `curves`, or -1.
  int find(const std::string& name) const;
};

// The curves every handle file has, in this order. "left"/"right" are the
// face's own (+X is the face's left, on the right of a front view).
constexpr int kCurveCount = 13;
extern const char* const kCurveNames[kCurveCount];
// Kind and closedness of kCurveNames[i].
CurveKind curve_kind(int i);
bool curve_closed(int i);

// The vertices of every curve of `handles`, ascending, each once.
std::vector<int> curve_handle_vertices(const CurveHandles& handles);

// The unit normal of curve c's front-view projection (V's x, y) at its k-th
// vertex: the chord of its neighbours turned a quarter left (one-sided at an
// open curve's ends); zero where that chord has no length.
Eigen::Vector2d curve_handle_normal(const CurveHandle& c, const Eigen::MatrixXd& V, int k);

// Checks `handles` against the template faces F (#F by 3; adjacency only
// checked when F is non-empty): all kCurveNames present in order with their
// kind and closedness, ids in range, at least 2 vertices (3 when closed),
// consecutive vertices joined by an edge of F, no vertex repeated in a curve,
// upper/lower eye and mouth contours sharing both corners.
bool curve_handles_validate(const CurveHandles& handles, const Eigen::MatrixXi& F,
                            std::string& error);

// Reads and validates a handle file (see above); refuses anything malformed
// with the file name and what is wrong.
bool read_curve_handles(const std::string& path, const Eigen::MatrixXi& F, CurveHandles& handles,
                        std::string& error);
bool write_curve_handles(const std::string& path, const CurveHandles& handles,
                         const std::string& comment, std::string& error);

// Generates the handles on the template: V (#V by 3, the neutral template),
// F (#F by 3), landmarks68 (Multi-PIE 68 vertex ids). Brows, mouth (inner lip
// landmarks 60..67), outer lip contour (48..59) and nose (31..35, extended up
// the nostril wings) are shortest edge paths through landmarks; the eye
// contours are the boundary loops of the eye openings cut at their corners;
// the silhouette is the front-view outline of the head without ears and
// neck (jaw and chin below), the ears their front-view outer rims.
// Deterministic.
bool curve_handles_generate(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                            const std::vector<int>& landmarks68, CurveHandles& handles,
                            std::string& error);

}  // namespace s2f::geom
