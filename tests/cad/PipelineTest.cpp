#include <doctest/doctest.h>
#include <gmsh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "CadTestUtil.hpp"
#include "cad/CadLoader.hpp"
#include "cad/CadRemesher.hpp"
#include "cad/FlatTetrahedra.hpp"
#include "cad/GmshSession.hpp"
#include "cad/MeshReader.hpp"
#include "cad/PatchStage.hpp"
#include "cad/VolumeMesher.hpp"
#include "judge/MeshJudge.hpp"

using namespace remesh6d;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CadRemeshOptions coarse(double relative, int threads) {
  CadRemeshOptions o;
  o.relativeSize = relative;
  o.threads = threads;
  return o;
}

// Largest distance of the nodes of (dim, tag) to that CAD entity.
double maxDistanceToEntity(int dim, int tag) {
  std::vector<std::size_t> ids;
  std::vector<double> xyz, param, closest;
  gmsh::model::mesh::getNodes(ids, xyz, param, dim, tag, false, false);
  if (ids.empty()) return 0.0;
  if (dim == 0) {
    gmsh::model::getValue(0, tag, {}, closest);
    return std::hypot(xyz[0] - closest[0], xyz[1] - closest[1], xyz[2] - closest[2]);
  }
  gmsh::model::getClosestPoint(dim, tag, xyz, closest, param);
  if (closest.size() != xyz.size()) return 1e300;
  double worst = 0.0;
  for (std::size_t i = 0; i < ids.size(); ++i)
    worst =
        std::max(worst, std::hypot(xyz[3 * i] - closest[3 * i], xyz[3 * i + 1] - closest[3 * i + 1],
                                   xyz[3 * i + 2] - closest[3 * i + 2]));
  return worst;
}

// A 10 x 10 x 0.05 plate as a .brep.
void writeThinPlate(const std::string& path) {
  gmsh::model::add("plate");
  gmsh::model::occ::addBox(0, 0, 0, 10, 10, 0.05);
  gmsh::model::occ::synchronize();
  gmsh::write(path);
  gmsh::clear();
}

// A curve of zero length (a pole's or an apex's degenerate edge): no line
// element can lie on it, for Gmsh's own mesher neither.
bool degenerateCurve(int tag, double diagonal) {
  std::vector<double> t0, t1, x;
  gmsh::model::getParametrizationBounds(1, tag, t0, t1);
  gmsh::model::getValue(1, tag, {t0[0], 0.5 * (t0[0] + t1[0]), t1[0]}, x);
  double spread = 0.0;
  for (int k = 1; k < 3; ++k)
    spread =
        std::max(spread, std::hypot(x[3 * k] - x[0], x[3 * k + 1] - x[1], x[3 * k + 2] - x[2]));
  return spread < 1e-9 * diagonal;
}

// Every CAD point, curve and surface has mesh, and its nodes lie on it
// (distance < 1e-7 of the model's diagonal).
void checkMeshOnEntities(double diagonal) {
  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities);
  for (const auto& [dim, tag] : entities) {
    if (dim > 2 || (dim == 1 && degenerateCurve(tag, diagonal))) continue;
    CAPTURE(dim);
    CAPTURE(tag);
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> elements, nodes;
    gmsh::model::mesh::getElements(types, elements, nodes, dim, tag);
    CHECK(!types.empty());
    CHECK(maxDistanceToEntity(dim, tag) < 1e-7 * diagonal);
  }
}

