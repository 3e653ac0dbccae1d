// Element sizes for Gmsh's initial mesh, capped where its triangles turn the
// surface normal too much.
#pragma once

#include <map>

namespace remesh6d {

// Per entity: the initial mesh size, capped per surface so that its triangles
// turn the normal by at most `turn`. A coarse initial triangle spanning a whole
// fillet (hammer.iges: a quarter tube of radius ~190 under triangles of 2,000)
// leaves SAMPLING a fan of needles whose every split turns a face over, so the
// patch keeps edges of 22 L (docs/method.md, "The initial mesh").
class InitialSizes {
 public:
  // The size on entity (dim, tag): a surface's own, a curve's the smallest of
  // its surfaces', a point's the smallest of its curves'; `size` elsewhere.
  double of(int dim, int tag) const;
  bool anyCapped() const { return capped_; }

 private:
  friend InitialSizes turnCappedSizes(double size, double turn, double floor);
  double size_ = 0.0;
  bool capped_ = false;
  std::map<int, double> surface_, curve_, point_;
};

// Measures the current mesh of every surface of the current Gmsh model (the
// uncapped initial mesh): a triangle whose corner and centre normals differ by
// θ > turn caps its surface's size at its longest edge * turn / θ, never below
// `floor`.
InitialSizes turnCappedSizes(double size, double turn, double floor);

}  // namespace remesh6d
