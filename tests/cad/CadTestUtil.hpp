// Small helpers shared by the cad/ tests: models built in-process with Gmsh's OCC
// kernel, so that each test knows its exact geometry.
#pragma once

#include <gmsh.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cad/CadExtraction.hpp"
#include "cad/CadLoader.hpp"

namespace remesh6d::test {

// Every node of the current model by tag.
inline std::map<std::size_t, Vec3> nodePositions() {
  std::vector<std::size_t> nodeTags;
  std::vector<double> xyz, parametric;
  gmsh::model::mesh::getNodes(nodeTags, xyz, parametric, -1, -1, true, false);
  std::map<std::size_t, Vec3> at;
  for (std::size_t i = 0; i < nodeTags.size(); ++i)
    at[nodeTags[i]] = Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  return at;
}

// A view's first step: its type, components and first value per element tag.
struct ViewData {
  std::string type;
  int components = 0;
  std::map<std::size_t, double> byTag;
};
inline ViewData viewData(int view) {
  ViewData out;
  std::vector<std::size_t> tags;
  std::vector<std::vector<double>> data;
  double time = 0.0;
  gmsh::view::getModelData(view, 0, out.type, tags, data, time, out.components);
  for (std::size_t i = 0; i < tags.size(); ++i) out.byTag[tags[i]] = data[i].at(0);
  return out;
}

inline std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("remesh6d_cad_tests_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Builds one OCC shape with `build` (which calls gmsh::model::occ::add*), writes it
// to a .brep in a scratch folder and loads it back the way the tool does.
template <class Build>
CadModelData buildMeshAndExtract(const std::string& name, Build&& build, double size = 0.0) {
  gmsh::clear();
  gmsh::model::add(name);
  build();
  gmsh::model::occ::synchronize();
  const std::string path = (scratchDir(name) / (name + ".brep")).string();
  gmsh::write(path);
  loadCadFile(path);
  makeInitialMesh(path, size);
  return extractModel();
}

inline const CadPatch& patchOfType(const CadModelData& model, const std::string& type) {
  for (const auto& p : model.patches) {
    std::string t;
    gmsh::model::getType(2, p.tag, t);
    if (t == type) return p;
  }
  throw std::runtime_error("no patch of type " + type);
}

}  // namespace remesh6d::test
