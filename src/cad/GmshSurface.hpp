// A CAD surface patch behind the core's Surface interface: exact closest points
// by Newton in (u, v) on Gmsh's parametrization, starting from the caller's hint.
#pragma once

#include <atomic>
#include <memory>
#include <unordered_map>
#include <vector>

#include "cad/CadModelData.hpp"
#include "geometry/Surface.hpp"

namespace remesh6d {

// True when the surface derivatives [Su, Sv] (6 numbers, Gmsh's layout) are
// degenerate: a pole or an apex, where getNormal cannot be trusted.
bool isSingular(const std::vector<double>& d1);

class GmshSurface : public Surface {
 public:
  // `patch` gives the tag, the orientation sign, the periodicity and the initial
  // nodes (used for queries without a hint and for the trimming test).
  explicit GmshSurface(const CadPatch& patch);
  ~GmshSurface() override;

  SurfacePoint closestPoint(const Vec3& p, const Vec2* hint) const override;
  Vec2 blendParameters(const Vec2& a, const Vec2& b, double w) const override;
  BoundingBox boundingBox() const override { return box_; }

  int tag() const { return tag_; }
  // The point and oriented normal at given parameters.
  SurfacePoint evaluate(const Vec2& uv) const;
  // Sine of the angle between Su and Sv at uv: 0 at a pole (Su or Sv vanishes,
  // up to 1e-8 of the other), and near 0 where the parametrization folds
  // (PatchJob::foldedCorners).
  double derivativeSine(const Vec2& uv) const;
  // True when uv lies on the trimmed face (not in a hole, not past a trim curve).
  bool inside(const Vec2& uv) const;
  // For the judge: a projection that the sampled trim test puts past a trim
  // curve is asked to Gmsh's isInside before it is pulled back, when the pull-back
  // would move it farther than it is from the query (so a wrong pull-back let
  // through at most doubles a distance), within a budget per surface. The
  // sampled test is coarse where the parametrization folds: capot.brep's point
  // 0.002 from its surface 15 was pulled back 0.25 away.
  void decideTrimCrossingsExactly() { exactCrossingsLeft_ = kExactCrossingBudget; }

  // Counters of the slow paths, for the report on per-query costs.
  struct Counters {
    std::atomic<long> queries{0}, newtonFailures{0}, insideCalls{0}, trimmed{0};
    std::atomic<long> iterations{0}, parityTests{0}, acrossPole{0}, exactCrossings{0};
  };
  const Counters& counters() const { return *counters_; }

 private:
  // What one getValue + getDerivative gives at uv: a Newton iterate, and with
  // Su x Sv the normal, so an answer needs no further Gmsh call.
  struct Local {
    Vec2 uv = Vec2::Zero();
    Vec3 x = Vec3::Zero(), su = Vec3::Zero(), sv = Vec3::Zero();
  };
  void value(const Vec2& uv, Local& e) const;
  void derivatives(Local& e) const;
  SurfacePoint pointFrom(const Local& e) const;

  Vec2 wrap(Vec2 uv) const;   // into the parameter bounds along periodic directions
  Vec2 clamp(Vec2 uv) const;  // into the bounds along the other directions
  bool newton(const Vec3& p, Vec2& uv, Local& e) const;
  // Newton stopped on a singular point (a pole, an apex) away from p: restarts
  // from points just off the collapsed line, all around it; true if one is nearer.
  bool acrossSingularity(const Vec3& p, Vec2& uv, Local& e) const;
  Vec2 nearestNodeUV(const Vec3& p) const;
  Vec3 normalAt(const Vec2& uv) const;
  int cellOf(const Vec2& uv) const;
  // 1: the uv segment a -> b (b next to a, not wrapped) crosses a trim curve;
  // 0: it does not; -1: too long to tell from the cells.
  int crossesTrim(const Vec2& a, const Vec2& b) const;
  // Inside test near a trim curve without isInside: the parity of the sampled
  // trim segments crossed on the way to the nearest classified cell of the same
  // row or column. -1 when no such cell is within reach.
  int parityInside(const Vec2& uv) const;
  // Gmsh's isInside while decideTrimCrossingsExactly's budget lasts; false after.
  bool insideByGmsh(const Vec2& uv) const;
  // uv lies on a sampled trim segment, up to roundoff.
  bool onTrim(const Vec2& uv) const;
  void addSegment(const Vec2& a, const Vec2& b);

  int tag_;
  int normalSign_;
  // getNormal = frameSign_ * (Su x Sv) / |Su x Sv| (OCC flips reversed faces):
  // measured once, so that queries take the normal from their own derivatives.
  int frameSign_ = 1;
  bool periodicU_, periodicV_;
  Vec2 uvMin_, uvMax_;
  BoundingBox box_;
  std::vector<Vec3> nodeX_;
  std::vector<Vec2> nodeUV_;
  // Trimming cache on a uv grid: 0 unknown, 1 inside, 2 outside, 3 near a trim
  // curve (decided by parityInside). isInside costs 3 us to milliseconds, Newton
  // about 1 us, so neither region asks Gmsh on the hot path.
  static constexpr int kGrid = 256;
  std::unique_ptr<std::atomic<signed char>[]> cells_;
  // The sampled trim curves as uv segments, filed under every cell near them,
  // each in that cell's own period image: a projection that does not cross one
  // stays on the side of its start, with no isInside call (3-165 us each).
  struct Segment {
    Vec2 a, b;
    long id;  // the same sampled segment in the same period image: counted once
  };
  long segmentCount_ = 0;
  // isInside is unbounded in cost (minutes on crankarm's faces with many
  // edges): where the cheap rules cannot answer, at most this many calls per
  // surface; past it the face's parameter box decides.
  static constexpr long kInsideBudget = 2000;
  mutable std::atomic<long> insideLeft_{kInsideBudget};
  // decideTrimCrossingsExactly's budget; 0: off (the remesher's queries).
  static constexpr long kExactCrossingBudget = 20000;
  mutable std::atomic<long> exactCrossingsLeft_{0};
  std::unordered_map<int, std::vector<Segment>> segments_;
  std::unique_ptr<Counters> counters_;
};

}  // namespace remesh6d
