// What the corner repair and the curve node slides did, for the run's summary.
#pragma once

namespace remesh6d {

struct CornerRepairCounts {
  long edits = 0;  // curve edges split, or curve nodes taken off, in the rounds kept
  int rounds = 0;  // rounds kept
  int undone = 0;  // rounds undone
};

// What the curve node slides did (cad/CurveNodeSlide).
struct CurveSlideCounts {
  long nodes = 0;  // curve nodes tried, over all rounds
  long moved = 0;  // of those, moved (a node moved in two rounds counts twice)
  int rounds = 0;  // passes that moved a node
};

}  // namespace remesh6d
