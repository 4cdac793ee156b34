// The rows of a search window about row `centre`, nearest first: step 0, 1,
// 2, 3, 4, ... gives centre, centre - 1, centre + 1, centre - 2, centre + 2,
// ... A search for the nearest ink visits them in this order, so that once
// ink is found the farther rows can be skipped unread.
#pragma once

namespace s2f::geom {

inline int outward_row(int centre, int step) { return step % 2 ? centre - (step + 1) / 2 : centre + step / 2; }

}  // namespace s2f::geom
