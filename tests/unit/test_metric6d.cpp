// 6D lengths, angles and areas of the embedding Phi(x) = (x, h s n(x)) against values
// computed by hand.
#include <doctest/doctest.h>

#include <cmath>

#include "geometry/analytic/AnalyticModel.hpp"
#include "metric/Metric6D.hpp"
#include "pipeline/AnalyticPipeline.hpp"
#include "remesh/RemeshOptions.hpp"

using namespace remesh6d;

namespace {
constexpr double kTol = 1e-12;
double deg(double radians) {
  return radians / kDegree;
}
}  // namespace

TEST_CASE("metric6d: normal weight is h * s") {
  RemeshOptions o;
  o.scale = 2.0;
  o.anisotropy = 1.5;
  CHECK(o.normalWeight() == doctest::Approx(3.0).epsilon(kTol));
  o.anisotropy = 0.0;
  CHECK(o.normalWeight() == 0.0);
  // h = mean bounding-box dimension: f1 is the ellipsoid 0.8, 0.8, 0.4, so
  // h = (1.6 + 1.6 + 0.8) / 3 = 4 / 3.
  const AnalyticModel f1 = makeAnalyticModel("f1");
  CHECK(f1.surface->boundingBox().meanDimension() == doctest::Approx(4.0 / 3.0).epsilon(1e-12));
}

TEST_CASE("metric6d: length of two points with known normals") {
  // a = 0, na = +z; b = (3, 0, 0), nb = +x. |b - a|^2 = 9, |nb - na|^2 = 2.
  const Vec3 a(0, 0, 0), na(0, 0, 1), b(3, 0, 0), nb(1, 0, 0);
  // h s = 2: |Phi(a) - Phi(b)|^2 = 9 + 4 * 2 = 17.
  const Metric6D m(2.0);
  CHECK(m.squaredLength(a, na, b, nb) == doctest::Approx(17.0).epsilon(kTol));
  CHECK(m.length(a, na, b, nb) == doctest::Approx(std::sqrt(17.0)).epsilon(kTol));
  CHECK(m.length(b, nb, a, na) == doctest::Approx(std::sqrt(17.0)).epsilon(kTol));
  // h s = 0.5: 9 + 0.25 * 2 = 9.5.
  CHECK(Metric6D(0.5).squaredLength(a, na, b, nb) == doctest::Approx(9.5).epsilon(kTol));
  // Opposite normals, same point: the length is 2 h s.
  CHECK(Metric6D(3.0).length(a, na, a, -na) == doctest::Approx(6.0).epsilon(kTol));
  // s = 0: the 3D length.
  CHECK(Metric6D(0.0).length(a, na, b, nb) == doctest::Approx(3.0).epsilon(kTol));
}

TEST_CASE("metric6d: equal normals give the 3D right triangle") {
  // 3-4-5 right triangle, all normals +z, h s = 5: the normal part vanishes.
  const Vec3 a(0, 0, 0), b(3, 0, 0), c(0, 4, 0), n(0, 0, 1);
  const Metric6D m(5.0);
  CHECK(m.length(a, n, b, n) == doctest::Approx(3.0).epsilon(kTol));
  CHECK(m.length(a, n, c, n) == doctest::Approx(4.0).epsilon(kTol));
  CHECK(m.length(b, n, c, n) == doctest::Approx(5.0).epsilon(kTol));
  double ang[3];
  m.angles(a, n, b, n, c, n, ang);
  CHECK(deg(ang[0]) == doctest::Approx(90.0).epsilon(1e-12));
  // At b: opposite the side 4 of hypotenuse 5: asin(4/5) = 53.130102354...
  CHECK(deg(ang[1]) == doctest::Approx(53.13010235415598).epsilon(1e-12));
  CHECK(deg(ang[2]) == doctest::Approx(36.86989764584402).epsilon(1e-12));
  CHECK(deg(m.minAngle(a, n, b, n, c, n)) == doctest::Approx(36.86989764584402).epsilon(1e-12));
  CHECK(m.area(a, n, b, n, c, n) == doctest::Approx(6.0).epsilon(kTol));
  CHECK(m.dot(a, n, b, n, c, n) == doctest::Approx(0.0));
}