// Watertight and consistently oriented: every edge of the solid's boundary in
// exactly two triangles, once in each direction; no two nodes at one place.
void checkWatertight(int volume) {
  CAPTURE(volume);
  gmsh::vectorpair faces;
  gmsh::model::getBoundary({{3, volume}}, faces, false, false, false);
  std::map<std::pair<std::size_t, std::size_t>, int> directed;
  for (const auto& f : faces) {
    std::vector<std::size_t> tris, corners;
    gmsh::model::mesh::getElementsByType(2, tris, corners, std::abs(f.second));
    // A face listed with a negative tag bounds the volume reversed.
    for (std::size_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const std::size_t a = corners[3 * t + k], b = corners[3 * t + (k + 1) % 3];
        ++directed[f.second > 0 ? std::make_pair(a, b) : std::make_pair(b, a)];
      }
  }
  long unmatched = 0;
  for (const auto& [edge, count] : directed)
    if (count != 1 || directed.count({edge.second, edge.first}) != 1) ++unmatched;
  CHECK(unmatched == 0);
  std::set<std::array<double, 3>> positions;
  std::vector<std::size_t> ids;
  std::vector<double> xyz, param;
  gmsh::model::mesh::getNodes(ids, xyz, param, 3, volume, true, false);
  for (std::size_t i = 0; i < ids.size(); ++i)
    positions.insert({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
  CHECK(positions.size() == ids.size());
}

// Every CAD curve's line elements form one chain from its first point to its
// last (a closed curve: a loop).
void checkCurveChains(double diagonal) {
  gmsh::vectorpair curves;
  gmsh::model::getEntities(curves, 1);
  for (const auto& [dim, tag] : curves) {
    if (degenerateCurve(tag, diagonal)) continue;
    CAPTURE(tag);
    std::vector<std::size_t> lines, ends;
    gmsh::model::mesh::getElementsByType(1, lines, ends, tag);
    REQUIRE(!lines.empty());
    std::map<std::size_t, int> degree;
    for (std::size_t k = 0; k < ends.size(); ++k) ++degree[ends[k]];
    long odd = 0, wrong = 0;
    for (const auto& [node, d] : degree) {
      odd += d == 1;
      wrong += d > 2;
    }
    CHECK(wrong == 0);
    CHECK((odd == 0 || odd == 2));
    // One piece: every line is reached from the first one through shared nodes.
    std::map<std::size_t, std::vector<std::size_t>> linesAt;
    for (std::size_t k = 0; k < ends.size(); ++k) linesAt[ends[k]].push_back(k / 2);
    std::vector<char> reached(ends.size() / 2, 0);
    std::vector<std::size_t> stack{0};
    reached[0] = 1;
    std::size_t count = 1;
    while (!stack.empty()) {
      const std::size_t line = stack.back();
      stack.pop_back();
      for (const std::size_t node : {ends[2 * line], ends[2 * line + 1]})
        for (const std::size_t next : linesAt[node])
          if (!reached[next]) {
            reached[next] = 1;
            ++count;
            stack.push_back(next);
          }
    }
    CHECK(count == reached.size());
  }
}

}  // namespace

TEST_CASE("pipeline: conforming, watertight, on the entities, same bytes on 1 and 2 threads") {
  const fs::path dir = test::scratchDir("pipeline");
  const std::string input = std::string(REMESH6D_CAD_INPUTS) + "/cube_cylinder.step";
  const std::string one = (dir / "one.msh").string(), two = (dir / "two.msh").string();
  GmshSession session(0);
  const CadRemeshSummary s1 = remeshCadFile(input, one, coarse(0.08, 1));
  CHECK(s1.triangles > 0);
  CHECK(s1.patches.size() == 9);

  checkMeshOnEntities(s1.box.diagonal());
  for (int volume : {1, 2}) checkWatertight(volume);

  const CadRemeshSummary s2 = remeshCadFile(input, two, coarse(0.08, 2));
  CHECK(s2.threads == 2);
  CHECK(slurp(one) == slurp(two));

  // The output opens and shows the view.
  gmsh::open(one);
  std::vector<int> views;
  gmsh::view::getTags(views);
  CHECK(views.size() == 1);
}

TEST_CASE("pipeline: physical groups and entity tags survive; --volume gives tetrahedra") {
  const fs::path dir = test::scratchDir("pipeline_groups");
  const std::string geo = (dir / "box.geo").string(), out = (dir / "box.msh").string();
  std::ofstream(geo) << "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 2, 0.5};\n"
                        "Physical Surface(\"walls\", 7) = {1, 2, 3};\n"
                        "Physical Surface(\"rest\", 8) = {4, 5, 6};\n"
                        "Physical Volume(\"solid\", 9) = {1};\n";
  GmshSession session(0);
  CadRemeshOptions options = coarse(0.1, 2);
  options.volume = true;
  const CadRemeshSummary s = remeshCadFile(geo, out, options);
  CHECK(s.tetrahedra > 0);
  gmsh::open(out);
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups);
  CHECK(groups == gmsh::vectorpair{{2, 7}, {2, 8}, {3, 9}});
  std::vector<int> walls;
  gmsh::model::getEntitiesForPhysicalGroup(2, 7, walls);
  CHECK(walls == std::vector<int>{1, 2, 3});
  std::string name;
  gmsh::model::getPhysicalName(2, 7, name);
  CHECK(name == "walls");
  std::vector<std::size_t> tets, tetNodes;
  gmsh::model::mesh::getElementsByType(4, tets, tetNodes);
  CHECK(tets.size() == static_cast<std::size_t>(s.tetrahedra));
  CHECK(s.flatTetrahedra == 0);
}

TEST_CASE("pipeline: a tetrahedron is flat when its corners are coplanar, to rounding") {
  const Vec3 a(100, 200, 300), b(101, 200, 300), c(100, 201, 300);
  CHECK(isFlatTetrahedron(a, b, c, Vec3(101, 201, 300)));
  CHECK(isFlatTetrahedron(a, b, c, Vec3(100.5, 200.5, 300 + 1e-14)));
  CHECK_FALSE(isFlatTetrahedron(a, b, c, Vec3(100.3, 200.3, 300.001)));  // a sliver, not flat
  CHECK_FALSE(isFlatTetrahedron(a, b, c, Vec3(100, 200, 301)));
}

TEST_CASE("pipeline: the volume ladder ends with its first factor without Gmsh's optimizer") {
  // Gmsh's optimizer can stop on a valid tetrahedralization (block.stp at 0.05
  // after session 19's slides: "A deleted triangle is a neighbor of a non
  // deleted triangle" at 1e-7, boundary recovery failing at 1e-6 and 1e-5).
  const std::vector<double> ladder = defaultVolumeRandomFactors();
  const std::vector<VolumeTry> tries = volumeLadder({}, {});
  REQUIRE(tries.size() == ladder.size() + 1);
  for (std::size_t i = 0; i < ladder.size(); ++i) {
    CHECK(tries[i].factor == ladder[i]);
    CHECK(tries[i].optimize);
  }
  CHECK(tries.back().factor == ladder.front());
  CHECK_FALSE(tries.back().optimize);
  // A factor the user gives, or the caller's own, is tried as it is, alone.
  const std::vector<VolumeTry> user = volumeLadder({}, {{"Mesh.RandomFactor3D", 2e-7}});
  REQUIRE(user.size() == 1);
  CHECK(user[0].factor == 2e-7);
  CHECK(user[0].optimize);
  const std::vector<VolumeTry> given = volumeLadder({1e-8, 1e-7}, {});
  REQUIRE(given.size() == 2);
  CHECK(given[1].factor == 1e-7);
  CHECK(given[1].optimize);
}

