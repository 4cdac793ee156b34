// Drawing conventions (training augmentation beyond the paper's): people draw
// a face with different lines than the renderer does. Two passes over a
// rendered sketch's lines, each draw from one Rng so a seed gives one sketch:
//   drawing_conventions: which labelled curves are drawn and how far (the
//     silhouette as the whole head or the face only from the hairline down,
//     ears left out, the nose's base only, eyes and lips as single lines,
//     optionally the outline drawn as the jaw inside the silhouette); the
//     shape code is fitted to the lines after this pass;
//   drawing_strokes: how they are drawn, for the picture only (a hairline
//     across an open silhouette, eyelid creases, nostrils, strokes broken
//     into pieces, overdrawn, misplaced, one pen width from 1 to 4 pixels;
//     optionally lines no curve handle describes: pupils, brows drawn
//     twice or as a closed shape, nasolabial folds).
#pragma once
#include <string>
#include <vector>

#include "base/rng.h"
#include "geom/sketch/augment_sketch.h"
#include "geom/sketch/curve_handles.h"

namespace s2f::geom {

struct ConventionParams {
  double face_only = 0.3;          // silhouette cut at a hairline, open at the top
  double hairline_drawn = 0.5;     // of those: a hairline drawn across the top
  double drop_ears = 0.3;
  double nose_base_only = 0.25;    // the bridge left out
  double nostrils = 0.3;
  double single_line_eyes = 0.25;  // upper lids only
  double eye_creases = 0.2;        // a crease above each upper lid
  double single_line_lips = 0.3;   // the outer lip contour left out
  double broken = 0.3;             // per curve: cut into 2-3 pieces with small gaps
  double overdrawn = 0.15;         // per curve: drawn again, offset by a pixel or two
  double misplaced_px = 1.5;       // s.d. of a whole curve's shift
  double width[2] = {1.2, 4.2};    // pen width, uniform, one per sketch
  // The outline drawn as the face's jaw (landmarks 0-16, inside the head's
  // silhouette) closed by a hairline arc, the silhouette and ears left out
  // of the labels. Off by default and drawn from the stream only when on,
  // so data version 2's sketches stay as they were (train --jaw-outline).
  double jaw_outline = 0;
  // Lines people draw that no curve handle describes, for the picture only:
  // each of pupils (a ring or a dot in each eye), double brows (a second
  // edge 2-4 px above each brow, or the two closed into one shape) and
  // nasolabial folds (nose wing to past the mouth corner) drawn with this
  // probability. Off by default and drawn from the stream only when on, after
  // every other draw (train --extra-lines).
  double extra_lines = 0;
  // The ears drawn by the common rule for drawing heads, between the brows'
  // and the nose base's height against the outline (C-shaped arcs), instead
  // of where ICT's ears project (lower: from below the upper lids to near
  // the mouth); the ears leave the labels. Off by default and drawn from
  // the stream only when on, after the jaw outline (train --rule-ears).
  double rule_ears = 0;
};

// Parameters with every convention off but `name` (one of convention_names(),
// always on); false for an unknown name. For pictures of each convention.
bool convention_params_only(const std::string& name, ConventionParams& p);
const std::vector<std::string>& convention_names();

// The conventions' random stream for a sketch of augmentation seed `seed`
// (structural pass; the stroke pass uses convention_seed(seed) + 1).
inline uint64_t convention_seed(uint64_t seed) { return seed ^ 0xc0417e1710115ull; }

// Structural conventions on labelled `lines` (handles: the curves' names;
// jaw: the projected jaw contour, landmarks 0-16 in order, or empty: no
// jaw_outline).
void drawing_conventions(const ConventionParams& p, const CurveHandles& handles, const Eigen::MatrixX2d& jaw,
                         Rng& rng, SketchLines& lines);

// Stroke conventions: lines for the picture (their labels are not meant for a fit).
void drawing_strokes(const ConventionParams& p, const CurveHandles& handles, Rng& rng, SketchLines& lines);

}  // namespace s2f::geom
