#include <doctest/doctest.h>
#include <gmsh.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cad/GmshSession.hpp"
#include "cad/MshWriter.hpp"

using namespace remesh6d;
namespace fs = std::filesystem;

namespace {

// A 2 x 2 grid of quads, each cut in two counter-clockwise triangles.
TriMesh gridMesh() {
  std::vector<TriMesh::Vertex> vertices;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      vertices.push_back(TriMesh::makeVertex(Vec3(i, j, 0.1 * i * j), Vec3::UnitZ(), Vec2(i, j)));
  std::vector<std::array<TriMesh::Index, 3>> triangles;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const int a = 3 * j + i;
      triangles.push_back({a, a + 1, a + 4});
      triangles.push_back({a, a + 4, a + 3});
    }
  TriMesh mesh;
  mesh.build(std::move(vertices), triangles);
  return mesh;
}

fs::path scratchDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("remesh6d_cad_tests_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("writeTriMesh writes an MSH 4.1 file with the view, readable by Gmsh") {
  const TriMesh mesh = gridMesh();
  std::vector<double> values;
  for (int f = 0; f < mesh.numFaces(); ++f) values.push_back(10.0 * f);
  const fs::path dir = scratchDir("writer");
  const std::string path = (dir / "grid.msh").string();
  writeTriMesh(mesh, values, "min 6D angle", path);

  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str().rfind("$MeshFormat\n4.1 0 8\n", 0) == 0);
  CHECK(text.str().find("\"min 6D angle\"") != std::string::npos);
  // One mesh only: the view must not drag a second copy of the nodes along.
  CHECK(text.str().find("$Nodes") == text.str().rfind("$Nodes"));

  GmshSession session(0);
  gmsh::open(path);
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> elementTags, nodeTags;
  gmsh::model::mesh::getElements(types, elementTags, nodeTags, 2);
  REQUIRE(types.size() == 1);
  CHECK(types[0] == 2);
  CHECK(elementTags[0].size() == 8);
  std::vector<int> views;
  gmsh::view::getTags(views);
  CHECK(views.size() == 1);

  // Only the destination is left in the folder: no temporary file.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file();
  CHECK(files == 1);
}

TEST_CASE("writeTriMesh leaves no file behind on failure") {
  const TriMesh mesh = gridMesh();
  const fs::path dir = scratchDir("writer_fail");
  std::vector<double> tooFew(3, 1.0);
  CHECK_THROWS_AS(writeTriMesh(mesh, tooFew, "v", (dir / "a.msh").string()), std::invalid_argument);
  std::vector<double> values(8, 1.0);
  CHECK_THROWS_AS(writeTriMesh(mesh, values, "v", (dir / "missing" / "a.msh").string()),
                  std::runtime_error);
  // An extension Gmsh cannot write.
  CHECK_THROWS(writeTriMesh(mesh, values, "v", (dir / "a.unknownformat").string()));
  CHECK(fs::is_empty(dir));
}

TEST_CASE("writeTriMesh writes other formats by extension") {
  const TriMesh mesh = gridMesh();
  const fs::path dir = scratchDir("writer_stl");
  std::vector<double> values(8, 1.0);
  writeTriMesh(mesh, values, "v", (dir / "grid.stl").string());
  CHECK(fs::file_size(dir / "grid.stl") > 0);
}