// Gmsh's boundary recovery fails on our pump_carter mesh at Mesh.RandomFactor3D
// 1e-8 and meshes it at 1e-7 (measured with Gmsh 4.8.4, --relative-size 0.05):
// the second try, in a new child process, has to mesh although the first left
// Gmsh's mesh lock set. The flat tetrahedra counted are those in the output.
TEST_CASE("pipeline: --volume tries the next random factor when Gmsh fails") {
  const fs::path dir = test::scratchDir("pipeline_volume_ladder");
  const std::string input = std::string(REMESH6D_CAD_INPUTS) + "/pump_carter.stp";
  const std::string out = (dir / "pump_carter.msh").string();
  GmshSession session(0);
  CadRemeshOptions options = coarse(0.05, 2);
  options.volume = true;
  options.volumeRandomFactors = {1e-8, 1e-7};
  // Gmsh's optimizer is 50 s of the 60 s of that volume, and the tries fail or
  // succeed before it.
  options.gmshNumbers = {{"Mesh.Optimize", 0}};
  const CadRemeshSummary s = remeshCadFile(input, out, options);
  CHECK(s.volumeAttempts == 2);
  CHECK(s.volumeRandomFactor == 1e-7);
  gmsh::open(out);
  std::vector<int> volumes;
  for (const auto& [dim, tag] : [] {
         gmsh::vectorpair v;
         gmsh::model::getEntities(v, 3);
         return v;
       }())
    volumes.push_back(tag);
  REQUIRE_FALSE(volumes.empty());
  std::map<std::size_t, Vec3> at = test::nodePositions();
  long total = 0, flat = 0;
  for (const int volume : volumes) {
    std::vector<std::size_t> tets, tetNodes;
    gmsh::model::mesh::getElementsByType(4, tets, tetNodes, volume);
    CHECK_MESSAGE(!tets.empty(), "volume " << volume);
    total += static_cast<long>(tets.size());
    for (std::size_t k = 0; k < tetNodes.size(); k += 4) {
      if (isFlatTetrahedron(at[tetNodes[k]], at[tetNodes[k + 1]], at[tetNodes[k + 2]],
                            at[tetNodes[k + 3]]))
        ++flat;
    }
  }
  CHECK(total == s.tetrahedra);
  CHECK(flat == s.flatTetrahedra);
}

// The triangles of the model open in Gmsh, by their corners' positions, with the
// "min 6D angle" view's value on each (NaN where the view has none).
std::map<std::set<std::array<double, 3>>, double> viewByCorners(const std::string& path) {
  gmsh::clear();
  gmsh::open(path);
  std::map<std::size_t, Vec3> at = test::nodePositions();
  std::vector<int> views;
  gmsh::view::getTags(views);
  const std::map<std::size_t, double> value =
      views.empty() ? std::map<std::size_t, double>{} : test::viewData(views[0]).byTag;
  const auto key = [&](std::size_t node) {
    const Vec3& x = at[node];
    return std::array<double, 3>{x.x(), x.y(), x.z()};
  };
  std::map<std::set<std::array<double, 3>>, double> out;
  std::vector<std::size_t> triangles, triangleNodes;
  gmsh::model::mesh::getElementsByType(2, triangles, triangleNodes);
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    const auto v = value.find(triangles[k]);
    out[{key(triangleNodes[3 * k]), key(triangleNodes[3 * k + 1]), key(triangleNodes[3 * k + 2])}] =
        v == value.end() ? std::nan("") : v->second;
  }
  return out;
}

// Gmsh's 3D mesher renumbers the surface's nodes and elements: the view has to
// follow the triangles, not the tags the write-back gave them. pump_carter at
// 0.05 with Mesh.Optimize 0 has 476 flat tetrahedra, 465 of them removed by
// flips of the plane edges under them and removals of plane nodes (measured,
// session 18); the report counts the mesh written.
TEST_CASE(
    "pipeline: --volume removes the flat tetrahedra on planes and keeps the view on its "
    "triangles") {
  const fs::path dir = test::scratchDir("pipeline_volume_flat");
  const std::string input = std::string(REMESH6D_CAD_INPUTS) + "/pump_carter.stp";
  const std::string surfaceOnly = (dir / "surface.msh").string();
  const std::string withVolume = (dir / "volume.msh").string();
  GmshSession session(0);
  CadRemeshOptions options = coarse(0.05, 2);
  const CadRemeshSummary surface = remeshCadFile(input, surfaceOnly, options);
  options.volume = true;
  options.gmshNumbers = {{"Mesh.Optimize", 0}};
  const CadRemeshSummary s = remeshCadFile(input, withVolume, options);
  CHECK(s.mendedTetrahedra > 10 * s.flatTetrahedra);
  // A node removal takes two triangles with it.
  CHECK(s.triangles < surface.triangles);
  CHECK((surface.triangles - s.triangles) % 2 == 0);
  CHECK(surface.nodes - s.nodes == (surface.triangles - s.triangles) / 2);

  // Every surface triangle is a face of exactly one tetrahedron.
  gmsh::clear();
  gmsh::open(withVolume);
  std::map<std::set<std::size_t>, int> facesOfTets;
  long flat = 0;
  {
    std::map<std::size_t, Vec3> at = test::nodePositions();
    std::vector<std::size_t> tets, n;
    gmsh::model::mesh::getElementsByType(4, tets, n);
    CHECK(static_cast<long>(tets.size()) == s.tetrahedra);
    for (std::size_t k = 0; k < tets.size(); ++k) {
      const std::size_t* q = &n[4 * k];
      for (int i = 0; i < 4; ++i) {
        std::set<std::size_t> f;
        for (int j = 0; j < 4; ++j)
          if (j != i) f.insert(q[j]);
        ++facesOfTets[f];
      }
      flat += isFlatTetrahedron(at[q[0]], at[q[1]], at[q[2]], at[q[3]]);
    }
  }
  CHECK(flat == s.flatTetrahedra);
  std::vector<std::size_t> triangles, triangleNodes;
  gmsh::model::mesh::getElementsByType(2, triangles, triangleNodes);
  long notOnOneTet = 0;
  for (std::size_t k = 0; k < triangles.size(); ++k)
    notOnOneTet +=
        facesOfTets[{triangleNodes[3 * k], triangleNodes[3 * k + 1], triangleNodes[3 * k + 2]}] !=
        1;
  CHECK(notOnOneTet == 0);
  CHECK(static_cast<long>(triangles.size()) == s.triangles);
  // The nodes the report counts are the triangles' corners.
  CHECK(static_cast<long>(
            std::set<std::size_t>(triangleNodes.begin(), triangleNodes.end()).size()) == s.nodes);

  // The view: a value on every triangle, the surface-only run's on the triangles
  // no edit changed, and the report's smallest angle is the file's.
  const auto before = viewByCorners(surfaceOnly);
  const auto after = viewByCorners(withVolume);
  long missing = 0, differ = 0, common = 0;
  double smallest = 180.0;
  for (const auto& [corners, value] : after) {
    if (std::isnan(value)) ++missing;
    smallest = std::min(smallest, value);
    const auto b = before.find(corners);
    if (b == before.end()) continue;
    ++common;
    differ += b->second != value;
  }
  CHECK(missing == 0);
  CHECK(differ == 0);
  CHECK(common >= static_cast<long>(after.size()) - 3 * s.mendedTetrahedra);
  CHECK(smallest == doctest::Approx(s.minAngleDeg).epsilon(1e-9));
}

