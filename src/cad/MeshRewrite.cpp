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
    // Compacted in place: what is kept moves down over what is dropped.
    std::size_t keptNodes = 0;
    for (std::size_t i = 0; i < e.nodeTags.size(); ++i) {
      if (droppedNodes.count(e.nodeTags[i])) continue;
      if (keptNodes != i) {
        e.nodeTags[keptNodes] = e.nodeTags[i];
        std::copy_n(e.xyz.begin() + 3 * i, 3, e.xyz.begin() + 3 * keptNodes);
        if (!e.parametric.empty())
          std::copy_n(e.parametric.begin() + perNode * i, perNode,
                      e.parametric.begin() + perNode * keptNodes);
      }
      ++keptNodes;
    }
    e.nodeTags.resize(keptNodes);
    e.xyz.resize(3 * keptNodes);
    if (!e.parametric.empty()) e.parametric.resize(perNode * keptNodes);
    for (std::size_t t = 0; t < e.types.size(); ++t) {
      std::vector<std::size_t>& elements = e.elements[t];
      std::vector<std::size_t>& nodes = e.elementNodes[t];
      const std::size_t n = elements.empty() ? 0 : nodes.size() / elements.size();
      std::size_t keptElements = 0;
      for (std::size_t k = 0; k < elements.size(); ++k) {
        if (dropped.count(elements[k])) continue;
        const auto changed = e.types[t] == 2 ? corners.find(elements[k]) : corners.end();
        if (changed != corners.end())
          std::copy(changed->second.begin(), changed->second.end(),
                    nodes.begin() + n * keptElements);
        else if (keptElements != k)
          std::copy_n(nodes.begin() + n * k, n, nodes.begin() + n * keptElements);
        elements[keptElements++] = elements[k];
      }
      elements.resize(keptElements);
      nodes.resize(n * keptElements);
    }
    mesh.push_back(std::move(e));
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
