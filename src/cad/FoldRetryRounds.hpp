// The order of the fold retry's runs (PatchJob::remeshUncrossed), apart from the
// remeshing itself so that it can be tested alone.
#pragma once

#include <utility>
#include <vector>

#include "remesh/RemeshOptions.hpp"

namespace remesh6d {

// `retry(boxes)` remeshes the patch from its start with the split guard inside
// `boxes` (empty: on the whole patch) and returns the boxes of the triangles
// that still cross in its result (none when it failed). Starting from `boxes`,
// those of the first result's crossing triangles: at most `maxRounds` box
// retries, each adding the boxes the one before left, stopping when none are
// left or no fewer triangles cross; then, always, one whole-patch retry.
// Returns the number of box retries run.
template <class Retry>
int runFoldRetryRounds(std::vector<GuardBox> boxes, int maxRounds, Retry&& retry) {
  std::size_t crossingBefore = boxes.size();  // triangles that crossed in the last result
  int rounds = 0;
  while (rounds < maxRounds) {
    const std::vector<GuardBox> more = retry(boxes);
    ++rounds;
    if (more.empty() || more.size() >= crossingBefore) break;  // none left (or failed), no progress
    crossingBefore = more.size();
    boxes.insert(boxes.end(), more.begin(), more.end());
  }
  // Always, even after a box retry without crossings: on block.stp's surface
  // 83 the box retry left 98.3% of the triangles good, the whole-patch one 99%.
  retry(std::vector<GuardBox>{});
  return rounds;
}

}  // namespace remesh6d