TEST_CASE("pipeline: --volume that no random factor meshes fails with one line and no output") {
  const fs::path dir = test::scratchDir("pipeline_volume_fails");
  // Its hinge plates touch the body face to face without being glued: Gmsh's
  // own volume mesh of the model fails too.
  const std::string input = std::string(REMESH6D_CAD_INPUTS) + "/fridge_opened.brep";
  GmshSession session(0);
  CadRemeshOptions options = coarse(0.05, 2);
  options.volume = true;
  options.volumeRandomFactors = {1e-5};
  std::string message;
  try {
    remeshCadFile(input, (dir / "fridge.msh").string(), options);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  CHECK(message.find("'" + input + "': volume meshing failed (Mesh.RandomFactor3D 1e-05: ") == 0);
  CHECK(message.find('\n') == std::string::npos);
  CHECK(fs::is_empty(dir));
}

TEST_CASE("pipeline: bad options and bad input leave no output") {
  const fs::path dir = test::scratchDir("pipeline_bad");
  const std::string good = std::string(REMESH6D_CAD_INPUTS) + "/torus.brep";
  const std::string out = (dir / "out.msh").string();
  GmshSession session(0);
  CadRemeshOptions none;  // no size at all
  CHECK_THROWS_AS(remeshCadFile(good, out, none), std::invalid_argument);
  CadRemeshOptions negative = coarse(0.1, 1);
  negative.remesh.anisotropy = -1;
  CHECK_THROWS_AS(remeshCadFile(good, out, negative), std::invalid_argument);
  CHECK_THROWS_AS(remeshCadFile((dir / "missing.step").string(), out, coarse(0.1, 1)),
                  std::runtime_error);
  CHECK(fs::is_empty(dir));
}

// A 10 x 10 x 0.05 plate at a 6D length of about 0.7. The four sides are strips
// 0.05 wide (planes: 6D = 3D): curve edges of length L along them leave needles
// of about 8 degrees, and the curve stage's clearance makes them about 0.1 long.
// The top and bottom then have curve nodes 0.1 apart and L inside: the patch
// stage grades the sizes inwards (SizeField.cpp); without it 58% and 61% of
// their triangles were above 15 degrees (measured).
TEST_CASE("pipeline: a plate thinner than L: close curve nodes on its sides, graded faces") {
  const fs::path dir = test::scratchDir("thin_plate");
  const std::string input = (dir / "plate.brep").string();
  const std::string output = (dir / "plate.msh").string();
  GmshSession session(0);
  writeThinPlate(input);
  const CadRemeshSummary s = remeshCadFile(input, output, coarse(0.05, 2));
  REQUIRE(s.patches.size() == 6);
  for (const CadPatchSummary& p : s.patches) {
    CAPTURE(p.tag);
    CAPTURE(p.goodFraction);
    CHECK(p.quality.inverted == 0);
    CHECK(p.qualityReached);
    CHECK(p.quality.minAngleDeg >= 15.0);
  }
}

TEST_CASE("pipeline: no ear of three curve nodes is left on screw.step's cone strip") {
  // Surface 9, a 45-degree strip between two circles, had two ears (three
  // consecutive nodes of curve 19, 0.6 degrees in 6D) that a collapse left and
  // FLIPEDGES never saw: their inner edge was a spoke of the surviving vertex.
  const fs::path dir = test::scratchDir("screw_ears");
  GmshSession session(0);
  CadRemeshOptions options;
  options.targetTriangles = 20000;  // the CLI's default
  const CadRemeshSummary s = remeshCadFile(std::string(REMESH6D_CAD_INPUTS) + "/screw.step",
                                           (dir / "screw.msh").string(), options);
  bool found = false;
  for (const CadPatchSummary& p : s.patches) {
    if (p.tag != 9) continue;
    found = true;
    CHECK(p.qualityReached);
    CHECK(p.quality.minAngleDeg >= 15.0);
  }
  CHECK(found);
}

TEST_CASE("pipeline: the vertices of bad triangles are moved until no angle is below 15 deg") {
  // At this size OPTIMIZING left a 3.9-degree triangle on the fillet's side
  // (measured), whose vertex the barycentric smoothing could not move: the
  // centroid lay on the wrong side of the small angle. BadTriangleRescue.cpp.
  const fs::path dir = test::scratchDir("rescue");
  GmshSession session(0);
  const CadRemeshSummary s =
      remeshCadFile(std::string(REMESH6D_CAD_INPUTS) + "/cylinder_small_fillet.brep",
                    (dir / "fillet.msh").string(), coarse(0.05, 2));
  CHECK(s.degraded.empty());
  CHECK(s.minAngleDeg >= 15.0);
}

TEST_CASE("pipeline: a curve coarser than its neighbour at a CAD point is split there") {
  // One patch stays below the quality asked at this size before the repair:
  // needles at a corner where one curve's first edge is several times its
  // neighbour's (measured; CornerRepair.cpp). The repair splits that edge and
  // remeshes again. (At 0.05, this test's size until the trim test's fix of
  // session 16, every patch now passes without it.)
  const fs::path dir = test::scratchDir("corner_repair");
  GmshSession session(0);
  const CadRemeshSummary s = remeshCadFile(std::string(REMESH6D_CAD_INPUTS) + "/pump_carter.stp",
                                           (dir / "pump.msh").string(), coarse(0.07, 2));
  CHECK(s.degraded.empty());
  CHECK(s.cornerRepair.edits >= 1);
  CHECK(s.cornerRepair.undone == 0);
  long inverted = 0;
  for (const CadPatchSummary& p : s.patches) inverted += p.quality.inverted;
  CHECK(inverted == 0);
}

TEST_CASE("pipeline: block.stp's surface mesh does not cross itself") {
  // 13 triangle pairs crossed at this size, 4 after the rescue of bad triangles
  // (measured), where plane faces meet
  // the cylinders below their rims: a node 7e-16 off a curve chord made a face
  // flat up to rounding, whose normal passed the inversion test by chance, and
  // its ring later folded across the chord (LocalOperations.cpp, normalCos).
  const fs::path dir = test::scratchDir("block_crossings");
  const std::string out = (dir / "block.msh").string();
  {
    GmshSession session(0);
    const CadRemeshSummary s =
        remeshCadFile(std::string(REMESH6D_CAD_INPUTS) + "/block.stp", out, coarse(0.05, 2));
    // 131 patches below the quality asked before the corner repair, 51 after (measured).
    CHECK(s.degraded.size() < 100);
  }
  GmshSession session(0);
  const TopologyFigures t = meshTopology(readTriangleMesh(out));
  CHECK(t.triangles > 100000);
  CHECK(t.selfIntersections == 0);
  CHECK(t.boundaryEdges == 0);
}

// Pairs of crossing triangles inside each surface of a written mesh, summed,
// and the number of triangles read.
std::pair<long, long> crossingsWithinSurfaces(const std::string& msh) {
  gmsh::open(msh);
  std::vector<std::size_t> ids;
  std::vector<double> xyz, param;
  gmsh::model::mesh::getNodes(ids, xyz, param, -1, -1, true, false);
  std::map<std::size_t, int> index;
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    index[ids[i]] = static_cast<int>(i);
    points.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  }
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  long crossings = 0, triangles = 0;
  for (const auto& [dim, tag] : surfaces) {
    std::vector<std::size_t> elementTags, nodeTags;
    gmsh::model::mesh::getElementsByType(2, elementTags, nodeTags, tag);
    TriangleSoup soup;
    soup.points = points;
    for (std::size_t k = 0; k + 2 < nodeTags.size(); k += 3)
      soup.triangles.push_back(
          {index.at(nodeTags[k]), index.at(nodeTags[k + 1]), index.at(nodeTags[k + 2])});
    crossings += countSelfIntersections(soup);
    triangles += static_cast<long>(soup.triangles.size());
  }
  return {crossings, triangles};
}

