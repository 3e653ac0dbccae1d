// What the corner repair did, for the run's summary (cad/CornerRepair).
#pragma once

namespace remesh6d {

struct CornerRepairCounts {
  long edits = 0;  // curve edges split, or curve nodes taken off, in the rounds kept
  int rounds = 0;  // rounds kept
  int undone = 0;  // rounds undone
};

}  // namespace remesh6d
