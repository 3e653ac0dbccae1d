// Operation counts and timings of a remesh, summed over patches.
#pragma once

#include <cstdint>

namespace remesh6d {

struct RemeshStats {
  std::int64_t flips = 0;
  std::int64_t splits = 0;
  std::int64_t collapses = 0;
  std::int64_t moves = 0;
  std::int64_t flipGuardHits = 0;   // FLIPEDGES calls stopped by the flip budget
  std::int64_t splitGuardHits = 0;  // SAMPLING runs stopped by the split budget
  double samplingSeconds = 0.0;
  double optimizingSeconds = 0.0;

  RemeshStats& operator+=(const RemeshStats& o) {
    flips += o.flips;
    splits += o.splits;
    collapses += o.collapses;
    moves += o.moves;
    flipGuardHits += o.flipGuardHits;
    splitGuardHits += o.splitGuardHits;
    samplingSeconds += o.samplingSeconds;
    optimizingSeconds += o.optimizingSeconds;
    return *this;
  }
};

}  // namespace remesh6d
