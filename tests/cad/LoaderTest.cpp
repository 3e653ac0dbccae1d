#include <doctest/doctest.h>

#include <fstream>
#include <map>

#include "CadTestUtil.hpp"
#include "cad/GmshSession.hpp"
#include "cad/InitialSizes.hpp"

using namespace remesh6d;
namespace fs = std::filesystem;

namespace {

std::string errorOf(const std::string& path) {
  try {
    loadCadFile(path);
    makeInitialMesh(path, 0.0);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("loading reports bad files in one line naming the file") {
  GmshSession session(0);
  const fs::path dir = test::scratchDir("loader");
  const std::string missing = (dir / "missing.step").string();
  const std::string text = (dir / "text.step").string();
  const std::string empty = (dir / "empty.step").string();
  const std::string noSurface = (dir / "curve_only.geo").string();
  const std::string header = (dir / "header_only.step").string();
  std::ofstream(text) << "this is not a STEP file\n";
  std::ofstream(empty).flush();
  std::ofstream(noSurface) << "SetFactory(\"OpenCASCADE\");\nPoint(1) = {0, 0, 0};\n"
                              "Point(2) = {1, 0, 0};\nLine(1) = {1, 2};\n";
  // A syntactically valid STEP file without a single shape.
  std::ofstream(header) << "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\n"
                           "FILE_NAME('','',(''),(''),'','','');\n"
                           "FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\nENDSEC;\nDATA;\nENDSEC;\n"
                           "END-ISO-10303-21;\n";
  for (const std::string& path : {missing, text, empty, noSurface, header}) {
    const std::string message = errorOf(path);
    CAPTURE(path);
    CAPTURE(message);
    CHECK(!message.empty());
    CHECK(message.find(path) != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
  }
  CHECK(errorOf(noSurface).find("no surfaces") != std::string::npos);
  CHECK(errorOf(missing).find("no such file") != std::string::npos);
}

TEST_CASE("real files load, mesh and extract") {
  GmshSession session(0);
  for (const char* name : {"cube_cylinder.step", "sphere_rhino.igs", "cone.brep", "torus.stp",
                           "hammer.iges", "filleted_box.brep", "bspline_patch.brep"}) {
    CAPTURE(name);
    const std::string path = std::string(REMESH6D_CAD_INPUTS) + "/" + name;
    loadCadFile(path);
    makeInitialMesh(path, 0.0);
    const CadModelData model = extractModel();
    CHECK(!model.patches.empty());
    for (const auto& p : model.patches) CHECK(!p.triangles.empty());
    for (const auto& c : model.curves) {
      if (c.degenerate) continue;
      CHECK(c.nodes.size() >= 2);
      for (std::size_t i = 1; i < c.t.size(); ++i) CHECK(c.t[i] > c.t[i - 1]);
      if (c.closed) CHECK(c.nodes.front() == c.nodes.back());
    }
  }
}

TEST_CASE("an open shell's border curves are told from seams and shared curves") {
  // cyl_seam_loop.brep: one cylinder face with a hole whose two loops meet on
  // the seam; the seam bounds the face on both sides, the loops and the two
  // circles on one. filleted_box.brep is closed: no border.
  GmshSession session(0);
  for (const auto& [name, closed] :
       {std::pair{"cyl_seam_loop.brep", false}, std::pair{"filleted_box.brep", true}}) {
    CAPTURE(name);
    const std::string path = std::string(REMESH6D_CAD_INPUTS) + "/" + name;
    loadCadFile(path);
    makeInitialMesh(path, 0.0);
    const CadModelData model = extractModel();
    int borders = 0, seams = 0;
    for (const auto& c : model.curves) {
      if (c.border) {
        ++borders;
        CHECK(c.surfaces.size() == 1);
      } else if (c.surfaces.size() == 1) {
        ++seams;
      }
    }
    if (closed) {
      CHECK(borders == 0);
    } else {
      CHECK(borders >= 3);
      CHECK(seams >= 1);
    }
  }
}

TEST_CASE("IGES faces are sewn automatically") {
  GmshSession session(0);
  loadCadFile(std::string(REMESH6D_CAD_INPUTS) + "/hammer.iges");
  gmsh::vectorpair curves;
  gmsh::model::getEntities(curves, 1);
  CHECK(curves.size() == 105);  // 208 unsewn (SOURCES.md)
}

TEST_CASE("the initial mesh is made finer on surfaces whose triangles turn the normal") {
  GmshSession session(0);
  // A 10 x 10 x 10 box with one edge rounded at radius 1: the quarter cylinder is
  // 1.57 wide, so triangles of size 3 span it and turn the normal by ~90 degrees.
  const auto build = [](bool rounded) {
    gmsh::clear();
    gmsh::model::add(rounded ? "rounded" : "box");
    const int box = gmsh::model::occ::addBox(0, 0, 0, 10, 10, 10);
    gmsh::model::occ::synchronize();
    if (rounded) {
      gmsh::vectorpair edges, out;
      gmsh::model::getEntities(edges, 1);
      std::vector<int> curves;
      for (const auto& [dim, tag] : edges) {
        if (dim != 1) continue;
        double x0, y0, z0, x1, y1, z1;
        gmsh::model::getBoundingBox(1, tag, x0, y0, z0, x1, y1, z1);
        if (x0 > 9.9 && y0 > 9.9 && curves.empty())
          curves.push_back(tag);  // the edge along z at (10, 10)
      }
      REQUIRE(curves.size() == 1);
      gmsh::model::occ::fillet({box}, curves, {1.0}, out);
      gmsh::model::occ::synchronize();
    }
    const std::string path =
        (test::scratchDir(rounded ? "turn_rounded" : "turn_box") / "m.brep").string();
    gmsh::write(path);
    loadCadFile(path);
    return path;
  };
  const double size = 3.0, turn = 45.0 * 3.141592653589793 / 180.0;
  const auto trianglesOn = [](int tag) {
    std::vector<std::size_t> elements, nodes;
    gmsh::model::mesh::getElementsByType(2, elements, nodes, tag);
    return elements.size();
  };

  const std::string plain = build(false);
  makeInitialMesh(plain, size, 0.0);
  CHECK_FALSE(turnCappedSizes(size, turn, size / 16).anyCapped());

  const std::string path = build(true);
  makeInitialMesh(path, size, 0.0);
  const CadModelData coarse = extractModel();
  const int fillet = test::patchOfType(coarse, "Cylinder").tag;
  const InitialSizes sizes = turnCappedSizes(size, turn, size / 16);
  CHECK(sizes.anyCapped());
  CHECK(sizes.of(2, fillet) < 0.75 * size);
  CHECK(sizes.of(2, fillet) >= size / 16);
  // The face at x = 0 touches neither the fillet nor its curves.
  int far = -1;
  std::map<int, std::size_t> before;
  for (const auto& p : coarse.patches) {
    before[p.tag] = p.triangles.size();
    double x0, y0, z0, x1, y1, z1;
    gmsh::model::getBoundingBox(2, p.tag, x0, y0, z0, x1, y1, z1);
    if (x1 < 1e-6) far = p.tag;
    if (p.tag != fillet) CHECK(sizes.of(2, p.tag) <= size);
  }
  REQUIRE(far > 0);
  CHECK(sizes.of(2, far) == size);

  makeInitialMesh(path, size, 45.0);
  CHECK(trianglesOn(fillet) > 2 * before[fillet]);
  CHECK(trianglesOn(far) == before[far]);
}
