// The judge's Gmsh side: mesh files read as soups, CAD models as references
// (checked against the exact sphere), and the `stats` command end to end.
#include <doctest/doctest.h>
#include <gmsh.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "CadTestUtil.hpp"
#include "cad/CadRemesher.hpp"
#include "cad/GmshSession.hpp"
#include "cad/MeshReader.hpp"
#include "geometry/analytic/AnalyticModel.hpp"
#include "judge/AnalyticReference.hpp"
#include "judge/MeshJudge.hpp"
#include "judge/cad/StatsCommand.hpp"
#include "metric/Metric6D.hpp"

using namespace remesh6d;
namespace fs = std::filesystem;

namespace {

fs::path judgeScratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("remesh6d_judge_tests_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The unit sphere as a BREP, and Gmsh's own mesh of it at `size` as .msh.
void writeSphere(const fs::path& brep, const fs::path& msh, double size) {
  GmshSession session(0);
  gmsh::model::add("sphere");
  gmsh::model::occ::addSphere(0, 0, 0, 1);
  gmsh::model::occ::synchronize();
  gmsh::write(brep.string());
  gmsh::option::setNumber("Mesh.MeshSizeMin", size);
  gmsh::option::setNumber("Mesh.MeshSizeMax", size);
  gmsh::model::mesh::generate(2);
  gmsh::write(msh.string());
}

// The "min 6D angle" values of the .msh at `path`, in the order of its triangles
// (gmsh::model::mesh::getElements(2)), with each triangle's centroid.
struct ViewValues {
  std::vector<double> values;
  std::vector<Vec3> centroids;
};
ViewValues readView(const std::string& path) {
  gmsh::clear();
  gmsh::open(path);
  std::vector<int> views;
  gmsh::view::getTags(views);
  REQUIRE(views.size() == 1);
  std::string name;
  gmsh::option::getString("View[0].Name", name);
  CHECK(name == "min 6D angle");
  const test::ViewData view = test::viewData(views[0]);
  CHECK(view.type == "ElementData");
  CHECK(view.components == 1);
  const std::map<std::size_t, double>& byTag = view.byTag;
  ViewValues out;
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> elements, nodes;
  gmsh::model::mesh::getElements(types, elements, nodes, 2, -1);
  for (std::size_t k = 0; k < types.size(); ++k) {
    REQUIRE(types[k] == 2);  // 3-node triangles only
    for (std::size_t e = 0; e < elements[k].size(); ++e) {
      const auto it = byTag.find(elements[k][e]);
      REQUIRE(it != byTag.end());
      out.values.push_back(it->second);
      Vec3 c = Vec3::Zero();
      for (int i = 0; i < 3; ++i) {
        std::vector<double> x, uv;
        gmsh::model::mesh::getNode(nodes[k][3 * e + i], x, uv);
        c += Vec3(x[0], x[1], x[2]) / 3.0;
      }
      out.centroids.push_back(c);
    }
  }
  CHECK(out.values.size() == byTag.size());  // one value per triangle, no other
  return out;
}

int runStats(std::vector<std::string> args) {
  args.insert(args.begin(), {"remesh6d", "stats"});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return runStatsCommand(static_cast<int>(argv.size()), argv.data());
}

}  // namespace

TEST_CASE("judge/cad: a Gmsh sphere mesh read back, judged against CAD and exact sphere") {
  const fs::path dir = judgeScratch("sphere");
  const fs::path brep = dir / "sphere.brep", msh = dir / "sphere.msh", stl = dir / "sphere.stl";
  writeSphere(brep, msh, 0.15);

  GmshSession session(0);
  const TriangleSoup mesh = readTriangleMesh(msh.string());
  REQUIRE(mesh.triangles.size() > 500);
  const TopologyFigures t = meshTopology(mesh);
  // Gmsh shares the seam and pole nodes: one closed sphere.
  CHECK(t.boundaryEdges == 0);
  CHECK(t.nonManifoldEdges == 0);
  CHECK(t.components == 1);
  CHECK(t.eulerCharacteristic == 2);
  CHECK(t.duplicateNodes == 0);
  for (const Vec3& p : mesh.points) CHECK(std::abs(p.norm() - 1.0) < 1e-9);

  const AnalyticModel exact = makeAnalyticModel("sphere");
  JudgeOptions o;
  o.surfaceSamples = 100000;
  o.anisotropy = 1.0;
  const JudgeFigures a = judgeMesh(mesh, makeAnalyticReference(exact), o);

  const CadReference cad(brep.string());
  CHECK(cad.patches() == 1);
  CHECK(cad.sampleSize() == doctest::Approx(2.0 * std::sqrt(3.0) / 100.0).epsilon(1e-2));
  // Exact closest points and outward normals off and on the surface.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  double worst = 0.0, worstNormal = 0.0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    if (p.norm() < 0.2) continue;
    const SurfacePoint s = cad.closestPoint(p, nullptr);
    worst = std::max(worst, (s.x - p.normalized()).norm());
    worstNormal = std::max(worstNormal, (s.n - p.normalized()).norm());
  }
  CHECK(worst < 1e-7);
  CHECK(worstNormal < 1e-6);
  const auto samples = cad.sample(50000);
  double area = 0.0, off = 0.0;
  for (const auto& s : samples) {
    area += s.weight;
    off = std::max(off, std::abs(s.x.norm() - 1.0));
  }
  CHECK(samples.size() >= 50000);
  CHECK(off < 1e-7);
  CHECK(area == doctest::Approx(4.0 * kPi).epsilon(1e-3));

