#include "cad/CadLoader.hpp"

#include <gmsh.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "cad/GmshSession.hpp"
#include "cad/InitialSizes.hpp"
#include "cad/TemporaryOutput.hpp"

namespace remesh6d {

namespace {

void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("'" + path + "': " + what);
}

bool isIges(const std::string& ext) {
  return ext == ".iges" || ext == ".igs";
}

// Runs fn with General.AbortOnError = 0 and returns the first error Gmsh logged
// (empty when none), restoring the option afterwards.
template <class Fn>
std::string withErrorsLogged(Fn&& fn) {
  double abortOnError = 2, terminal = 0;
  gmsh::option::getNumber("General.AbortOnError", abortOnError);
  gmsh::option::getNumber("General.Terminal", terminal);
  gmsh::option::setNumber("General.AbortOnError", 0);
  // Gmsh's own "Error" lines would come on top of our one-line error: capture
  // everything, and echo all but the errors when the terminal was on.
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::logger::start();
  std::string error;
  try {
    fn();
  } catch (const std::string& message) {
    error = firstLine(message);
  }
  std::vector<std::string> log;
  gmsh::logger::get(log);
  gmsh::logger::stop();
  gmsh::option::setNumber("General.AbortOnError", abortOnError);
  gmsh::option::setNumber("General.Terminal", terminal);
  for (const std::string& line : log) {
    if (line.rfind("Error", 0) == 0) {
      const auto colon = line.find(':');
      if (error.empty())
        error = firstLine(colon == std::string::npos ? line : line.substr(colon + 1));
    } else if (terminal > 0) {
      (line.rfind("Warning", 0) == 0 ? std::cerr : std::cout) << line << "\n";
    }
  }
  return error;
}

}  // namespace

void applyGmshNumbers(const GmshNumbers& numbers) {
  for (const auto& [name, value] : numbers)
    gmshCall("-setnumber " + name, [&] { gmsh::option::setNumber(name, value); });
}

void loadCadFile(const std::string& path, const HealingOptions& healing,
                 const GmshNumbers& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file");
  if (fs::is_directory(path, ec)) fail(path, "is a folder, not a CAD file");
  if (!std::ifstream(path).good()) fail(path, "cannot be read");
  const std::string ext = lowerExtension(path);
  if (ext != ".step" && ext != ".stp" && ext != ".iges" && ext != ".igs" && ext != ".brep" &&
      ext != ".geo")
    fail(path,
         "unknown CAD format '" + ext + "' (expected .step, .stp, .iges, .igs, .brep or .geo)");
  // Gmsh reports an empty STEP file as a model without entities, not as an error.
  if (fs::file_size(path, ec) == 0) fail(path, "the file is empty");

  gmsh::option::setNumber("Geometry.OCCFixDegenerated", healing.fixDegenerated ? 1 : 0);
  gmsh::option::setNumber("Geometry.OCCFixSmallEdges", healing.fixSmallEdges ? 1 : 0);
  gmsh::option::setNumber("Geometry.OCCFixSmallFaces", healing.fixSmallFaces ? 1 : 0);
  const auto open = [&](bool sew) {
    gmsh::option::setNumber("Geometry.OCCSewFaces", sew ? 1 : 0);
    applyGmshNumbers(overrides);
    gmsh::clear();
    // With AbortOnError = 2 a failed read throws out of Gmsh's file reader with
    // its busy lock still set, and every later open silently reads nothing
    // (Gmsh 4.8.4). So read with errors logged, not thrown, and look at the log.
    // OpenCASCADE's IGES reader prints its own lines on std::cout ("Total
    // number of loaded entities"), past Gmsh's verbosity: below -v 3 they go.
    double verbosity = 0.0;
    gmsh::option::getNumber("General.Verbosity", verbosity);
    struct Muted {
      std::ostringstream sink;
      std::streambuf* saved;
      explicit Muted(bool on) : saved(on ? std::cout.rdbuf(sink.rdbuf()) : nullptr) {}
      ~Muted() {
        if (saved) std::cout.rdbuf(saved);
      }
    } muted(verbosity < 99);
    const std::string error = withErrorsLogged([&] { gmsh::open(path); });
    if (!error.empty()) fail(path, "not a readable " + ext.substr(1) + " file (" + error + ")");
  };
  open(healing.sewFaces == HealingOptions::Sew::kOn);
  if (healing.sewFaces == HealingOptions::Sew::kAutomatic && isIges(ext)) {
    gmsh::vectorpair faces;
    gmsh::model::getEntities(faces, 2);
    if (faces.size() > 1) open(true);
  }

  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities);
  if (entities.empty()) fail(path, "the model is empty (no CAD entities)");
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  if (surfaces.empty()) fail(path, "the model has no surfaces to mesh");
}

double defaultInitialSize(double diagonal) {
  return diagonal / 20.0;
}

void makeInitialMesh(const std::string& path, double size, double turnDeg,
                     const GmshNumbers& overrides) {
  if (!(size > 0.0)) {
    double xmin, ymin, zmin, xmax, ymax, zmax;
    gmsh::model::getBoundingBox(-1, -1, xmin, ymin, zmin, xmax, ymax, zmax);
    size = defaultInitialSize(std::hypot(xmax - xmin, ymax - ymin, zmax - zmin));
  }
  gmsh::option::setNumber("Mesh.MeshSizeMax", size);
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  // First-order straight triangles only: the core works on linear meshes.
  gmsh::option::setNumber("Mesh.ElementOrder", 1);
  gmsh::option::setNumber("Mesh.RecombineAll", 0);
  applyGmshNumbers(overrides);
  // Gmsh meshes surfaces in an OpenMP region, where an exception thrown by
  // AbortOnError = 2 terminates the process: collect errors instead and judge
  // the result by the surfaces left without triangles.
  std::string lastError = withErrorsLogged([] {
    gmsh::model::mesh::clear();
    gmsh::model::mesh::generate(2);
  });
  if (lastError.empty() && turnDeg > 0.0) {
    const InitialSizes sizes =
        turnCappedSizes(size, turnDeg * std::acos(-1.0) / 180.0, size / 16.0);
    if (sizes.anyCapped()) {
      gmsh::model::mesh::setSizeCallback(
          [&sizes](int dim, int tag, double, double, double) { return sizes.of(dim, tag); });
      lastError = withErrorsLogged([] {
        gmsh::model::mesh::clear();
        gmsh::model::mesh::generate(2);
      });
      gmsh::model::mesh::removeSizeCallback();
    }
  }

  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  std::string empty;
  int emptyCount = 0;
  for (const auto& [dim, tag] : surfaces) {
    std::vector<std::size_t> elements, nodes;
    gmsh::model::mesh::getElementsByType(2, elements, nodes, tag);
    if (elements.empty()) {
      if (emptyCount++ < 8) empty += (empty.empty() ? "" : ", ") + std::to_string(tag);
    }
  }
  if (emptyCount > 0)
    fail(path, "the geometry fails to mesh: " + std::to_string(emptyCount) +
                   " surface(s) got no triangles (surface " + empty +
                   (emptyCount > 8 ? ", ..." : "") + ")" +
                   (lastError.empty() ? std::string() : ": " + firstLine(lastError)));
}

}  // namespace remesh6d
