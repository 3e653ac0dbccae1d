#include "cad/MeshRewrite.hpp"

#include <gmsh.h>

#include <algorithm>
#include <vector>

namespace remesh6d {

namespace {

// The mesh of one model entity as Gmsh's API gives it, to be written back.
struct EntityMesh {
  int dim = 0, tag = 0;
  std::vector<std::size_t> nodeTags;
  std::vector<double> xyz, parametric;
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> elements, elementNodes;
};

}  // namespace

void rewriteModelMesh(const MeshChanges& changes) {
  const auto& corners = changes.triangleCorners;
  const auto& dropped = changes.droppedElements;
  const auto& droppedNodes = changes.droppedNodes;
  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities);
  std::vector<EntityMesh> mesh;
  for (const auto& [dim, tag] : entities) {
    EntityMesh e;
    e.dim = dim;
    e.tag = tag;
    gmsh::model::mesh::getNodes(e.nodeTags, e.xyz, e.parametric, dim, tag, false, true);
    gmsh::model::mesh::getElements(e.types, e.elements, e.elementNodes, dim, tag);
    const std::size_t perNode = e.parametric.size() / std::max<std::size_t>(1, e.nodeTags.size());
    if (e.parametric.size() != perNode * e.nodeTags.size()) e.parametric.clear();
    EntityMesh kept = e;
    kept.nodeTags.clear();
    kept.xyz.clear();
    kept.parametric.clear();
    for (std::size_t i = 0; i < e.nodeTags.size(); ++i) {
      if (droppedNodes.count(e.nodeTags[i])) continue;
      kept.nodeTags.push_back(e.nodeTags[i]);
      kept.xyz.insert(kept.xyz.end(), e.xyz.begin() + 3 * i, e.xyz.begin() + 3 * i + 3);
      if (!e.parametric.empty())
        kept.parametric.insert(kept.parametric.end(), e.parametric.begin() + perNode * i,
                               e.parametric.begin() + perNode * (i + 1));
    }
    for (std::size_t t = 0; t < e.types.size(); ++t) {
      const std::size_t n =
          e.elements[t].empty() ? 0 : e.elementNodes[t].size() / e.elements[t].size();
      kept.elements[t].clear();
      kept.elementNodes[t].clear();
      for (std::size_t k = 0; k < e.elements[t].size(); ++k) {
        const std::size_t element = e.elements[t][k];
        if (dropped.count(element)) continue;
        kept.elements[t].push_back(element);
        const auto changed = e.types[t] == 2 ? corners.find(element) : corners.end();
        if (changed != corners.end())
          kept.elementNodes[t].insert(kept.elementNodes[t].end(), changed->second.begin(),
                                      changed->second.end());
        else
          kept.elementNodes[t].insert(kept.elementNodes[t].end(), e.elementNodes[t].begin() + n * k,
                                      e.elementNodes[t].begin() + n * (k + 1));
      }
    }
    mesh.push_back(std::move(kept));
  }
  gmsh::model::mesh::clear();
  for (const EntityMesh& e : mesh)
    if (!e.nodeTags.empty())
      gmsh::model::mesh::addNodes(e.dim, e.tag, e.nodeTags, e.xyz,
                                  e.dim > 0 ? e.parametric : std::vector<double>{});
  for (const EntityMesh& e : mesh)
    if (!e.types.empty())
      gmsh::model::mesh::addElements(e.dim, e.tag, e.types, e.elements, e.elementNodes);
}

}  // namespace remesh6d