  const JudgeFigures c = judgeMesh(mesh, cad.reference(), o);
  MESSAGE("Gmsh sphere mesh, " << mesh.triangles.size() << " triangles: Hausdorff exact "
                               << a.hausdorff << " / CAD " << c.hausdorff << ", RMS exact "
                               << a.meshToSurface.rms << " / CAD " << c.meshToSurface.rms
                               << ", inverted " << a.inverted << " / " << c.inverted
                               << ", judged in " << a.seconds << " s / " << c.seconds << " s");
  CHECK(c.hausdorff == doctest::Approx(a.hausdorff).epsilon(1e-3));
  CHECK(c.meshToSurface.max == doctest::Approx(a.meshToSurface.max).epsilon(1e-6));
  CHECK(c.meshToSurface.rms == doctest::Approx(a.meshToSurface.rms).epsilon(1e-6));
  CHECK(c.inverted == a.inverted);
  CHECK(c.normalMaxUnorientedDeg == doctest::Approx(a.normalMaxUnorientedDeg).epsilon(1e-6));
  CHECK(c.angle6DMinDeg == doctest::Approx(a.angle6DMinDeg).epsilon(1e-6));
  // Chord error of a mesh of size 0.15 on the unit sphere: about h^2 / 8.
  CHECK(a.hausdorff > 0.15 * 0.15 / 8 / 3);
  CHECK(a.hausdorff < 0.15 * 0.15);

  // The same mesh through STL (no entities, nodes per triangle merged by Gmsh or not:
  // the triangle count is what survives).
  gmsh::open(msh.string());
  gmsh::write(stl.string());
  const TriangleSoup fromStl = readTriangleMesh(stl.string());
  CHECK(fromStl.triangles.size() == mesh.triangles.size());
}

