// A picture's ink in 8-connected pieces: how many strokes a gesture holds,
// and how much of a sketch forms lines rather than specks.
#pragma once
#include <vector>

#include "geom/mesh/image.h"

namespace s2f::geom {

// The pixel count of each 8-connected piece of ink (first channel darker
// than 128), in the order of each piece's first pixel in row-major scan.
std::vector<int> ink_component_sizes(const Image& image);

}  // namespace s2f::geom
