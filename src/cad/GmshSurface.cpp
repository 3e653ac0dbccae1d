#include "cad/GmshSurface.hpp"

#include <gmsh.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "cad/GmshCurve.hpp"

namespace remesh6d {

namespace {

// Reused by every query of a thread: the Gmsh API takes and fills std::vector,
// and a fresh vector per call would allocate in the innermost loop.
struct Buffers {
  std::vector<double> uv = std::vector<double>(2);
  std::vector<double> x, d1, d2, n, xyz = std::vector<double>(3), closest, param;
};
Buffers& buffers() {
  thread_local Buffers b;
  return b;
}

Vec3 vec(const std::vector<double>& a, std::size_t i = 0) {
  return Vec3(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
}

}  // namespace

GmshSurface::GmshSurface(const CadPatch& patch)
    : tag_(patch.tag),
      normalSign_(patch.normalSign),
      periodicU_(patch.periodicU),
      periodicV_(patch.periodicV),
      uvMin_(patch.uvMin),
      uvMax_(patch.uvMax),
      cells_(new std::atomic<signed char>[kGrid * kGrid]),
      counters_(std::make_unique<Counters>()) {
  for (const auto& n : patch.nodes) {
    nodeX_.push_back(n.x);
    nodeUV_.push_back(n.uv);
    box_.extend(n.x);
  }
  for (int i = 0; i < kGrid * kGrid; ++i) cells_[i] = 0;

  // Cells crossed by a boundary curve, and their neighbours, are "near the trim":
  // each curve is sampled through its uv image on this surface, at least two
  // samples per cell it crosses (a coarse pass measures that), so no crossed
  // cell is missed; the neighbours cover the rest of the cell-wide margin.
  bool mapped = true;
  std::vector<double> tmin, tmax, ts, uv;
  const Vec2 span = uvMax_ - uvMin_;
  const auto sample = [&](int curve, int count, int which) {
    ts.resize(static_cast<std::size_t>(count) + 1);
    for (int i = 0; i <= count; ++i)
      ts[static_cast<std::size_t>(i)] = tmin[0] + (tmax[0] - tmin[0]) * i / count;
    gmsh::model::reparametrizeOnSurface(1, curve, ts, tag_, uv, which);
  };
  for (int curve : patch.curves) {
    gmsh::model::getParametrizationBounds(1, curve, tmin, tmax);
    for (int which = 0; which < 2; ++which) {
      try {
        constexpr int kCoarse = 64;
        sample(curve, kCoarse, which);
        double cellsCrossed = 0.0;
        for (std::size_t i = 1; 2 * i + 1 < uv.size(); ++i) {
          Vec2 d(uv[2 * i] - uv[2 * i - 2], uv[2 * i + 1] - uv[2 * i - 1]);
          d = blendParameters(Vec2::Zero(), d, 1.0);  // the short way across a seam
          cellsCrossed += std::abs(d.x()) / span.x() * kGrid + std::abs(d.y()) / span.y() * kGrid;
        }
        const int count = static_cast<int>(std::min(20000.0, std::ceil(2.0 * cellsCrossed)));
        if (count > kCoarse) sample(curve, count, which);
      } catch (const std::string&) {
        if (which == 0) mapped = false;
        break;
      }
      for (std::size_t i = 1; 2 * i + 1 < uv.size(); ++i)
        addSegment(Vec2(uv[2 * i - 2], uv[2 * i - 1]), Vec2(uv[2 * i], uv[2 * i + 1]));
    }
  }
  if (!mapped) {
    for (int i = 0; i < kGrid * kGrid; ++i) cells_[i] = 3;
    return;
  }
  // The cells away from the trim curves fall into connected regions that are
  // wholly inside or wholly outside: one isInside call per region (at its first
  // cell's centre) classifies them all, instead of one call per cell.
  std::vector<int> stack;
  std::vector<double> centre(2);
  for (int seed = 0; seed < kGrid * kGrid; ++seed) {
    if (cells_[seed] != 0) continue;
    centre[0] = uvMin_.x() + (seed % kGrid + 0.5) / kGrid * span.x();
    centre[1] = uvMin_.y() + (seed / kGrid + 0.5) / kGrid * span.y();
    const signed char state = gmsh::model::isInside(2, tag_, centre) > 0 ? 1 : 2;
    cells_[seed] = state;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int ci = c % kGrid, cj = c / kGrid;
      const int around[4][2] = {{ci - 1, cj}, {ci + 1, cj}, {ci, cj - 1}, {ci, cj + 1}};
      for (const auto& n : around) {
        int i2 = n[0], j2 = n[1];
        if (periodicU_) i2 = (i2 + kGrid) % kGrid;
        if (periodicV_) j2 = (j2 + kGrid) % kGrid;
        if (i2 < 0 || i2 >= kGrid || j2 < 0 || j2 >= kGrid) continue;
        const int k = j2 * kGrid + i2;
        if (cells_[k] != 0) continue;
        cells_[k] = state;
        stack.push_back(k);
      }
    }
  }
}

void GmshSurface::addSegment(const Vec2& a, const Vec2& bIn) {
  const Vec2 b = blendParameters(a, bIn, 1.0);  // the short way across a seam
  for (const Vec2& end : {a, b}) {
    const Vec2 home = wrap(end);
    const Vec2 shift = home - end;  // this end's cell sees the segment in its own image
    const int c = cellOf(home);
    if (c < 0) continue;
    const int ci = c % kGrid, cj = c / kGrid;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        int i2 = ci + di, j2 = cj + dj;
        Vec2 image = shift;
        const Vec2 span = uvMax_ - uvMin_;
        if (periodicU_ && (i2 < 0 || i2 >= kGrid)) {
          image.x() += i2 < 0 ? span.x() : -span.x();
          i2 = (i2 + kGrid) % kGrid;
        }
        if (periodicV_ && (j2 < 0 || j2 >= kGrid)) {
          image.y() += j2 < 0 ? span.y() : -span.y();
          j2 = (j2 + kGrid) % kGrid;
        }
        if (i2 < 0 || i2 >= kGrid || j2 < 0 || j2 >= kGrid) continue;
        cells_[j2 * kGrid + i2] = 3;
        segments_[j2 * kGrid + i2].push_back(Segment{a + image, b + image});
      }
  }
}

