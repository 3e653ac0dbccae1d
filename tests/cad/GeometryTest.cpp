#include <doctest/doctest.h>

#include <cmath>
#include <thread>

#include "CadTestUtil.hpp"
#include "cad/GmshCurve.hpp"
#include "cad/GmshSession.hpp"
#include "cad/GmshSurface.hpp"

using namespace remesh6d;

namespace {

// The patch node nearest to p: the hint a remesher would have.
Vec2 nearestUV(const CadPatch& patch, const Vec3& p) {
  const CadPatch::Node* best = &patch.nodes[0];
  for (const auto& n : patch.nodes)
    if ((n.x - p).norm() < (best->x - p).norm()) best = &n;
  return best->uv;
}

// A 2 x 2 plate with a hole of radius 0.5 at its centre, meshed and extracted.
CadModelData plateWithHole(const char* name) {
  return test::buildMeshAndExtract(name, [] {
    gmsh::model::occ::addRectangle(0, 0, 0, 2, 2, 1);
    gmsh::model::occ::addDisk(1, 1, 0, 0.5, 0.5, 2);
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> map;
    gmsh::model::occ::cut({{2, 1}}, {{2, 2}}, out, map);
  });
}

}  // namespace

TEST_CASE("cylinder: exact projection from a hint, outward normal, seam") {
  GmshSession session(0);
  const CadModelData model = test::buildMeshAndExtract(
      "cylinder", [] { gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, 2, 1); });
  const CadPatch& side = test::patchOfType(model, "Cylinder");
  CHECK((side.periodicU || side.periodicV));
  const GmshSurface surface(side);
  for (double angle : {0.3, 1.7, 3.0, -0.01, 0.01, 6.2}) {
    for (double z : {0.1, 1.0, 1.9}) {
      const Vec3 p(1.7 * std::cos(angle), 1.7 * std::sin(angle), z);
      const Vec2 hint = nearestUV(side, p);
      const SurfacePoint q = surface.closestPoint(p, &hint);
      CAPTURE(angle);
      CHECK((q.x - Vec3(std::cos(angle), std::sin(angle), z)).norm() < 1e-10);
      CHECK(q.n.dot(Vec3(std::cos(angle), std::sin(angle), 0)) > 1 - 1e-9);
      // Without a hint too.
      CHECK((surface.closestPoint(p, nullptr).x - q.x).norm() < 1e-10);
    }
  }
  // Across the seam: a hint on one side, the answer on the other.
  const Vec2 span = side.uvMax - side.uvMin;
  const int dir = side.periodicU ? 0 : 1;
  Vec2 a = 0.5 * (side.uvMin + side.uvMax), b = a;
  a[dir] = side.uvMin[dir] + 0.02 * span[dir];
  b[dir] = side.uvMax[dir] - 0.02 * span[dir];
  const Vec2 mid = surface.blendParameters(a, b, 0.5);
  const SurfacePoint m = surface.evaluate(mid);
  const SurfacePoint pa = surface.evaluate(a), pb = surface.evaluate(b);
  // The blend goes the short way: its point is next to both ends.
  CHECK((m.x - pa.x).norm() < 0.2);
  CHECK((m.x - pb.x).norm() < 0.2);
  const SurfacePoint across = surface.closestPoint(1.5 * pb.x - Vec3(0, 0, 0.5 * pb.x.z()), &a);
  CHECK((across.x - pb.x).norm() < 1e-9);
}

TEST_CASE("sphere: exact projection, poles, outward normal") {
  GmshSession session(0);
  const CadModelData model =
      test::buildMeshAndExtract("sphere", [] { gmsh::model::occ::addSphere(0, 0, 0, 2); });
  REQUIRE(model.patches.size() == 1);
  const GmshSurface surface(model.patches[0]);
  for (const Vec3& dir : {Vec3(1, 2, 3), Vec3(-1, 0.2, 0.1), Vec3(0, 0, 1), Vec3(1e-6, 0, -1),
                          Vec3(0.3, -0.1, 0.95)}) {
    const Vec3 p = 3.0 * dir.normalized();
    const Vec2 hint = nearestUV(model.patches[0], p);
    const SurfacePoint q = surface.closestPoint(p, &hint);
    CAPTURE(dir.transpose());
    CHECK((q.x - 2.0 * dir.normalized()).norm() < 1e-9);
    CHECK(q.n.dot(dir.normalized()) > 1 - 1e-6);
  }
}

