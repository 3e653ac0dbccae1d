// The judge's Gmsh side: any mesh file Gmsh reads as a triangle soup, and a CAD
// model as a judge reference (exact closest points, dense exact samples).
// Self-contained: it uses the CAD layer (loader, extraction, GmshSurface) only
// through their public headers.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cad/CadModelData.hpp"
#include "initial/TriangleSoup.hpp"
#include "judge/MeshJudge.hpp"

namespace remesh6d {

class GmshSurface;
class TriangleTree;

// Every triangle of every surface of `path` (.msh, .stl, .mesh, .vtk, ... whatever
// Gmsh's merge reads) into a fresh model of the running GmshSession: quadrangles
// are cut in two, high-order elements keep their corner nodes, nodes are indexed
// in tag order and never merged (duplicates are the judge's to count). Throws
// std::runtime_error with one line naming the file when it is missing,
// unreadable or holds no surface element.
TriangleSoup readTriangleMesh(const std::string& path);

// A CAD file (STEP, IGES, BREP, .geo) as the exact reference of a mesh. Loads it
// into a fresh model of the running GmshSession (which must outlive this object)
// and meshes it with Gmsh (`sampleSize`, <= 0: diagonal / 100: Gmsh meshes
// 4x slower at diagonal / 200, and the exact projections do not need it). The
// guide mesh only guides: closest points are Newton projections on the CAD patches
// (GmshSurface) from the fine mesh's nearest triangles, and samples are fine-mesh
// sub-triangle centroids projected on their patch.
class CadReference : public Surface {
 public:
  // Throws std::runtime_error naming the file when it cannot be loaded or meshed.
  explicit CadReference(const std::string& path, double sampleSize = 0.0, int threads = 0);
  ~CadReference() override;

  // Closest point over all patches (the normal oriented as the extraction does:
  // outward for solids); `hint` is ignored, a uv means nothing across patches.
  SurfacePoint closestPoint(const Vec3& p, const Vec2* hint) const override;
  // The same; among the patches within 1e-7 of the diagonal of the closest, the
  // one whose normal is nearest `facing` (coincident faces of touching solids).
  SurfacePoint closestPointFacing(const Vec3& p, const Vec3& facing) const;
  // The normals at a triangle's corners on the patch closest to its centroid
  // (facing the triangle): the lift the remesher gives a triangle of that patch.
  std::array<Vec3, 3> cornerNormals(const Vec3& a, const Vec3& b, const Vec3& c) const;
  BoundingBox boundingBox() const override { return model_.box; }

  // About `count` points on the patches, weighted by area.
  std::vector<WeightedPoint> sample(std::size_t count) const;

  // A JudgeReference viewing this object (which must outlive it).
  JudgeReference reference() const;

  double sampleSize() const { return sampleSize_; }
  std::size_t patches() const { return model_.patches.size(); }
  std::size_t fineTriangles() const;

 private:
  struct Patch;
  std::string path_;
  double sampleSize_ = 0.0;
  int threads_ = 0;
  CadModelData model_;
  std::vector<std::unique_ptr<Patch>> patches_;
  double maxChord_ = 0.0;
  void measureChords();
  SurfacePoint closest(const Vec3& p, const Vec3* facing, std::size_t* patch = nullptr) const;
};

}  // namespace remesh6d