TEST_CASE("pipeline: a patch whose triangles cross is remeshed again with the stricter split") {
  // fridge_opened at the default options: 392 pairs of crossing triangles
  // inside 8 patches (the corners of fillets of radius 0.2) before the retry
  // (measured); the hinge plates' faces cross the body's, which they touch
  // face to face, and those pairs are between surfaces.
  const fs::path dir = test::scratchDir("fold_retry");
  const std::string input = std::string(REMESH6D_CAD_INPUTS) + "/fridge_opened.brep";
  const std::string out = (dir / "fridge.msh").string(), one = (dir / "fridge1.msh").string();
  long triangles = 0;
  {
    GmshSession session(0);
    CadRemeshOptions o;
    o.targetTriangles = 20000;
    o.threads = 2;
    const CadRemeshSummary s = remeshCadFile(input, out, o);
    triangles = s.triangles;
    long retries = 0;
    for (const CadPatchSummary& p : s.patches) retries += p.stats.foldRetries;
    CHECK(retries >= 1);
    o.threads = 1;  // the retries give the same bytes on one thread
    remeshCadFile(input, one, o);
  }
  CHECK(slurp(out) == slurp(one));
  GmshSession session(0);
  const auto [crossings, read] = crossingsWithinSurfaces(out);
  CHECK(read == triangles);
  CHECK(crossings == 0);
}

// The largest distance from the written triangles of one surface (their
// centroids and edge midpoints) to that CAD surface of `model`, loaded as the
// remesher loads it (loadCadFile: its healing and sewing defaults).
double farthestFromSurface(const std::string& msh, const std::string& model, int surface) {
  gmsh::open(msh);
  std::vector<std::size_t> ids, elements, nodes;
  std::vector<double> xyz, param;
  gmsh::model::mesh::getNodes(ids, xyz, param, -1, -1, true, false);
  std::map<std::size_t, Vec3> at;
  for (std::size_t i = 0; i < ids.size(); ++i)
    at[ids[i]] = Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  gmsh::model::mesh::getElementsByType(2, elements, nodes, surface);
  std::vector<Vec3> samples;
  for (std::size_t k = 0; k + 2 < nodes.size(); k += 3) {
    const Vec3 &a = at.at(nodes[k]), &b = at.at(nodes[k + 1]), &c = at.at(nodes[k + 2]);
    for (const Vec3& x :
         {Vec3((a + b + c) / 3.0), Vec3((a + b) / 2.0), Vec3((b + c) / 2.0), Vec3((c + a) / 2.0)})
      samples.push_back(x);
  }
  loadCadFile(model);
  double farthest = 0.0;
  for (const Vec3& x : samples) {
    std::vector<double> closest, uv;
    gmsh::model::getClosestPoint(2, surface, {x[0], x[1], x[2]}, closest, uv);
    farthest = std::max(farthest, (x - Vec3(closest[0], closest[1], closest[2])).norm());
  }
  return samples.empty() ? -1.0 : farthest;
}