TEST_CASE("cone: the apex has no normal (zero), a sphere's pole has its own") {
  GmshSession session(0);
  const CadModelData model =
      test::buildMeshAndExtract("cone", [] { gmsh::model::occ::addCone(0, 0, 0, 0, 0, 2, 1, 0); });
  const CadPatch& side = test::patchOfType(model, "Cone");
  const GmshSurface surface(side);
  const CadPatch::Node* apex = nullptr;
  for (const auto& n : side.nodes)
    if ((n.x - Vec3(0, 0, 2)).norm() < 1e-9) apex = &n;
  REQUIRE(apex != nullptr);
  CHECK(surface.evaluate(apex->uv).n.norm() == 0.0);
  // Elsewhere on the cone the normal is the exact one, (cos, sin, 1/2) / |.|.
  const SurfacePoint q = surface.closestPoint(Vec3(0.6, 0.0, 1.0), nullptr);
  CHECK(q.n.dot(Vec3(1.0, 0.0, 0.5).normalized()) > 1 - 1e-9);

  const CadModelData ball =
      test::buildMeshAndExtract("sphere", [] { gmsh::model::occ::addSphere(0, 0, 0, 2); });
  const GmshSurface sphere(ball.patches[0]);
  for (const auto& n : ball.patches[0].nodes)
    if (std::abs(std::abs(n.x.z()) - 2.0) < 1e-9) {
      CAPTURE(n.x.transpose());
      CHECK(sphere.evaluate(n.uv).n.dot(n.x.normalized()) > 1 - 1e-6);
    }
}

TEST_CASE("box: every patch is oriented outward") {
  GmshSession session(0);
  const CadModelData model =
      test::buildMeshAndExtract("box", [] { gmsh::model::occ::addBox(0, 0, 0, 1, 2, 3); });
  const Vec3 centre(0.5, 1, 1.5);
  for (const auto& patch : model.patches) {
    const GmshSurface surface(patch);
    for (const auto& t : patch.triangles) {
      const Vec3 a = patch.nodes[t[0]].x, b = patch.nodes[t[1]].x, c = patch.nodes[t[2]].x;
      const Vec3 n = (b - a).cross(c - a);
      CHECK(n.dot((a + b + c) / 3 - centre) > 0);
      CHECK(n.dot(surface.evaluate(patch.cornerUV[0][0]).n) > 0);
    }
  }
}

TEST_CASE("a box with a hole: the outer shell outward, the hole's faces into the hole") {
  GmshSession session(0);
  const CadModelData model = test::buildMeshAndExtract("holed", [] {
    gmsh::model::occ::addBox(0, 0, 0, 2, 2, 1, 1);
    gmsh::model::occ::addCylinder(1, 1, -1, 0, 0, 3, 0.5, 2);
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> map;
    gmsh::model::occ::cut({{3, 1}}, {{3, 2}}, out, map);
  });
  double volume = 0;
  for (const auto& patch : model.patches)
    for (const auto& t : patch.triangles)
      volume += patch.nodes[t[0]].x.dot(patch.nodes[t[1]].x.cross(patch.nodes[t[2]].x)) / 6;
  CHECK(volume == doctest::Approx(4 - kPi * 0.25).epsilon(0.02));
  const CadPatch& hole = test::patchOfType(model, "Cylinder");
  const GmshSurface surface(hole);
  const SurfacePoint q = surface.closestPoint(Vec3(1.2, 1, 0.5), nullptr);
  CHECK(q.n.dot(Vec3(-1, 0, 0)) > 0.99);  // towards the axis: out of the material
}

TEST_CASE("curves: closed circle chains and exact curve projection") {
  GmshSession session(0);
  const CadModelData model = test::buildMeshAndExtract(
      "cylinder2", [] { gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, 2, 1); });
  int circles = 0;
  for (const auto& c : model.curves) {
    std::string type;
    gmsh::model::getType(1, c.tag, type);
    if (type != "Circle") continue;
    ++circles;
    CHECK(c.closed);
    CHECK(c.nodes.front() == c.nodes.back());
    const GmshCurve curve(c);
    const double t = 0.5 * (c.t[0] + c.t[1]);
    const Vec3 p = 1.5 * curve.evaluate(t).x + Vec3(0, 0, 0.1);
    const CurvePoint q = curve.closestPoint(p, &c.t[0]);
    CHECK(std::abs(q.x.head<2>().norm() - 1) < 1e-12);
    CHECK((q.x - curve.evaluate(t).x).norm() < 1e-9);
    // Each side gives its own normal: the disk's is axial, the side's radial.
    for (int s : c.surfaces) {
      const auto& patch = *std::find_if(model.patches.begin(), model.patches.end(),
                                        [&](const CadPatch& p) { return p.tag == s; });
      const GmshCurveSide side(c.tag, s, patch.normalSign);
      const Vec3 n = side.normalAt(q);
      CHECK(n.norm() == doctest::Approx(1));
      CHECK((std::abs(n.z()) > 0.99 || std::abs(n.z()) < 0.01));
    }
  }
  CHECK(circles == 2);
}