TEST_CASE("judge/cad: sphere_rhino.igs, points next to its degenerate poles and a mesh of it") {
  // Rhino's unit sphere: one closed, non-periodic-in-v B-spline face whose rows
  // v = vmin and v = vmax collapse to the poles (Su = 0 there). A closest point
  // across a pole from the hint (u + pi) was answered with the pole itself:
  // Newton stopped there, the u gradient being zero and v held by its bound.
  const std::string model = std::string(REMESH6D_CAD_INPUTS) + "/sphere_rhino.igs";
  const fs::path dir = judgeScratch("sphere_rhino");
  const fs::path msh = dir / "sphere_rhino.msh";
  {
    // Gmsh's own mesh of the model, as scripts/compare makes it (uniform 8k):
    // sampled next to the poles, it was judged at 9x its exact chord error.
    GmshSession session(0);
    gmsh::open(model);
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.0503488);
    gmsh::model::mesh::generate(2);
    gmsh::write(msh.string());
  }
  GmshSession session(0);
  // Read before the reference is loaded: reading replaces Gmsh's current model.
  const TriangleSoup mesh = readTriangleMesh(msh.string());
  REQUIRE(mesh.triangles.size() > 10000);
  const CadReference cad(model);
  REQUIRE(cad.patches() == 1);
  double worst = 0.0;
  Vec3 worstAt = Vec3::Zero();
  for (double pole : {-1.0, 1.0})
    for (double theta : {1e-4, 1e-3, 0.003, 0.01, 0.02, 0.05})
      for (int k = 0; k < 16; ++k)
        for (double r : {0.99, 1.0, 1.01}) {
          const double phi = 2.0 * kPi * (k + 0.3) / 16.0;
          const Vec3 p = r * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                  pole * std::cos(theta));
          const double d = (cad.closestPoint(p, nullptr).x - p.normalized()).norm();
          if (d > worst) {
            worst = d;
            worstAt = p;
          }
        }
  INFO("worst at " << worstAt.transpose());
  CHECK(worst < 1e-6);

  JudgeOptions o;
  o.surfaceSamples = 200000;
  const JudgeFigures exact = judgeMesh(mesh, makeAnalyticReference(makeAnalyticModel("sphere")), o);
  const JudgeFigures c = judgeMesh(mesh, cad.reference(), o);
  MESSAGE("sphere_rhino, Gmsh mesh of " << mesh.triangles.size() << " triangles: mesh to surface "
                                        << c.meshToSurface.max << " (exact sphere "
                                        << exact.meshToSurface.max << "), Hausdorff " << c.hausdorff
                                        << " (exact " << exact.hausdorff << ")");
  CHECK(c.meshToSurface.max == doctest::Approx(exact.meshToSurface.max).epsilon(0.02));
  CHECK(c.hausdorff == doctest::Approx(exact.hausdorff).epsilon(0.02));
}

TEST_CASE("judge/cad: a filleted box from cad_inputs, Gmsh's mesh is closed and close") {
  const std::string model = std::string(REMESH6D_CAD_INPUTS) + "/filleted_box.brep";
  const fs::path dir = judgeScratch("box");
  const fs::path msh = dir / "box.msh";
  {
    GmshSession session(0);
    gmsh::open(model);
    double x0, y0, z0, x1, y1, z1;
    gmsh::model::getBoundingBox(-1, -1, x0, y0, z0, x1, y1, z1);
    const double size = Vec3(x1 - x0, y1 - y0, z1 - z0).norm() / 40;
    gmsh::option::setNumber("Mesh.MeshSizeMin", size);
    gmsh::option::setNumber("Mesh.MeshSizeMax", size);
    gmsh::model::mesh::generate(2);
    gmsh::write(msh.string());
  }
  GmshSession session(0);
  const TriangleSoup mesh = readTriangleMesh(msh.string());
  const CadReference cad(model);
  JudgeOptions o;
  o.surfaceSamples = 100000;
  const JudgeFigures f = judgeMesh(mesh, cad.reference(), o);
  MESSAGE("filleted box, " << mesh.triangles.size() << " triangles, " << cad.patches()
                           << " patches: Hausdorff " << f.hausdorff << " ("
                           << f.hausdorff / f.diagonal << " of diagonal), RMS "
                           << f.meshToSurface.rms << ", normal max (unoriented) "
                           << f.normalMaxUnorientedDeg << " deg, " << f.seconds << " s");
  CHECK(f.topology.boundaryEdges == 0);
  CHECK(f.topology.nonManifoldEdges == 0);
  CHECK(f.topology.components == 1);
  CHECK(f.topology.eulerCharacteristic == 2);
  CHECK(f.hausdorff > 0.0);
  CHECK(f.hausdorff < 0.01 * f.diagonal);
  CHECK(f.meshToSurface.rms < f.meshToSurface.max);
  CHECK(f.normalMaxUnorientedDeg < 45.0);
  CHECK(f.referenceArea == doctest::Approx(f.meshArea).epsilon(0.01));
  // CadReference::closest answers by distance, facing and patch number, not by
  // the order it met the patches in: the same figures on 1 and 2 threads (the
  // RMS up to the order of its sum, which the threads split).
  o.threads = 1;
  const JudgeFigures one = judgeMesh(mesh, cad.reference(), o);
  o.threads = 2;
  const JudgeFigures two = judgeMesh(mesh, cad.reference(), o);
  CHECK(one.hausdorff == two.hausdorff);
  CHECK(one.meshToSurface.rms == doctest::Approx(two.meshToSurface.rms).epsilon(1e-12));
  CHECK(one.surfaceToMesh.max == two.surfaceToMesh.max);
  CHECK(one.normalMaxDeg == two.normalMaxDeg);
  CHECK(one.inverted == two.inverted);
}

