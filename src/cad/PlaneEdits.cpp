#include "cad/PlaneEdits.hpp"

#include <array>
#include <map>
#include <unordered_map>

namespace remesh6d {

std::vector<char> applyPlaneEdits(const std::vector<TriMesh*>& meshes, const std::vector<int>& tags,
                                  const std::vector<PlaneEdit>& edits, std::vector<char>& touched) {
  using Key = std::array<double, 3>;
  std::unordered_map<int, std::size_t> patchOf;
  for (std::size_t i = 0; i < tags.size(); ++i) patchOf.emplace(tags[i], i);
  // The vertices of the patches asked, by exact position (built once per patch).
  std::unordered_map<std::size_t, std::map<Key, TriMesh::Index>> vertexAt;
  const auto find = [&](std::size_t i, const Vec3& x) {
    auto [it, added] = vertexAt.try_emplace(i);
    if (added) {
      const TriMesh& mesh = *meshes[i];
      for (TriMesh::Index v = 0; v < mesh.vertexSlots(); ++v)
        if (mesh.vertexAlive(v)) {
          const Vec3& p = mesh.position(v);
          it->second.emplace(Key{p.x(), p.y(), p.z()}, v);
        }
    }
    const auto v = it->second.find(Key{x.x(), x.y(), x.z()});
    return v == it->second.end() ? TriMesh::kInvalid : v->second;
  };

  touched.assign(meshes.size(), 0);
  std::vector<char> made(edits.size(), 0);
  for (std::size_t k = 0; k < edits.size(); ++k) {
    const PlaneEdit& e = edits[k];
    const auto patch = patchOf.find(e.surface);
    if (patch == patchOf.end()) continue;
    const std::size_t i = patch->second;
    const TriMesh::Index a = find(i, e.a), b = find(i, e.b);
    if (a == TriMesh::kInvalid || b == TriMesh::kInvalid) continue;
    TriMesh& mesh = *meshes[i];
    const TriMesh::Index h = mesh.findHalfedge(a, b);
    if (h == TriMesh::kInvalid) continue;
    if (e.collapse) {
      if (mesh.isLocked(a) || mesh.isBoundaryVertex(a) || mesh.collapse(h) == TriMesh::kInvalid)
        continue;
      vertexAt[i].erase(Key{e.a.x(), e.a.y(), e.a.z()});
    } else if (!mesh.flip(h)) {
      continue;
    }
    made[k] = 1;
    touched[i] = 1;
  }
  return made;
}

}  // namespace remesh6d
