// The quality asked of a patch (exit status 1 when a patch misses it): 99% of the
// triangles at theta_min / 2 or better, not counting those a CAD corner forces.
#include <doctest/doctest.h>

#include <vector>

#include "report/MeshQuality.hpp"

using namespace remesh6d;

TEST_CASE("quality asked: 99% of the triangles at theta_min / 2, forced ones aside") {
  QualitySummary sound;
  sound.inverted = 0;  // measured: no inverted face
  // Five triangles, one of them at 10 degrees, against theta_min = 30: 80%.
  const std::vector<double> small{10.0, 40.0, 45.0, 50.0, 55.0};
  CHECK(goodShare(small, 30.0) == doctest::Approx(0.8));
  CHECK_FALSE(qualityReached(sound, small, 30.0));
  // The 10-degree one is the one triangle in a CAD corner of 10 degrees: no mesh
  // avoids it, and the four others are all good.
  CHECK(goodShare(small, 30.0, 1) == doctest::Approx(1.0));
  CHECK(qualityReached(sound, small, 30.0, 1));
  // A forced triangle excuses itself only: a second bad one still counts.
  const std::vector<double> two{10.0, 12.0, 45.0, 50.0, 55.0};
  CHECK(goodShare(two, 30.0, 1) == doctest::Approx(0.75));
  CHECK_FALSE(qualityReached(sound, two, 30.0, 1));
  // An inverted face is never excused.
  QualitySummary inverted;
  inverted.inverted = 1;
  CHECK_FALSE(qualityReached(inverted, small, 30.0, 1));
  // Every triangle forced: nothing left to miss the quality.
  CHECK(goodShare({5.0}, 30.0, 1) == doctest::Approx(1.0));
}