TEST_CASE("judge/cad: remesh6d stats end to end, and its one-line errors") {
  const fs::path dir = judgeScratch("stats");
  const fs::path brep = dir / "sphere.brep", msh = dir / "sphere.msh";
  writeSphere(brep, msh, 0.3);
  const fs::path json = dir / "out.json";
  CHECK(runStats({msh.string(), "--surface", "sphere", "--report", json.string(), "-s", "1",
                  "--size", "0.3", "-q", "--samples", "20000"}) == 0);
  std::ifstream in(json);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str().find("\"hausdorff\"") != std::string::npos);
  CHECK(text.str().find("\"length_median\"") != std::string::npos);
  CHECK(runStats({msh.string(), "--ref", brep.string(), "-q", "--samples", "20000"}) == 0);
  CHECK(runStats({msh.string(), "--ref", msh.string(), "-q", "--samples", "20000"}) == 0);

  // Failures: exit 2.
  CHECK(runStats({msh.string()}) == 2);                                    // no reference
  CHECK(runStats({(dir / "nope.msh").string(), "--surface", "f3"}) == 2);  // missing file
  CHECK(runStats({msh.string(), "--surface", "f9"}) == 2);                 // unknown surface
  CHECK(runStats({msh.string(), "--surface", "f3", "-s", "x"}) == 2);      // not a number
  CHECK(runStats({msh.string(), "--surface", "f3", "--size", "1"}) == 2);  // --size without -s
  CHECK(runStats({msh.string(), "--ref", (dir / "none.step").string()}) == 2);
  {
    std::ofstream garbage(dir / "garbage.msh");
    garbage << "not a mesh\n";
  }
  CHECK(runStats({(dir / "garbage.msh").string(), "--surface", "sphere"}) == 2);
  CHECK(runStats({"--help"}) == 0);
}

TEST_CASE(
    "judge/cad: coincident faces of touching solids are judged by the face each triangle faces") {
  // Two unit cubes side by side, not glued: at x = 1 two faces lie on each other,
  // outward +x for the first cube and -x for the second.
  const fs::path dir = judgeScratch("touching");
  const fs::path brep = dir / "cubes.brep";
  {
    GmshSession session(0);
    gmsh::model::add("cubes");
    gmsh::model::occ::addBox(0, 0, 0, 1, 1, 1);
    gmsh::model::occ::addBox(1, 0, 0, 1, 1, 1);
    gmsh::model::occ::synchronize();
    gmsh::write(brep.string());
  }
  GmshSession session(0);
  const CadReference cad(brep.string());
  // A triangle of each face at x = 1, each wound outward for its own cube.
  TriangleSoup mesh;
  mesh.points = {Vec3(1, 0.2, 0.2), Vec3(1, 0.8, 0.2), Vec3(1, 0.2, 0.8),
                 Vec3(1, 0.3, 0.3), Vec3(1, 0.9, 0.3), Vec3(1, 0.3, 0.9)};
  mesh.triangles = {{0, 1, 2}, {3, 5, 4}};
  CHECK(((mesh.points[1] - mesh.points[0]).cross(mesh.points[2] - mesh.points[0])).x() > 0);
  CHECK(((mesh.points[5] - mesh.points[3]).cross(mesh.points[4] - mesh.points[3])).x() < 0);
  JudgeOptions o;
  o.surfaceSamples = 1000;
  const JudgeFigures f = judgeMesh(mesh, cad.reference(), o);
  CHECK(f.inverted == 0);
  CHECK(f.normalMaxDeg < 1e-6);
  // Asked with a direction, the reference gives the sheet that faces it.
  const Vec3 c(1, 0.5, 0.5);
  CHECK(cad.closestPointFacing(c, Vec3(1, 0, 0)).n.x() == doctest::Approx(1.0));
  CHECK(cad.closestPointFacing(c, Vec3(-1, 0, 0)).n.x() == doctest::Approx(-1.0));
}

