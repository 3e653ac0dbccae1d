// Small helpers shared by the cad/ tests: models built in-process with Gmsh's OCC
// kernel, so that each test knows its exact geometry.
#pragma once

#include <gmsh.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cad/CadExtraction.hpp"
#include "cad/CadLoader.hpp"

namespace remesh6d::test {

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
