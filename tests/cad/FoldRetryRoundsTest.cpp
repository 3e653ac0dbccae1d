// The order of the fold retry's runs (cad/FoldRetryRounds.hpp), with a scripted
// stand-in for the remeshing: which guard boxes each run gets.
#include <doctest/doctest.h>

#include <vector>

#include "cad/FoldRetryRounds.hpp"

using namespace remesh6d;

namespace {

std::vector<GuardBox> someBoxes(std::size_t n) {
  return std::vector<GuardBox>(n, GuardBox{Vec3::Zero(), Vec3::Ones()});
}

// Answers run k with the k-th scripted count of boxes still crossing, and
// records how many boxes each run was guarded in (0: the whole patch).
struct ScriptedRetry {
  std::vector<std::size_t> leftAfter;
  std::vector<std::size_t> guardedIn;
  std::vector<GuardBox> operator()(const std::vector<GuardBox>& boxes) {
    guardedIn.push_back(boxes.size());
    const std::size_t k = guardedIn.size() - 1;
    return someBoxes(k < leftAfter.size() ? leftAfter[k] : 0);
  }
};

}  // namespace

TEST_CASE("fold retry rounds: the boxes grow while fewer triangles cross, then the whole patch") {
  SUBCASE("crossings left shrink to none: three box runs, each with the boxes added") {
    ScriptedRetry retry{{3, 1, 0}, {}};
    CHECK(runFoldRetryRounds(someBoxes(4), 3, retry) == 3);
    CHECK(retry.guardedIn == std::vector<std::size_t>{4, 7, 8, 0});
  }
  SUBCASE("none left after the first box run: straight to the whole patch") {
    ScriptedRetry retry{{0}, {}};
    CHECK(runFoldRetryRounds(someBoxes(4), 3, retry) == 1);
    CHECK(retry.guardedIn == std::vector<std::size_t>{4, 0});
  }
  SUBCASE("no fewer crossing than before: no second box run") {
    ScriptedRetry retry{{4}, {}};
    CHECK(runFoldRetryRounds(someBoxes(4), 3, retry) == 1);
    CHECK(retry.guardedIn == std::vector<std::size_t>{4, 0});
  }
  SUBCASE("always fewer, never none: the rounds stop at the most allowed") {
    ScriptedRetry retry{{3, 2, 1, 1}, {}};
    CHECK(runFoldRetryRounds(someBoxes(4), 3, retry) == 3);
    CHECK(retry.guardedIn == std::vector<std::size_t>{4, 7, 9, 0});
  }
}