TEST_CASE("judge/cad: a point next to a folded corner is judged by the face it is next to") {
  // capot.brep's surface 15 folds at a CAD point (Su and Sv 1.2 degrees from
  // parallel): its sampled trim curves are coarse there in uv, and put this
  // point's projection, 0.0022 from the face, past a trim curve. Pulled back
  // into the face it was 0.25 away (session 16's judge), then 0.16 to the
  // face's nearest boundary curve; Gmsh's isInside puts it on the face.
  GmshSession session(0);
  const CadReference cad(std::string(REMESH6D_CAD_INPUTS) + "/capot.brep");
  const Vec3 p(387.3235169, -726.9281066, 756.6744667);
  const SurfacePoint q = cad.closestPointFacing(p, Vec3::Zero());
  CHECK((q.x - p).norm() < 0.003);
}

TEST_CASE("judge/cad: stats --view-output gives the remesher's own min 6D angle view") {
  // cube_cylinder has sharp curves: the triangles there show whether each corner
  // is lifted with its own patch's normal, as the remesher does.
  const fs::path dir = judgeScratch("view_output");
  const std::string input = std::string(REMESH6D_CAD_INPUTS) + "/cube_cylinder.step";
  const std::string ours = (dir / "ours.msh").string(), judged = (dir / "judged.msh").string();
  const std::string s = "2";  // not the default, so that a forgotten s would show
  double h = 0.0;
  {
    GmshSession session(0);
    CadRemeshOptions options;
    options.relativeSize = 0.08;
    options.threads = 2;
    options.remesh.anisotropy = std::stod(s);
    h = remeshCadFile(input, ours, options).used.scale;
  }
  // Without --h: the judge's h of a CAD reference is the remesher's.
  const fs::path json = dir / "judged.json";
  REQUIRE(runStats({ours, "--ref", input, "-s", s, "--view-output", judged, "--report",
                    json.string(), "-q", "--samples", "20000"}) == 0);
  std::stringstream text;
  text << std::ifstream(json).rdbuf();
  CHECK(text.str().find("\"mean_dimension\"") != std::string::npos);

  // The judge's h is the remesher's: passing it explicitly changes nothing.
  std::ostringstream hText;
  hText.precision(17);
  hText << h;
  const std::string again = (dir / "again.msh").string();
  REQUIRE(runStats({ours, "--ref", input, "-s", s, "--h", hText.str(), "--view-output", again, "-q",
                    "--samples", "20000"}) == 0);

  {
    GmshSession session(0);
    const ViewValues mine = readView(ours), theirs = readView(judged), third = readView(again);
    REQUIRE(mine.values.size() > 300);
    REQUIRE(theirs.values.size() == mine.values.size());
    REQUIRE(third.values.size() == mine.values.size());
    double worst = 0.0;
    for (std::size_t t = 0; t < mine.values.size(); ++t) {
      CHECK((mine.centroids[t] - theirs.centroids[t]).norm() < 1e-12);
      worst = std::max(worst, std::abs(mine.values[t] - theirs.values[t]));
      CHECK(third.values[t] == doctest::Approx(theirs.values[t]).epsilon(1e-9));
    }
    MESSAGE("cube_cylinder, " << mine.values.size() << " triangles, h = " << h
                              << ": largest difference " << worst << " deg");
    CHECK(worst < 1e-6);
  }

  // --view-output without -s: exit 2 and no file.
  const std::string none = (dir / "none.msh").string();
  CHECK(runStats({ours, "--ref", input, "--view-output", none, "-q"}) == 2);
  CHECK(runStats({ours, "--ref", input, "--h", "1", "-q"}) == 2);
  CHECK(!fs::exists(none));
}