TEST_CASE("pipeline: the fold retry guards its splits only where the triangles crossed") {
  // block.stp's surface 326 (a torus fillet of radius 0.5) crosses itself at
  // the default options near one end. Guarding every split of the patch left
  // edges up to 6.6 long along the fillet, 0.54 off the surface at their
  // middle; guarding them only within the crossing triangles' boxes, 0.04
  // (measured, remesh6d stats).
  const fs::path dir = test::scratchDir("fold_retry_local");
  const std::string input = std::string(REMESH6D_CAD_INPUTS) + "/block.stp";
  const std::string out = (dir / "block.msh").string();
  const std::string one = (dir / "block_1thread.msh").string();
  {
    GmshSession session(0);
    CadRemeshOptions o;
    o.targetTriangles = 20000;
    o.threads = 2;
    const CadRemeshSummary s = remeshCadFile(input, out, o);
    const auto surface326 = std::find_if(s.patches.begin(), s.patches.end(),
                                         [](const CadPatchSummary& p) { return p.tag == 326; });
    REQUIRE(surface326 != s.patches.end());
    CHECK(surface326->stats.foldRetries == 1);
    // The retries' choice does not depend on the thread count.
    o.threads = 1;
    remeshCadFile(input, one, o);
  }
  CHECK(slurp(out) == slurp(one));
  GmshSession session(0);
  const auto [crossings, read] = crossingsWithinSurfaces(out);
  CHECK(read > 100000);
  CHECK(crossings == 0);
  const double farthest = farthestFromSurface(out, input, 326);
  MESSAGE("surface 326: farthest sample " << farthest << " off the surface");
  CHECK(farthest >= 0.0);
  CHECK(farthest < 0.1);
}

namespace {

// remeshCadFile at the default --target-triangles on two threads, into dir.
CadRemeshSummary remeshAtDefault(const char* model, const fs::path& dir) {
  CadRemeshOptions o;
  o.targetTriangles = 20000;
  o.threads = 2;
  return remeshCadFile(std::string(REMESH6D_CAD_INPUTS) + "/" + model,
                       (dir / (std::string(model) + ".msh")).string(), o);
}

// The summary of surface `tag` (null when the run has no such patch).
const CadPatchSummary* patchOf(const CadRemeshSummary& s, int tag) {
  const auto p = std::find_if(s.patches.begin(), s.patches.end(),
                              [&](const CadPatchSummary& q) { return q.tag == tag; });
  return p == s.patches.end() ? nullptr : &*p;
}

}  // namespace

TEST_CASE("pipeline: a conical point gets a fan, not one triangle of 0 degrees") {
  const fs::path dir = test::scratchDir("conical_fan");
  GmshSession session(0);
  const CadRemeshSummary crankarm = remeshAtDefault("crankarm.brep", dir);
  // Faces 40 and 46 each meet a conical point (a B-spline side collapsed there,
  // its normals 0.11 rad apart): with L at the point their triangle between
  // the first curve nodes had a 6D angle of 0 (sides 1.25, 1.25 and 9.77); the
  // point's own size makes a fan there (session 18).
  for (const int tag : {40, 46}) {
    CAPTURE(tag);
    const CadPatchSummary* p = patchOf(crankarm, tag);
    REQUIRE(p);
    CHECK(p->qualityReached);
    CHECK(p->quality.minAngleDeg > 1.0);
  }
}

TEST_CASE("pipeline: narrow CAD corners give up their first curve nodes, within the size rule") {
  // crankarm's faces 11 and 19 are strips that narrow to a corner of a few
  // degrees (face 11: a plane strip 0.45 wide whose line meets its B-spline at
  // under 2 degrees, 16 further on). Without the narrow-corner rounds they had
  // 6 and 4 needles across the strip with their three corners on the curves
  // (measured, session 14); with the corner's first curve nodes taken off,
  // 2 and 1.
  const fs::path dir = test::scratchDir("narrow_corners");
  GmshSession session(0);
  const CadRemeshSummary crankarm = remeshAtDefault("crankarm.brep", dir);
  CHECK(crankarm.cornerWidening.edits > 0);
  CHECK(crankarm.cornerWidening.rounds >= 1);
  for (const auto& [tag, needles] : {std::pair{11, 2L}, std::pair{19, 1L}}) {
    CAPTURE(tag);
    const CadPatchSummary* p = patchOf(crankarm, tag);
    REQUIRE(p);
    CHECK(p->bad.atSharpCorners == 1);
    CHECK(p->bad.onCurves <= needles);
    CHECK(p->bad.inside == 0);
  }
  // t20_data's cusps: a node off would leave a curve edge longer (6D) than the
  // curve stage's 1.5 L, and its Hausdorff distance rose 3.3 times when that
  // was allowed. So nothing is taken off, and its faces stay below (next test).
  const CadRemeshSummary t20 = remeshAtDefault("t20_data.step", dir);
  CHECK(t20.cornerWidening.edits == 0);
}

