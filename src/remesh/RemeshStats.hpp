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
  std::int64_t foldRetries = 0;     // CAD patches remeshed again for crossing triangles
  // Why operations were refused (diagnostics; each a plain counter).
  std::int64_t splitRefusedInverted = 0;     // a new face of the split would be inverted
  std::int64_t splitRefusedFoldGuard = 0;    // only the fold retry's stricter rule refuses it
  std::int64_t splitRefusedTrimmed = 0;      // the midpoint is off the face or on a vertex
  std::int64_t collapseRefusedTopology = 0;  // locked vertex or link condition
  std::int64_t collapseRefusedLength = 0;    // a new edge would be longer than allowed
  std::int64_t collapseRefusedInverted = 0;  // a surviving face would be inverted
  std::int64_t collapseRefusedFold = 0;      // a surviving face would fold over in 3D
  std::int64_t flipRefusedLength = 0;        // quality flip refused by the length clause
  std::int64_t flipDeferred = 0;             // needed but not flippable ((c) or (d))
  double samplingSeconds = 0.0;
  double optimizingSeconds = 0.0;

  RemeshStats& operator+=(const RemeshStats& o) {
    flips += o.flips;
    splits += o.splits;
    collapses += o.collapses;
    moves += o.moves;
    flipGuardHits += o.flipGuardHits;
    splitGuardHits += o.splitGuardHits;
    foldRetries += o.foldRetries;
    splitRefusedInverted += o.splitRefusedInverted;
    splitRefusedFoldGuard += o.splitRefusedFoldGuard;
    splitRefusedTrimmed += o.splitRefusedTrimmed;
    collapseRefusedTopology += o.collapseRefusedTopology;
    collapseRefusedLength += o.collapseRefusedLength;
    collapseRefusedInverted += o.collapseRefusedInverted;
    collapseRefusedFold += o.collapseRefusedFold;
    flipRefusedLength += o.flipRefusedLength;
    flipDeferred += o.flipDeferred;
    samplingSeconds += o.samplingSeconds;
    optimizingSeconds += o.optimizingSeconds;
    return *this;
  }
};

}  // namespace remesh6d
