#include "cad/TriangleEstimate.hpp"

#include <algorithm>
#include <cmath>

namespace remesh6d {

namespace {

// The area of an equilateral triangle of side 1.
const double kUnitArea = std::sqrt(3.0) / 4.0;
// Initial triangles (diagonal / 20) are split at most this many times (4^5
// pieces): enough to follow the grading around a curve sampled at L / 24.
constexpr int kMaxDepth = 5;
// L grows at most this much over the L of the area alone. The estimate takes
// a strongly curved small fillet for area, but the patch stage meshes it worse,
// with more triangles, at a coarser L (fridge_opened's quarter tori: 2,401 ->
// 4,847 triangles from L = 5.2 to 11.2, the model 48.7k -> 53.8k, mean smallest
// angle 37 -> 25 deg; at 1.5 L0: 42.2k, 33 deg, 24 patches below the quality
// asked, as at L0).
constexpr double kMaxGrowth = 1.5;
// The least worthwhile slope of log count against log L.
constexpr double kFlatSlope = 0.5;

Vec3 meanNormal(const Vec3& a, const Vec3& b) {
  const Vec3 m = a + b;
  return m.norm() > 1e-12 ? Vec3(m.normalized()) : Vec3::Zero();
}

}  // namespace

TriangleEstimate::TriangleEstimate(std::vector<Patch> patches, const RemeshOptions& options)
    : patches_(std::move(patches)), options_(options) {}

double TriangleEstimate::integrate(const GradedSizes& active, const Vec3 (&x)[3],
                                   const Vec3 (&n)[3], double area6, double L, int depth) const {
  const Vec3 c = (x[0] + x[1] + x[2]) / 3.0;
  const Vec3 nc = meanNormal(meanNormal(n[0], n[1]), n[2]);
  const double size = active.sizeAt(c, nc, L);
  const double diameter =
      std::max({(x[0] - x[1]).norm(), (x[1] - x[2]).norm(), (x[2] - x[0]).norm()});
  // A piece twice the local size is fine for a count: the size varies
  // slowly (kSizeGradation) across it.
  if (depth >= kMaxDepth || diameter <= 2.0 * size || active.empty())
    return area6 / (kUnitArea * size * size);
  // Four pieces by the edge midpoints, a quarter of the 6D area each.
  const Vec3 m[3] = {0.5 * (x[0] + x[1]), 0.5 * (x[1] + x[2]), 0.5 * (x[2] + x[0])};
  const Vec3 mn[3] = {meanNormal(n[0], n[1]), meanNormal(n[1], n[2]), meanNormal(n[2], n[0])};
  const Vec3 pieces[4][3] = {
      {x[0], m[0], m[2]}, {m[0], x[1], m[1]}, {m[2], m[1], x[2]}, {m[0], m[1], m[2]}};
  const Vec3 normals[4][3] = {
      {n[0], mn[0], mn[2]}, {mn[0], n[1], mn[1]}, {mn[2], mn[1], n[2]}, {mn[0], mn[1], mn[2]}};
  double sum = 0.0;
  for (int k = 0; k < 4; ++k)
    sum += integrate(active, pieces[k], normals[k], 0.25 * area6, L, depth + 1);
  return sum;
}

double TriangleEstimate::count(double L) const {
  RemeshOptions at = options_;
  at.targetLength = L;
  const double floor = at.sizeFloor();
  double total = 0.0;
  for (const Patch& p : patches_) {
    GradedSizes active(options_.normalWeight());
    double edges = 0.0;
    for (std::size_t i = 0; i < p.sources.size(); ++i) {
      const Source& s = p.sources[i];
      // The curve stage's target: twice the clearance within [floor, L]; a
      // curve shorter than that is one edge.
      const double target = std::min(std::clamp(2.0 * s.clearance, floor, L), s.curveLength);
      // Edges on this stretch, and their 6D length with this patch's normals.
      const double density = s.longestStep / target;
      edges += density;
      const double spacing =
          s.longestStep > 0 ? std::max(target * s.step / s.longestStep, options_.minEdgeLength) : L;
      // Every fourth sample as a size source: 16 a curve follow the spacing
      // closely enough for a count, at a quarter of the cost.
      if (spacing < 0.5 * L && i % 4 == 0) active.add(s.x, s.n, spacing);
    }
    double area = 0.0;
    for (const Triangle& t : p.triangles) area += integrate(active, t.x, t.n, t.area6, L, 0);
    total += std::max(area, edges);
  }
  return total;
}

double TriangleEstimate::targetLengthFor(double triangles, double plain) const {
  // Secant steps on log count against log L, from the slope -2 of a count that
  // is all area (each count costs a pass over every patch).
  double l0 = plain, n0 = count(l0);
  if (n0 <= triangles) return plain;
  double slope = -2.0;
  double best = l0, bestError = std::abs(std::log(n0 / triangles));
  for (int i = 0; i < 8 && bestError > 0.02; ++i) {
    const double l1 = std::min(l0 * std::exp(std::log(triangles / n0) / slope), kMaxGrowth * plain);
    const double n1 = count(l1);
    const double error = std::abs(std::log(n1 / triangles));
    if (error < bestError) {
      best = l1;
      bestError = error;
    }
    const double ds = std::log(n1 / n0), dl = std::log(l1 / l0);
    if (std::abs(dl) < 1e-9) break;
    // Where the count hardly falls any more, the rest is the curve network
    // and the grading around short curves, which a larger L does not thin out
    // (as1_tu_203: 58k triangles at L0, 45k at 4 L0, and 43 patches below the
    // quality asked instead of 16): stay before that stretch.
    if (ds / dl > -kFlatSlope) return std::min(best, l0);
    slope = std::max(ds / dl, -4.0);
    l0 = l1;
    n0 = n1;
  }
  return best;
}

}  // namespace remesh6d