TEST_CASE("pipeline: curve nodes slide along their curves to stagger a wedge strip's needles") {
  // crankarm's faces 11, 14, 19 and 22 are strips between two curves that narrow
  // to a corner; after the patch stage and the narrow-corner rounds they had
  // 2, 1, 1 and 1 triangles below 15 degrees with their three corners on the
  // curves, where the nodes of the two sides faced each other across the
  // strip (measured, session 19). Sliding those nodes along their curves, in
  // both patches of each curve, staggers them.
  const fs::path dir = test::scratchDir("curve_slides");
  GmshSession session(0);
  const CadRemeshSummary crankarm = remeshAtDefault("crankarm.brep", dir);
  CHECK(crankarm.curveSlides.moved > 0);
  CHECK(crankarm.curveSlides.moved <= crankarm.curveSlides.nodes);
  // Face 19's needle is beside its sharp corner: sliding the corner's first
  // nodes changes the excused corner triangle's angle, and counting that angle
  // in the objective refused the moves (one needle left).
  for (const int tag : {11, 14, 19, 22}) {
    CAPTURE(tag);
    const CadPatchSummary* p = patchOf(crankarm, tag);
    REQUIRE(p);
    CHECK(p->qualityReached);
    CHECK(p->bad.onCurves == 0);
    CHECK(p->quality.inverted == 0);
  }
}

TEST_CASE("pipeline: the curve edges of stranded needles are halved, strip by strip") {
  // m6_screw's surfaces 7, 8, 23 and 27 end their threads in strips about 0.02
  // wide between curve edges of 0.03 to 0.06: after the slides they had 6, 3,
  // 12 and 12 triangles below 15 degrees with their three corners on curves,
  // and were below the quality asked (measured, session 20). Halving those curve
  // edges, with the neighbours remeshed and the strip's nodes slid again, each
  // group of patches kept only when it has fewer bad triangles, brings them to
  // the quality asked.
  const fs::path dir = test::scratchDir("stranded_needles");
  GmshSession session(0);
  const CadRemeshSummary m6 = remeshAtDefault("m6_screw.step", dir);
  CHECK(m6.strandSplits.edits > 0);
  CHECK(m6.strandSplits.rounds >= 1);
  for (const int tag : {7, 8, 23, 27}) {
    CAPTURE(tag);
    const CadPatchSummary* p = patchOf(m6, tag);
    REQUIRE(p);
    CHECK(p->qualityReached);
    CHECK(p->quality.inverted == 0);
  }
  CHECK(m6.degraded.size() <= 1);  // surface 15, the thread's last turn, stays below
}

TEST_CASE("pipeline: where a parametrization folds at a CAD point, MMG's hmin holds around it") {
  // capot.brep's Bezier surfaces 7 and 14 have a corner where Su and Sv are
  // 0.07 degrees from opposite (|Su x Sv| = 0.0013 |Su| |Sv|), and 15 and 17
  // two where they are 1.2 and 2.6 degrees from parallel. The normal turns 35
  // degrees within 0.05 of the first; refining after it down to the global
  // hmin (1e-5 of the diagonal) left 36 and 44 triangles below 15 degrees
  // inside 0.3 of it, and surfaces 7 and 14 at 95.1% and 94.2% (measured).
  const fs::path dir = test::scratchDir("folded_corners");
  GmshSession session(0);
  const CadRemeshSummary capot = remeshAtDefault("capot.brep", dir);
  const double hmin = kFoldedCornerHmin * capot.box.diagonal();  // 2.14 (diagonal 2,138)
  REQUIRE(capot.used.coarseBalls.size() == 6);                   // 3 points, each on 2 surfaces
  for (const CoarseBall& b : capot.used.coarseBalls) {
    CHECK(b.minEdgeLength == doctest::Approx(hmin));
    CHECK(b.radius == doctest::Approx(2.0 * b.minEdgeLength));
  }
  const Vec3 folded(-636.01, -667.80, 548.74);  // surface 7's corner
  CHECK(std::any_of(capot.used.coarseBalls.begin(), capot.used.coarseBalls.end(),
                    [&](const CoarseBall& b) { return (b.center - folded).norm() < 0.01; }));
  for (const int tag : {7, 14}) {
    CAPTURE(tag);
    const CadPatchSummary* p = patchOf(capot, tag);
    REQUIRE(p);
    CHECK(p->qualityReached);
  }
}

TEST_CASE("pipeline: a patch still below the quality asked gets the rescue that counts") {
  // capot.brep's surface 15 (595 triangles) kept 6 below 15 degrees next to its
  // folded corner, one more than the quality asked allows: the max-min walks of
  // the rescue raise the worst angle of a ring, not the number of good ones.
  // Walks that lower the ring's count first, kept only when the patch has fewer
  // bad triangles, bring it to 5 or fewer (measured, session 19).
  const fs::path dir = test::scratchDir("rescue_counting");
  GmshSession session(0);
  const CadRemeshSummary capot = remeshAtDefault("capot.brep", dir);
  const CadPatchSummary* p = patchOf(capot, 15);
  REQUIRE(p);
  CHECK(p->qualityReached);
  CHECK(p->quality.inverted == 0);
  CHECK(capot.degraded.empty());
  CHECK(capot.minAngleDeg > 0.66);  // the folded corner's 0.66 degrees, as before
}

