#include <doctest/doctest.h>

#include <fstream>

#include "CadTestUtil.hpp"
#include "cad/GmshSession.hpp"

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

TEST_CASE("IGES faces are sewn automatically") {
  GmshSession session(0);
  loadCadFile(std::string(REMESH6D_CAD_INPUTS) + "/hammer.iges");
  gmsh::vectorpair curves;
  gmsh::model::getEntities(curves, 1);
  CHECK(curves.size() == 105);  // 208 unsewn (SOURCES.md)
}