TEST_CASE("metric6d: s = 0 gives the 3D values whatever the normals") {
  // Right isosceles triangle with wildly different normals.
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  const Vec3 na(0, 0, 1), nb(1, 0, 0), nc(0, -1, 0);
  const Metric6D m(0.0);
  CHECK(m.length(b, nb, c, nc) == doctest::Approx(std::sqrt(2.0)).epsilon(kTol));
  double ang[3];
  m.angles(a, na, b, nb, c, nc, ang);
  CHECK(deg(ang[0]) == doctest::Approx(90.0).epsilon(1e-12));
  CHECK(deg(ang[1]) == doctest::Approx(45.0).epsilon(1e-12));
  CHECK(deg(ang[2]) == doctest::Approx(45.0).epsilon(1e-12));
  CHECK(m.area(a, na, b, nb, c, nc) == doctest::Approx(0.5).epsilon(kTol));
}

TEST_CASE("metric6d: the normal part changes the angles") {
  // 3D: a = 0, b = (1,0,0), c = (0,1,0), angles 90, 45, 45.
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  SUBCASE("one tilted normal: 90, 60, 30") {
    // na = nb = +z, nc = +y, h s = 1.
    //   Phi(b) - Phi(a) = (1,0,0 | 0,0,0), Phi(c) - Phi(a) = (0,1,0 | 0,1,-1)
    //   dot = 0 (right angle at a kept), |ab|^2 = 1, |ac|^2 = 1 + 2 = 3,
    //   |bc|^2 = 2 + |nc - nb|^2 = 2 + 2 = 4.
    // Sides 1, sqrt 3, 2: angle at b = atan(sqrt 3) = 60, at c = 30.
    // Area = 1/2 * 1 * sqrt 3.
    const Vec3 na(0, 0, 1), nb(0, 0, 1), nc(0, 1, 0);
    const Metric6D m(1.0);
    CHECK(m.length(a, na, b, nb) == doctest::Approx(1.0).epsilon(kTol));
    CHECK(m.length(a, na, c, nc) == doctest::Approx(std::sqrt(3.0)).epsilon(kTol));
    CHECK(m.length(b, nb, c, nc) == doctest::Approx(2.0).epsilon(kTol));
    double ang[3];
    m.angles(a, na, b, nb, c, nc, ang);
    CHECK(deg(ang[0]) == doctest::Approx(90.0).epsilon(1e-12));
    CHECK(deg(ang[1]) == doctest::Approx(60.0).epsilon(1e-12));
    CHECK(deg(ang[2]) == doctest::Approx(30.0).epsilon(1e-12));
    CHECK(deg(m.minAngle(a, na, b, nb, c, nc)) == doctest::Approx(30.0).epsilon(1e-12));
    CHECK(m.area(a, na, b, nb, c, nc) == doctest::Approx(std::sqrt(3.0) / 2.0).epsilon(kTol));
    // The vertex order does not matter.
    CHECK(deg(m.minAngle(c, nc, a, na, b, nb)) == doctest::Approx(30.0).epsilon(1e-12));
  }
  SUBCASE("three different normals: acos(1/3) at a") {
    // na = +z, nb = +x, nc = +y, h s = 1.
    //   nb - na = (1,0,-1), nc - na = (0,1,-1): 6D dot at a = 0 + 1 = 1,
    //   |ab|^2 = |ac|^2 = 1 + 2 = 3, |bc|^2 = 2 + |nc - nb|^2 = 4.
    //   cos A = 1 / 3: A = 70.528779..., B = C = (180 - A) / 2 = 54.735610...
    //   Area = 1/2 sqrt(3 * 3 - 1) = sqrt 2.
    const Vec3 na(0, 0, 1), nb(1, 0, 0), nc(0, 1, 0);
    const Metric6D m(1.0);
    CHECK(m.dot(a, na, b, nb, c, nc) == doctest::Approx(1.0).epsilon(kTol));
    double ang[3];
    m.angles(a, na, b, nb, c, nc, ang);
    const double A = deg(std::acos(1.0 / 3.0));
    CHECK(A == doctest::Approx(70.52877936550931).epsilon(1e-12));
    CHECK(deg(ang[0]) == doctest::Approx(A).epsilon(1e-12));
    CHECK(deg(ang[1]) == doctest::Approx(0.5 * (180.0 - A)).epsilon(1e-12));
    CHECK(deg(ang[2]) == doctest::Approx(0.5 * (180.0 - A)).epsilon(1e-12));
    CHECK(deg(m.minAngle(a, na, b, nb, c, nc)) ==
          doctest::Approx(54.73561031724535).epsilon(1e-12));
    CHECK(m.area(a, na, b, nb, c, nc) == doctest::Approx(std::sqrt(2.0)).epsilon(kTol));
  }
  SUBCASE("the weight scales the normal part quadratically") {
    // Same as the first case with h s = 2: |ac|^2 = 1 + 4 * 2 = 9, |bc|^2 = 2 + 8 = 10,
    // right angle at a kept; angle at c = atan(1 / 3) = 18.434948...
    const Vec3 na(0, 0, 1), nb(0, 0, 1), nc(0, 1, 0);
    const Metric6D m(2.0);
    CHECK(m.length(a, na, c, nc) == doctest::Approx(3.0).epsilon(kTol));
    CHECK(m.length(b, nb, c, nc) == doctest::Approx(std::sqrt(10.0)).epsilon(kTol));
    CHECK(deg(m.minAngle(a, na, b, nb, c, nc)) ==
          doctest::Approx(18.43494882292201).epsilon(1e-12));
    CHECK(m.area(a, na, b, nb, c, nc) == doctest::Approx(1.5).epsilon(kTol));
  }
}

