// The initial mesh of a CAD model as plain data (no Gmsh types): what the curve
// and patch stages work on. Node ids are Gmsh node tags, the key that makes the
// patches share their curve nodes.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "geometry/Vec.hpp"

namespace remesh6d {

struct CadPoint {
  int tag = 0;
  std::size_t node = 0;  // 0 when Gmsh put no node on the point
  Vec3 x = Vec3::Zero();
};

struct CadCurve {
  int tag = 0;
  int beginPoint = -1, endPoint = -1;  // point tags, -1 when the curve has none
  bool closed = false;                 // begin and end are the same point (circle)
  bool degenerate = false;             // zero length (a pole or apex): no chain
  // The chain in increasing t, ends included; for a closed curve the first node
  // is repeated at the end (with the last parameter).
  std::vector<std::size_t> nodes;
  std::vector<double> t;
  std::vector<Vec3> x;
  std::vector<int> surfaces;  // adjacent surface tags
  // An open shell's border: one surface, on one side only (a seam has its
  // surface on both). The curve stage measures it with its conormal too.
  bool border = false;
};

struct CadPatch {
  int tag = 0;
  // Gmsh's triangles were reversed so that they agree with `normalSign` * getNormal
  // (and are outward for solids). GmshSurface returns normalSign * getNormal.
  int normalSign = 1;
  bool periodicU = false, periodicV = false;
  Vec2 uvMin = Vec2::Zero(), uvMax = Vec2::Zero();  // getParametrizationBounds

  struct Node {
    std::size_t id = 0;  // Gmsh node tag
    Vec3 x = Vec3::Zero();
    Vec2 uv = Vec2::Zero();
    int dim = 2;  // dimension of the entity the node is classified on
    int entity = 0;
  };
  std::vector<Node> nodes;
  // Local node indices, counter-clockwise seen from the normal side.
  std::vector<std::array<int, 3>> triangles;
  // Per corner uv, continuous inside each triangle: a seam node has one uv per
  // side of the seam, Node::uv holds one of them.
  std::vector<std::array<Vec2, 3>> cornerUV;
  std::vector<int> curves;   // boundary curve tags (a seam curve appears once)
  std::vector<int> volumes;  // volumes bounded by this surface
};

struct CadModelData {
  BoundingBox box;
  std::vector<CadPoint> points;
  std::vector<CadCurve> curves;
  std::vector<CadPatch> patches;
  std::vector<int> volumes;  // volume tags
};

}  // namespace remesh6d