int GmshSurface::crossesTrim(const Vec2& a, const Vec2& b) const {
  const Vec2 span = uvMax_ - uvMin_;
  if (!(span.x() > 0) || !(span.y() > 0)) return -1;
  const auto cellCoord = [&](const Vec2& p) {
    return Vec2((p.x() - uvMin_.x()) / span.x() * kGrid, (p.y() - uvMin_.y()) / span.y() * kGrid);
  };
  const Vec2 ca = cellCoord(a), cb = cellCoord(b);
  const int i0 = static_cast<int>(std::floor(std::min(ca.x(), cb.x()))),
            i1 = static_cast<int>(std::floor(std::max(ca.x(), cb.x())));
  const int j0 = static_cast<int>(std::floor(std::min(ca.y(), cb.y()))),
            j1 = static_cast<int>(std::floor(std::max(ca.y(), cb.y())));
  if (i1 - i0 > 8 || j1 - j0 > 8) return -1;
  const auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
  };
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      int wi = i, wj = j;
      Vec2 image = Vec2::Zero();
      if (periodicU_) {
        wi = ((i % kGrid) + kGrid) % kGrid;
        image.x() = (i - wi) / kGrid * span.x();
      }
      if (periodicV_) {
        wj = ((j % kGrid) + kGrid) % kGrid;
        image.y() = (j - wj) / kGrid * span.y();
      }
      if (wi < 0 || wi >= kGrid || wj < 0 || wj >= kGrid) return -1;  // past the bounds
      const auto it = segments_.find(wj * kGrid + wi);
      if (it == segments_.end()) continue;
      for (const Segment& s : it->second) {
        const Vec2 p = s.a + image, q = s.b + image;
        const double d1 = orient(a, b, p), d2 = orient(a, b, q);
        const double d3 = orient(p, q, a), d4 = orient(p, q, b);
        // Touching counts as crossing: then Gmsh decides.
        if (d1 * d2 <= 0 && d3 * d4 <= 0) return 1;
      }
    }
  return 0;
}

GmshSurface::~GmshSurface() {
  if (std::getenv("REMESH6D_DEBUG_COUNTERS"))
    std::fprintf(stderr,
                 "surface %d: %ld queries, %ld Newton failures, %ld isInside calls, %ld trimmed\n",
                 tag_, counters_->queries.load(), counters_->newtonFailures.load(),
                 counters_->insideCalls.load(), counters_->trimmed.load());
}

int GmshSurface::cellOf(const Vec2& uvIn) const {
  const Vec2 uv = wrap(uvIn);
  const Vec2 span = uvMax_ - uvMin_;
  if (!(span.x() > 0) || !(span.y() > 0)) return -1;
  const double fu = (uv.x() - uvMin_.x()) / span.x(), fv = (uv.y() - uvMin_.y()) / span.y();
  if (!(fu >= 0 && fu <= 1 && fv >= 0 && fv <= 1)) return -1;
  const int i = std::min(kGrid - 1, static_cast<int>(fu * kGrid));
  const int j = std::min(kGrid - 1, static_cast<int>(fv * kGrid));
  return j * kGrid + i;
}

