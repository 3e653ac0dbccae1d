#include "cad/MshWriter.hpp"

#include <gmsh.h>

#include <memory>
#include <stdexcept>

#include "cad/GmshSession.hpp"
#include "cad/TemporaryOutput.hpp"

namespace remesh6d {

namespace {

// Restores the caller's current model (if any) and drops ours, whatever happens.
class ScratchModel {
 public:
  ScratchModel() {
    std::vector<std::string> names;
    gmsh::model::list(names);
    if (!names.empty()) gmsh::model::getCurrent(previous_);
    gmsh::model::add(kName);
  }
  ~ScratchModel() {
    try {
      gmsh::model::setCurrent(kName);
      gmsh::model::remove();
      if (!previous_.empty()) gmsh::model::setCurrent(previous_);
    } catch (...) {
    }
  }
  static constexpr const char* kName = "remesh6d_trimesh";

 private:
  std::string previous_;
};

}  // namespace

void writeTriMesh(const TriMesh& mesh, const std::vector<double>& faceValues,
                  const std::string& viewName, const std::string& path) {
  TriangleSoup soup;
  soup.points.reserve(static_cast<std::size_t>(mesh.vertexSlots()));
  for (TriMesh::Index v = 0; v < mesh.vertexSlots(); ++v) soup.points.push_back(mesh.position(v));
  soup.triangles.reserve(static_cast<std::size_t>(mesh.numFaces()));
  for (TriMesh::Index f = 0; f < mesh.faceSlots(); ++f) {
    if (!mesh.faceAlive(f)) continue;
    const auto t = mesh.faceVertices(f);
    soup.triangles.push_back(
        {static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
  }
  writeTriangleSoup(soup, faceValues, viewName, path);
}

void writeTriangleSoup(const TriangleSoup& soup, const std::vector<double>& faceValues,
                       const std::string& viewName, const std::string& path) {
  const std::string context = "cannot write '" + path + "'";
  if (faceValues.size() != soup.triangles.size())
    throw std::invalid_argument(context + ": " + std::to_string(faceValues.size()) +
                                " face values for " + std::to_string(soup.triangles.size()) +
                                " faces");

  std::unique_ptr<GmshSession> ownSession;
  if (!GmshSession::active()) ownSession = std::make_unique<GmshSession>(0);

  // Gmsh node tags must be positive and dense: number the points in order of first use.
  std::vector<std::size_t> nodeOf(soup.points.size(), 0);
  std::vector<std::size_t> nodeTags, elementNodes, elementTags;
  std::vector<double> coords;
  elementNodes.reserve(3 * soup.triangles.size());
  for (const auto& t : soup.triangles) {
    for (int v : t) {
      std::size_t& tag = nodeOf.at(static_cast<std::size_t>(v));
      if (tag == 0) {
        tag = nodeTags.size() + 1;
        nodeTags.push_back(tag);
        const Vec3& x = soup.points[static_cast<std::size_t>(v)];
        coords.insert(coords.end(), {x.x(), x.y(), x.z()});
      }
      elementNodes.push_back(tag);
    }
    elementTags.push_back(elementTags.size() + 1);
  }

  TemporaryOutput output(path);
  gmshCall(context, [&] {
    ScratchModel model;
    const int surface = gmsh::model::addDiscreteEntity(2);
    gmsh::model::mesh::addNodes(2, surface, nodeTags, coords);
    gmsh::model::mesh::addElementsByType(surface, 2, elementTags, elementNodes);

    gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
    gmsh::option::setNumber("Mesh.Binary", 0);
    gmsh::write(output.path());

    const int view = gmsh::view::add(viewName);
    std::vector<std::vector<double>> data;
    data.reserve(faceValues.size());
    for (double value : faceValues) data.push_back({value});
    gmsh::view::addModelData(view, 0, ScratchModel::kName, "ElementData", elementTags, data, 0.0,
                             1);
    // The view goes into the same .msh ($ElementData after $Elements); other
    // formats cannot hold it.
    // SaveMesh 0, or Gmsh appends a second copy of the mesh before the data.
    if (lowerExtension(path) == ".msh") {
      gmsh::option::setNumber("PostProcessing.SaveMesh", 0);
      gmsh::option::setNumber("PostProcessing.SaveInterpolationMatrices", 0);
      gmsh::view::write(view, output.path(), true);
    }
    gmsh::view::remove(view);
  });
  output.commit();
}

}  // namespace remesh6d