TEST_CASE("pipeline: an open shell's border follows its turning in the face") {
  // capot.brep is an open shell. Its border curves bend inside their faces,
  // which no face's normal sees: at the default options their chords were up
  // to 19.7 long and their midpoints up to 0.68 off the curves (measured,
  // session 16). Measured with their conormals too, they bend by h s |db| <=
  // 1.5 L, and the worst midpoint is 0.096 off.
  const fs::path dir = test::scratchDir("border");
  GmshSession session(0);
  remeshAtDefault("capot.brep", dir);
  const TriangleSoup mesh = readTriangleMesh((dir / "capot.brep.msh").string());
  std::map<std::pair<std::size_t, std::size_t>, int> uses;
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) ++uses[std::minmax(t[i], t[(i + 1) % 3])];
  gmsh::clear();
  gmsh::open(std::string(REMESH6D_CAD_INPUTS) + "/capot.brep");
  gmsh::vectorpair curves;
  gmsh::model::getEntities(curves, 1);
  std::vector<int> border;
  for (const auto& [dim, tag] : curves) {
    std::vector<int> up, down;
    gmsh::model::getAdjacencies(1, tag, up, down);
    if (up.size() == 1) border.push_back(tag);
  }
  REQUIRE(!border.empty());
  double worst = 0.0;
  long edges = 0;
  for (const auto& [edge, count] : uses) {
    if (count != 1) continue;
    ++edges;
    const Vec3 mid = 0.5 * (mesh.points[edge.first] + mesh.points[edge.second]);
    double nearest = INFINITY;
    for (int c : border) {
      std::vector<double> cp, t;
      gmsh::model::getClosestPoint(1, c, {mid.x(), mid.y(), mid.z()}, cp, t);
      nearest = std::min(nearest, (Vec3(cp[0], cp[1], cp[2]) - mid).norm());
    }
    worst = std::max(worst, nearest);
  }
  MESSAGE("capot: " << edges << " border edges, worst midpoint " << worst << " off its curve");
  CHECK(edges > 400);
  CHECK(worst < 0.15);
}

TEST_CASE("pipeline: a patch below the quality asked says where its bad triangles are") {
  // t20_data's faces 2 and 10-14 meet an arc at a 3-degree corner and run
  // nearly tangent to it: at the default options each has 2 triangles in such
  // corners and 8 with their three corners on the two curves, none inside
  // (measured). fridge_opened's surface 37, a quarter torus at a corner of the
  // body, has them inside, in the band beside its outer curve (docs/method.md,
  // "Where the bad triangles are"; capot's surface 15 was the example until the
  // rescue that counts brought it to the quality asked in session 19).
  const fs::path dir = test::scratchDir("bad_triangles");
  GmshSession session(0);
  const CadRemeshSummary t20 = remeshAtDefault("t20_data.step", dir);
  REQUIRE(!t20.degraded.empty());
  for (const CadPatchSummary& p : t20.patches) {
    if (p.qualityReached) continue;
    CAPTURE(p.tag);
    CHECK(p.bad.atSharpCorners >= 1);
    CHECK(p.bad.onCurves >= 1);
    CHECK(p.bad.inside == 0);
  }
  const CadRemeshSummary fridge = remeshAtDefault("fridge_opened.brep", dir);
  const CadPatchSummary* surface37 = patchOf(fridge, 37);
  REQUIRE(surface37);
  CHECK(!surface37->qualityReached);
  CHECK(surface37->bad.inside > surface37->bad.atSharpCorners + surface37->bad.onCurves);

  // The triangle a CAD corner forces does not hold its patch below the quality:
  // hammer.iges's faces 11 and 17 have 5 triangles each, one of them alone in a
  // CAD corner whose curves leave the point at less than 15 degrees (6D, from
  // their tangents), which no sampling of the curves avoids. They were reported
  // below the quality asked (80% of 5 triangles) until session 12.
  const CadRemeshSummary hammer = remeshAtDefault("hammer.iges", dir);
  for (const int tag : {11, 17}) {
    CAPTURE(tag);
    const CadPatchSummary* p = patchOf(hammer, tag);
    REQUIRE(p);
    CHECK(p->quality.minAngleDeg < 15.0);
    CHECK(p->bad.atSharpCorners == 1);
    CHECK(p->bad.onCurves + p->bad.inside == 0);
    CHECK(p->qualityReached);
  }
}

// Issue 3, item 8 on the fast models of cad_inputs (the big ones are in
// docs/cad_models.md): mesh on every entity, nodes on their entities, curves
// as chains, closed solids watertight, no inverted triangle.
namespace {

// Every model of cad_inputs/ (the big ones take 0.5 to 10 s each at this size).
const char* const kModels[] = {"filleted_box.brep",  "cylinder_small_fillet.brep",
                               "torus.brep",         "bspline_patch.brep",
                               "cube_cylinder.step", "sphere_rhino.igs",
                               "cone.brep",          "cyl_seam_loop.brep",
                               "torus.stp",          "screw.step",
                               "as1_tu_203.stp",     "block.stp",
                               "capot.brep",         "crankarm.brep",
                               "fridge_opened.brep", "hammer.iges",
                               "m6_screw.step",      "mambo_s34.step",
                               "pump_carter.stp",    "t20_data.step"};

}  // namespace

TEST_CASE("pipeline: every model of cad_inputs, entity by entity") {
  const fs::path dir = test::scratchDir("pipeline_models");
  for (const char* model : kModels) {
    const std::string name = model;
    CAPTURE(name);
    GmshSession session(0);
    const std::string out = (dir / (std::string(model) + ".msh")).string();
    const CadRemeshSummary s =
        remeshCadFile(std::string(REMESH6D_CAD_INPUTS) + "/" + model, out, coarse(0.05, 2));
    long inverted = 0;
    for (const CadPatchSummary& p : s.patches) inverted += p.quality.inverted;
    CHECK(inverted == 0);
    checkMeshOnEntities(s.box.diagonal());
    checkCurveChains(s.box.diagonal());
    gmsh::vectorpair volumes;
    gmsh::model::getEntities(volumes, 3);
    for (const auto& [dim, tag] : volumes) checkWatertight(tag);
  }
}