Vec2 GmshSurface::wrap(Vec2 uv) const {
  const Vec2 span = uvMax_ - uvMin_;
  if (periodicU_ && span.x() > 0)
    uv.x() = uvMin_.x() + std::fmod(std::fmod(uv.x() - uvMin_.x(), span.x()) + span.x(), span.x());
  if (periodicV_ && span.y() > 0)
    uv.y() = uvMin_.y() + std::fmod(std::fmod(uv.y() - uvMin_.y(), span.y()) + span.y(), span.y());
  return uv;
}

Vec2 GmshSurface::clamp(Vec2 uv) const {
  if (!periodicU_) uv.x() = std::min(std::max(uv.x(), uvMin_.x()), uvMax_.x());
  if (!periodicV_) uv.y() = std::min(std::max(uv.y(), uvMin_.y()), uvMax_.y());
  return uv;
}

Vec2 GmshSurface::blendParameters(const Vec2& a, const Vec2& b, double w) const {
  Vec2 d = b - a;
  const Vec2 span = uvMax_ - uvMin_;
  if (periodicU_ && span.x() > 0) d.x() -= span.x() * std::round(d.x() / span.x());
  if (periodicV_ && span.y() > 0) d.y() -= span.y() * std::round(d.y() / span.y());
  return a + w * d;
}

bool GmshSurface::inside(const Vec2& uv) const {
  const int c = cellOf(uv);
  if (c < 0) return false;
  const signed char state = cells_[c].load(std::memory_order_relaxed);
  if (state == 1) return true;
  if (state == 2) return false;
  counters_->insideCalls.fetch_add(1, std::memory_order_relaxed);
  Buffers& b = buffers();
  const Vec2 w = wrap(uv);
  b.uv[0] = w.x();
  b.uv[1] = w.y();
  const bool in = gmsh::model::isInside(2, tag_, b.uv) > 0;
  // Away from the trim curves the whole cell shares the answer: remember it.
  if (state == 0) cells_[c].store(in ? 1 : 2, std::memory_order_relaxed);
  return in;
}

Vec3 GmshSurface::normalAt(const Vec2& uv) const {
  Buffers& b = buffers();
  b.uv[0] = uv.x();
  b.uv[1] = uv.y();
  gmsh::model::getNormal(tag_, b.uv, b.n);
  gmsh::model::getDerivative(2, tag_, b.uv, b.d1);
  Vec3 n = vec(b.n);
  if (n.allFinite() && n.norm() > 0.5 && !isSingular(b.d1)) return normalSign_ * n.normalized();
  // Singular point (pole, apex): the normal of a point slightly inside the
  // parameter box is the limit the patch approaches there.
  const Vec2 centre = 0.5 * (uvMin_ + uvMax_);
  for (double eps : {1e-6, 1e-4, 1e-2}) {
    const Vec2 q = uv + eps * (centre - uv);
    b.uv[0] = q.x();
    b.uv[1] = q.y();
    gmsh::model::getNormal(tag_, b.uv, b.n);
    gmsh::model::getDerivative(2, tag_, b.uv, b.d1);
    n = vec(b.n);
    if (n.allFinite() && n.norm() > 0.5 && !isSingular(b.d1)) return normalSign_ * n.normalized();
  }
  return Vec3::UnitZ();
}

SurfacePoint GmshSurface::evaluate(const Vec2& uv) const {
  Buffers& b = buffers();
  b.uv[0] = uv.x();
  b.uv[1] = uv.y();
  gmsh::model::getValue(2, tag_, b.uv, b.x);
  SurfacePoint s;
  s.x = vec(b.x);
  s.uv = uv;
  s.n = normalAt(uv);
  return s;
}

