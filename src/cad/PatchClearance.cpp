#include "cad/PatchClearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "cad/GmshCurve.hpp"

namespace remesh6d {

namespace {

// Samples per curve: dense enough that a chord of a circle of the strip's own
// size is within a few percent of the arc (the initial chain, at diagonal / 20,
// can be a hexagon on a small hole), and a few per initial chain edge on long
// curves: 64 samples on m6_screw's helix of 12 turns were chords of a sixth of
// a turn, 0.4 off the curve across a thread flank 0.125 wide.
constexpr int kMinSamples = 64;
constexpr int kSamplesPerChainEdge = 4;

double boxDistance(const BoundingBox& b, const Vec3& p) {
  return (p - p.cwiseMax(b.min).cwiseMin(b.max)).norm();
}

}  // namespace

PatchClearance::PatchClearance(const CadPatch& patch, const CadModelData& model,
                               const GmshSurface& surface, double weight)
    : metric_(weight) {
  std::unordered_map<std::size_t, Vec2> uvOf;
  for (const auto& node : patch.nodes) uvOf.emplace(node.id, node.uv);
  for (const CadCurve& c : model.curves) {
    if (c.degenerate || c.nodes.size() < 2) continue;
    if (std::find(patch.curves.begin(), patch.curves.end(), c.tag) == patch.curves.end()) continue;
    // The patch's (u, v) at the initial chain nodes: the hints of the samples.
    std::vector<Vec2> chainUV;
    for (std::size_t id : c.nodes) {
      const auto it = uvOf.find(id);
      if (it == uvOf.end()) break;
      chainUV.push_back(it->second);
    }
    if (chainUV.size() != c.nodes.size()) continue;
    Polyline line;
    line.tag = c.tag;
    line.begin = c.beginPoint;
    line.end = c.endPoint;
    const double t0 = c.t.front(), t1 = c.t.back();
    std::size_t k = 0;
    const int samples =
        std::max(kMinSamples, kSamplesPerChainEdge * static_cast<int>(c.t.size() - 1));
    for (int i = 0; i <= samples; ++i) {
      const double t = t0 + (t1 - t0) * i / samples;
      while (k + 2 < c.t.size() && c.t[k + 1] < t) ++k;
      const double span = c.t[k + 1] - c.t[k];
      const double w = span > 0 ? std::clamp((t - c.t[k]) / span, 0.0, 1.0) : 0.0;
      // The patch's own normal at the sample, projected from the blend of its
      // chain neighbours' (u, v). Blending their normals instead was off by
      // tens of degrees between the few initial nodes of a small hole's rim
      // (a hexagon), and a 45-degree chamfer of block.stp, 0.71 wide in 6D,
      // had clearances of up to 3.5: edges 4.5 long along it, all needles.
      const Vec3 x = GmshCurve::pointAt(c.tag, t);
      const Vec2 hint = surface.blendParameters(chainUV[k], chainUV[k + 1], w);
      const Vec3 n = surface.closestPoint(x, &hint).n;
      line.x.push_back(x);
      line.n.push_back(n);
      line.box.extend(x);
    }
    curves_.push_back(std::move(line));
  }
}

const PatchClearance::Polyline* PatchClearance::find(int tag) const {
  for (const Polyline& p : curves_)
    if (p.tag == tag) return &p;
  return nullptr;
}

double PatchClearance::distance(int curveTag, const Vec3& x, const Vec3& n) const {
  const Polyline* self = find(curveTag);
  const auto touches = [&](const Polyline& other) {
    if (!self) return false;
    for (int a : {self->begin, self->end})
      if (a >= 0 && (a == other.begin || a == other.end)) return true;
    return false;
  };
  double best = std::numeric_limits<double>::infinity();
  for (const Polyline& other : curves_) {
    if (&other == self || touches(other)) continue;
    // 6D distances are at least the 3D ones.
    if (boxDistance(other.box, x) >= best) continue;
    for (std::size_t i = 0; i + 1 < other.x.size(); ++i) {
      const Vec3 &a = other.x[i], &b = other.x[i + 1];
      const Vec3 ab = b - a;
      const double len2 = ab.squaredNorm();
      const double tau = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      Vec3 nq = (1 - tau) * other.n[i] + tau * other.n[i + 1];
      nq = nq.norm() > 1e-12 ? Vec3(nq.normalized()) : Vec3::Zero();
      best = std::min(best, metric_.length(x, n, a + tau * ab, nq));
    }
  }
  return best;
}

std::vector<PatchClearance::Sample> PatchClearance::samples() const {
  std::vector<Sample> out;
  for (const Polyline& line : curves_) {
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < line.x.size(); ++i)
      length += metric_.length(line.x[i], line.n[i], line.x[i + 1], line.n[i + 1]);
    for (std::size_t i = 0; i < line.x.size(); ++i)
      out.push_back(Sample{line.tag, static_cast<int>(i), line.x[i], line.n[i],
                           distance(line.tag, line.x[i], line.n[i]), length,
                           i + 1 < line.x.size()
                               ? metric_.length(line.x[i], line.n[i], line.x[i + 1], line.n[i + 1])
                               : 0.0});
  }
  return out;
}

}  // namespace remesh6d