TEST_CASE("metric6d: area6 of a mesh sums the lifted triangles") {
  // Two triangles of the unit square, normals +z except the corner (1,1) with +x.
  // Triangle (0,0),(1,0),(1,1) with n = z, z, x; h s = 1:
  //   u = Phi(b) - Phi(a) = (1,0,0 | 0,0,0), v = Phi(c) - Phi(a) = (1,1,0 | 1,0,-1)
  //   |u|^2 = 1, |v|^2 = 4, u.v = 1: area = 1/2 sqrt(4 - 1) = sqrt(3) / 2.
  // Triangle (0,0),(1,1),(0,1) with n = z, x, z:
  //   u = (1,1,0 | 1,0,-1), v = (0,1,0 | 0,0,0): |u|^2 = 4, |v|^2 = 1, u.v = 1: sqrt(3) / 2.
  std::vector<TriMesh::Vertex> v = {TriMesh::makeVertex(Vec3(0, 0, 0), Vec3::UnitZ(), Vec2(0, 0)),
                                    TriMesh::makeVertex(Vec3(1, 0, 0), Vec3::UnitZ(), Vec2(1, 0)),
                                    TriMesh::makeVertex(Vec3(1, 1, 0), Vec3::UnitX(), Vec2(1, 1)),
                                    TriMesh::makeVertex(Vec3(0, 1, 0), Vec3::UnitZ(), Vec2(0, 1))};
  TriMesh mesh;
  mesh.build(std::move(v), {{0, 1, 2}, {0, 2, 3}});
  CHECK(area6(mesh, 1.0) == doctest::Approx(std::sqrt(3.0)).epsilon(kTol));
  CHECK(area6(mesh, 0.0) == doctest::Approx(1.0).epsilon(kTol));
  // L for n triangles of area sqrt(3)/4 L^2: with A6 = sqrt 3 and n = 4, L = 1.
  CHECK(lengthForTriangleCount(std::sqrt(3.0), 4) == doctest::Approx(1.0).epsilon(kTol));
}

TEST_CASE(
    "metric6d: a conical point (zero normal) lifts along each edge with its neighbour's normal") {
  // Apex a at the origin, no normal; b and c on a cone with different normals.
  const Vec3 a(0, 0, 0), none(0, 0, 0), b(3, 0, 0), nb(0, 0, 1), c(0, 4, 0), nc(1, 0, 0);
  const Metric6D m(2.0);
  // Edges into the apex keep their 3D length; b-c has 25 + 4 * 2 = 33.
  CHECK(m.squaredLength(a, none, b, nb) == doctest::Approx(9.0).epsilon(kTol));
  CHECK(m.squaredLength(c, nc, a, none) == doctest::Approx(16.0).epsilon(kTol));
  CHECK(m.squaredLength(b, nb, c, nc) == doctest::Approx(33.0).epsilon(kTol));
  // The triangle is the planar one with sides 3, 4, sqrt(33): the angle at the
  // apex from the law of cosines, its area (1/2) 3 4 sin(angle).
  const double cosA = (9.0 + 16.0 - 33.0) / (2.0 * 3.0 * 4.0);
  double angles[3];
  m.angles(a, none, b, nb, c, nc, angles);
  CHECK(angles[0] == doctest::Approx(std::acos(cosA)).epsilon(kTol));
  CHECK(angles[0] + angles[1] + angles[2] == doctest::Approx(kPi).epsilon(kTol));
  CHECK(m.area(a, none, b, nb, c, nc) ==
        doctest::Approx(6.0 * std::sqrt(1.0 - cosA * cosA)).epsilon(1e-12));
  CHECK(m.dot(a, none, b, nb, c, nc) == doctest::Approx(3.0 * 4.0 * cosA).epsilon(kTol));
}