// Levenberg-Marquardt on |S(u, v) - p|^2 with the exact Hessian when it is
// positive definite: quadratic convergence from a good hint, and safe where the
// parametrization degenerates (Su = 0 at a pole makes the plain Newton system
// singular; the damping keeps the step finite).
bool GmshSurface::newton(const Vec3& p, Vec2& uv) const {
  Buffers& b = buffers();
  const double tol = 1e-12 * std::max(1.0, box_.diagonal());
  uv = wrap(clamp(uv));
  double lambda = 0.0;
  for (int it = 0; it < 40; ++it) {
    b.uv[0] = uv.x();
    b.uv[1] = uv.y();
    gmsh::model::getValue(2, tag_, b.uv, b.x);
    gmsh::model::getDerivative(2, tag_, b.uv, b.d1);
    gmsh::model::getSecondDerivative(2, tag_, b.uv, b.d2);
    const Vec3 r = vec(b.x) - p;
    const Vec3 su = vec(b.d1, 0), sv = vec(b.d1, 1);
    const Vec3 suu = vec(b.d2, 0), svv = vec(b.d2, 1), suv = vec(b.d2, 2);
    const Vec2 g(su.dot(r), sv.dot(r));
    Eigen::Matrix2d jtj;
    jtj << su.dot(su), su.dot(sv), su.dot(sv), sv.dot(sv);
    Eigen::Matrix2d h = jtj;
    h(0, 0) += suu.dot(r);
    h(1, 1) += svv.dot(r);
    h(0, 1) += suv.dot(r);
    h(1, 0) += suv.dot(r);
    if (!(h.determinant() > 1e-14 * jtj.squaredNorm() && h.trace() > 0)) h = jtj;
    const double scale = std::max(jtj.trace(), 1e-300);
    const double r2 = r.squaredNorm();
    bool improved = false;
    for (int attempt = 0; attempt < 12; ++attempt) {
      Eigen::Matrix2d m = h;
      m(0, 0) += lambda * scale;
      m(1, 1) += lambda * scale;
      const Vec2 step = -m.ldlt().solve(g);
      if (!step.allFinite()) {
        lambda = std::max(1e-6, 10 * lambda);
        continue;
      }
      const Vec2 unwrapped = clamp(uv + step);
      const double moved = (su * (unwrapped - uv).x() + sv * (unwrapped - uv).y()).norm();
      // Evaluate inside the bounds: a closed but non-periodic BSpline (a sphere
      // from Rhino) would extrapolate past them.
      const Vec2 next = wrap(unwrapped);
      b.uv[0] = next.x();
      b.uv[1] = next.y();
      gmsh::model::getValue(2, tag_, b.uv, b.x);
      const double nr2 = (vec(b.x) - p).squaredNorm();
      if (nr2 <= r2 * (1 + 1e-12) + tol * tol) {
        uv = next;
        lambda *= 0.1;
        improved = true;
        if (moved < tol) return true;
        break;
      }
      lambda = std::max(1e-6, 10 * lambda);
    }
    if (!improved) return g.norm() <= 1e-9 * std::sqrt(scale) * std::max(r.norm(), tol);
    if (g.norm() <= 1e-14 * std::sqrt(scale) * std::max(1.0, box_.diagonal())) return true;
  }
  return false;
}

Vec2 GmshSurface::nearestNodeUV(const Vec3& p) const {
  std::size_t best = 0;
  double bestD = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < nodeX_.size(); ++i) {
    const double d = (nodeX_[i] - p).squaredNorm();
    if (d < bestD) {
      bestD = d;
      best = i;
    }
  }
  return nodeUV_.empty() ? Vec2(0.5 * (uvMin_ + uvMax_)) : nodeUV_[best];
}

SurfacePoint GmshSurface::closestPoint(const Vec3& p, const Vec2* hint) const {
  counters_->queries.fetch_add(1, std::memory_order_relaxed);
  const Vec2 start = hint ? *hint : nearestNodeUV(p);
  Vec2 uv = start;
  bool ok = newton(p, uv);
  if (!ok) {
    counters_->newtonFailures.fetch_add(1, std::memory_order_relaxed);
    // Global OCC projection: right point but zero uv (Gmsh 4.8.4), hence the
    // inverse mapping; both may fail, the local answer then stands.
    Buffers& b = buffers();
    b.xyz[0] = p.x();
    b.xyz[1] = p.y();
    b.xyz[2] = p.z();
    try {
      gmsh::model::getClosestPoint(2, tag_, b.xyz, b.closest, b.param);
      gmsh::model::getParametrization(2, tag_, b.closest, b.param);
      Vec2 global(b.param[0], b.param[1]);
      // Keep the image of the period next to the hint: continuity of uv.
      global = blendParameters(start, global, 1.0);
      if (newton(p, global) || (evaluate(global).x - p).norm() < (evaluate(uv).x - p).norm())
        uv = global;
    } catch (const std::string&) {
    }
  }
  // Trimmed faces: a projection past a trim curve or into a hole is pulled back
  // along the way from the (inside) start to the last point inside the face.
  // Away from the trim curves the cell cache answers; near them, a way from the
  // start that crosses no sampled trim segment stays on the start's side.
  const Vec2 end = blendParameters(start, uv, 1.0);
  const int c = cellOf(uv);
  const bool nearTrim = c < 0 || cells_[c].load(std::memory_order_relaxed) == 3;
  const bool check = nearTrim ? crossesTrim(start, end) != 0 : true;
  if (check && !inside(uv) && inside(start)) {
    counters_->trimmed.fetch_add(1, std::memory_order_relaxed);
    Vec2 in = start, out = end;
    for (int i = 0; i < 12; ++i) {
      const Vec2 mid = 0.5 * (in + out);
      (inside(mid) ? in : out) = mid;
    }
    uv = wrap(in);
  }
  return evaluate(uv);
}

}  // namespace remesh6d