TEST_CASE("trimmed face: projection stays on the face, not in its hole") {
  GmshSession session(0);
  const CadModelData model = plateWithHole("plate");
  REQUIRE(model.patches.size() == 1);
  const GmshSurface surface(model.patches[0]);
  // From a hint on the face at x = 0.3, a point above the hole's centre: the
  // answer must stay on the face (at the hole's rim or before it).
  const Vec3 start(0.3, 1, 0);
  const Vec2 hint = nearestUV(model.patches[0], start);
  const SurfacePoint on = surface.closestPoint(start, &hint);
  const SurfacePoint q = surface.closestPoint(Vec3(1, 1, 0.2), &on.uv);
  CHECK((q.x - Vec3(1, 1, 0)).norm() > 0.45);
  CHECK(surface.inside(q.uv));
}

TEST_CASE("trimmed face: points just past a trim curve are off the face") {
  // The trim test counts the trim curves crossed on the way to a classified
  // cell of its uv grid (256 x 256 over the parameter box). Each curve was
  // filed twice (both images of reparametrizeOnSurface, the same uv off a
  // seam), so one crossing counted twice, and a point in the hole within a
  // cell or two of its rim was on the face; crankarm's judge counted samples
  // there 0.08 from the face.
  GmshSession session(0);
  const CadModelData model = plateWithHole("plate_rim");
  REQUIRE(model.patches.size() == 1);
  const CadPatch& patch = model.patches[0];
  const GmshSurface surface(patch);
  const double cell = (patch.uvMax - patch.uvMin).maxCoeff() / 256.0;
  int wrong = 0, disagree = 0, tested = 0;
  for (int k = 0; k < 64; ++k) {
    const double a = 2.0 * kPi * (k + 0.5) / 64.0;
    for (const double r :
         {0.5 - 0.6 * cell, 0.5 - 1.5 * cell, 0.5 + 0.6 * cell, 0.5 + 1.5 * cell}) {
      const Vec3 x(1 + r * std::cos(a), 1 + r * std::sin(a), 0);
      std::vector<double> uv;
      gmsh::model::getParametrization(2, patch.tag, {x.x(), x.y(), x.z()}, uv);
      const bool onFace = r > 0.5;
      if (surface.inside(Vec2(uv[0], uv[1])) != onFace) ++wrong;
      if ((gmsh::model::isInside(2, patch.tag, uv) > 0) != onFace) ++disagree;
      ++tested;
    }
  }
  CHECK(tested == 256);
  CHECK(disagree == 0);  // Gmsh's own test, the reference
  CHECK(wrong == 0);
}

// Gmsh 4.8.4 has no documented thread-safety; the patch stage calls these from
// several threads at once, so this checks the ones it uses on BSpline faces.
TEST_CASE("Gmsh geometry queries from two threads agree with one thread") {
  GmshSession session(0);
  const std::string path = std::string(REMESH6D_CAD_INPUTS) + "/t20_data.step";
  loadCadFile(path);
  gmsh::vectorpair faces;
  gmsh::model::getEntities(faces, 2);
  // Reference values, one thread.
  const int samples = 4000;
  auto query = [&](int k, std::vector<double>& out) {
    const int tag = faces[k % faces.size()].second;
    std::vector<double> mn, mx, uv(2), x, d, d2, n;
    gmsh::model::getParametrizationBounds(2, tag, mn, mx);
    uv[0] = mn[0] + (mx[0] - mn[0]) * ((k * 37) % 101) / 100.0;
    uv[1] = mn[1] + (mx[1] - mn[1]) * ((k * 53) % 103) / 102.0;
    gmsh::model::getValue(2, tag, uv, x);
    gmsh::model::getDerivative(2, tag, uv, d);
    gmsh::model::getSecondDerivative(2, tag, uv, d2);
    gmsh::model::getNormal(tag, uv, n);
    out.assign(x.begin(), x.end());
    out.insert(out.end(), d.begin(), d.end());
    out.insert(out.end(), d2.begin(), d2.end());
    out.insert(out.end(), n.begin(), n.end());
    // The trimming test and the curve-to-surface map, as the patch stage uses them.
    out.push_back(gmsh::model::isInside(2, tag, uv));
    std::vector<int> up, down;
    gmsh::model::getAdjacencies(2, tag, up, down);
    if (!down.empty()) {
      std::vector<double> tmin, tmax, suv;
      gmsh::model::getParametrizationBounds(1, std::abs(down[0]), tmin, tmax);
      gmsh::model::reparametrizeOnSurface(1, std::abs(down[0]), {0.5 * (tmin[0] + tmax[0])}, tag,
                                          suv);
      out.insert(out.end(), suv.begin(), suv.end());
    }
  };
  std::vector<std::vector<double>> reference(samples);
  for (int k = 0; k < samples; ++k) query(k, reference[k]);
  std::atomic<int> mismatches{0};
  auto worker = [&](int offset) {
    std::vector<double> out;
    for (int round = 0; round < 5; ++round)
      for (int k = 0; k < samples; ++k) {
        const int i = (k + offset) % samples;
        query(i, out);
        if (out != reference[i]) ++mismatches;
      }
  };
  std::thread a(worker, 0), b(worker, samples / 2);
  a.join();
  b.join();
  CHECK(mismatches == 0);
}
