#include "cad/GmshSurface.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "cad/GmshSession.hpp"

namespace remesh6d {

namespace {

// Reused by every query of a thread: the Gmsh API takes and fills std::vector,
// and a fresh vector per call would allocate in the innermost loop.
struct Buffers {
  std::vector<double> uv = std::vector<double>(2);
  std::vector<double> x, d1, n, xyz = std::vector<double>(3), closest, param;
};
Buffers& buffers() {
  thread_local Buffers b;
  return b;
}

Vec3 vec(const std::vector<double>& a, std::size_t i = 0) {
  return Vec3(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
}

// Sample i of a curve has the same uv, up to roundoff, in both images of
// reparametrizeOnSurface (`which` 0 and 1): it is not on a seam of the face.
bool samePoint(const std::vector<double>& a, const std::vector<double>& b, std::size_t i,
               const Vec2& span) {
  const double tol = 1e-12 * span.norm();
  return std::abs(a[2 * i] - b[2 * i]) <= tol && std::abs(a[2 * i + 1] - b[2 * i + 1]) <= tol;
}

}  // namespace

// At a pole OCC may return a finite but meaningless normal (on sphere_rhino.igs
// (0, -0.45, 0.89) at the north pole): the parametrization's degeneracy is the
// reliable test.
bool isSingular(const std::vector<double>& d1) {
  const Vec3 su(d1[0], d1[1], d1[2]), sv(d1[3], d1[4], d1[5]);
  const double scale = std::max(su.squaredNorm(), sv.squaredNorm());
  return !(su.cross(sv).norm() > 1e-8 * scale) || !(scale > 0);
}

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

  // The orientation of getNormal against Su x Sv, by a vote over the initial
  // nodes (a few are enough; singular ones abstain).
  {
    Buffers& b = buffers();
    int vote = 0;
    for (std::size_t i = 0; i < nodeUV_.size() && std::abs(vote) < 5;
         i += 1 + nodeUV_.size() / 16) {
      b.uv[0] = nodeUV_[i].x();
      b.uv[1] = nodeUV_[i].y();
      gmsh::model::getDerivative(2, tag_, b.uv, b.d1);
      if (isSingular(b.d1)) continue;
      gmsh::model::getNormal(tag_, b.uv, b.n);
      const Vec3 cross = vec(b.d1, 0).cross(vec(b.d1, 1));
      vote += cross.dot(vec(b.n)) < 0 ? -1 : 1;
    }
    frameSign_ = vote < 0 ? -1 : 1;
  }

  // Cells crossed by a boundary curve, and their neighbours, are "near the trim":
  // each curve is sampled through its uv image on this surface, at least two
  // samples per cell it crosses (a coarse pass measures that), so no crossed
  // cell is missed; the neighbours cover the rest of the cell-wide margin.
  bool mapped = true;
  std::vector<double> tmin, tmax, ts, uv;
  const Vec2 span = uvMax_ - uvMin_;
  // On a plane, OCC has no stored p-curve and reprojects the 3D curve onto the
  // plane for every parameter reparametrizeOnSurface is given (block.stp: 10 s
  // of its 15). The plane's parametrization is affine, so the curve's own
  // points map to uv exactly by its inverse.
  std::string type;
  gmsh::model::getType(2, tag_, type);
  const bool planar = type == "Plane";
  Vec3 origin = Vec3::Zero();
  Eigen::Matrix<double, 3, 2> axes;
  if (planar) {
    std::vector<double> zero{0.0, 0.0}, x0, d0;
    gmsh::model::getValue(2, tag_, zero, x0);
    gmsh::model::getDerivative(2, tag_, zero, d0);
    origin = vec(x0);
    axes.col(0) = vec(d0, 0);
    axes.col(1) = vec(d0, 1);
  }
  std::vector<double> xyz;
  const auto sample = [&](int curve, int count, int which) {
    ts.resize(static_cast<std::size_t>(count) + 1);
    for (int i = 0; i <= count; ++i)
      ts[static_cast<std::size_t>(i)] = tmin[0] + (tmax[0] - tmin[0]) * i / count;
    if (!planar) {
      // It throws where the curve has no image on the face (caught below).
      const std::lock_guard<std::mutex> lock(gmshFailingCallMutex());
      gmsh::model::reparametrizeOnSurface(1, curve, ts, tag_, uv, which);
      return;
    }
    gmsh::model::getValue(1, curve, ts, xyz);
    uv.resize(2 * ts.size());
    const Eigen::LDLT<Eigen::Matrix2d> gram(axes.transpose() * axes);
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const Vec2 w = gram.solve(axes.transpose() * (vec(xyz, i) - origin));
      uv[2 * i] = w.x();
      uv[2 * i + 1] = w.y();
    }
  };
  std::vector<double> firstImage;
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
      // Off a seam both images are the same uv: filed twice, every crossing of
      // the curve would count twice and the parity test would put the points
      // just past it on its other side (crankarm.brep: points in a hole 0.08
      // from its edge were on the face). A curve can also touch a seam at a
      // point only (a circle on a cylinder, at its ends): its second image
      // differs there, so the test is per segment.
      const bool sameCount = which == 1 && firstImage.size() == uv.size();
      for (std::size_t i = 1; 2 * i + 1 < uv.size(); ++i) {
        if (sameCount && samePoint(firstImage, uv, i - 1, span) &&
            samePoint(firstImage, uv, i, span))
          continue;
        addSegment(Vec2(uv[2 * i - 2], uv[2 * i - 1]), Vec2(uv[2 * i], uv[2 * i + 1]));
      }
      if (which == 0) firstImage = uv;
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
  ++segmentCount_;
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
        // The id tells the images of one sampled segment apart (they are
        // different segments in the unwrapped plane) and merges its copies.
        const long imageKey =
            static_cast<long>(std::lround(image.x() / std::max(span.x(), 1e-300))) * 7 +
            static_cast<long>(std::lround(image.y() / std::max(span.y(), 1e-300)));
        const long id = segmentCount_ * 64 + imageKey + 24;
        // The neighbours only need the mark (a margin for the cell cache); the
        // segment itself goes into the cells its box touches, which is where a
        // crossing of it can be seen (block.stp: 26 million copies otherwise).
        const Vec2 sa = a + image, sb = b + image;
        const Vec2 cellSize = span / static_cast<double>(kGrid);
        const Vec2 lo = uvMin_ + Vec2(i2 * cellSize.x(), j2 * cellSize.y());
        const Vec2 margin = 1e-9 * cellSize;
        if (std::max(sa.x(), sb.x()) < lo.x() - margin.x() ||
            std::min(sa.x(), sb.x()) > lo.x() + cellSize.x() + margin.x() ||
            std::max(sa.y(), sb.y()) < lo.y() - margin.y() ||
            std::min(sa.y(), sb.y()) > lo.y() + cellSize.y() + margin.y())
          continue;
        // Both ends' neighbourhoods mostly overlap: one copy per cell is enough
        // (a copy from the first end is then the cell's last entry).
        auto& list = segments_[j2 * kGrid + i2];
        if (!list.empty() && list.back().id == id) continue;
        list.push_back(Segment{a + image, b + image, id});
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
    std::fprintf(
        stderr,
        "surface %d: %ld queries, %ld iterations, %ld Newton failures, %ld isInside calls, "
        "%ld parity tests, %ld trimmed, %ld across a pole, %ld exact crossings\n",
        tag_, counters_->queries.load(), counters_->iterations.load(),
        counters_->newtonFailures.load(), counters_->insideCalls.load(),
        counters_->parityTests.load(), counters_->trimmed.load(), counters_->acrossPole.load(),
        counters_->exactCrossings.load());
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

int GmshSurface::parityInside(const Vec2& uvIn) const {
  const Vec2 uv = wrap(uvIn);
  const int c = cellOf(uv);
  if (c < 0) return -1;
  const Vec2 span = uvMax_ - uvMin_;
  const int ci = c % kGrid, cj = c / kGrid;
  const bool periodic[2] = {periodicU_, periodicV_};
  // The nearest classified cell along the row (axis 0) or the column (axis 1).
  int bestAxis = -1, bestStep = 0;
  signed char bestState = 0;
  for (int axis = 0; axis < 2; ++axis)
    for (int dir : {-1, 1}) {
      for (int k = 1; k < kGrid; ++k) {
        if (bestAxis >= 0 && k >= std::abs(bestStep)) break;
        int i = axis == 0 ? ci + dir * k : ci, j = axis == 1 ? cj + dir * k : cj;
        if (periodic[0]) i = (i + kGrid) % kGrid;
        if (periodic[1]) j = (j + kGrid) % kGrid;
        if (i < 0 || i >= kGrid || j < 0 || j >= kGrid) break;
        const signed char state = cells_[j * kGrid + i].load(std::memory_order_relaxed);
        if (state == 1 || state == 2) {
          bestAxis = axis;
          bestStep = dir * k;
          bestState = state;
          break;
        }
      }
    }
  if (bestAxis < 0) return -1;
  counters_->parityTests.fetch_add(1, std::memory_order_relaxed);
  // The straight way from uv to the centre line of that cell, in uv's own
  // period image; the half-open rule counts a segment end on the way once.
  const int a = bestAxis, o = 1 - bestAxis;
  const double cellSize = span[a] / kGrid;
  const int home = a == 0 ? ci : cj;
  const double from = uv[a];
  const double to = uvMin_[a] + (home + bestStep + 0.5) * cellSize;
  const double lo = std::min(from, to), hi = std::max(from, to);
  const double line = uv[o];
  thread_local std::vector<long> crossed;
  crossed.clear();
  const int step = bestStep > 0 ? 1 : -1;
  for (int k = 0; k != bestStep + step; k += step) {
    const int unwrapped = home + k;
    int w = unwrapped;
    Vec2 image = Vec2::Zero();
    if (periodic[a]) {
      w = ((unwrapped % kGrid) + kGrid) % kGrid;
      image[a] = (unwrapped - w) / kGrid * span[a];
    }
    const int cell = a == 0 ? cj * kGrid + w : w * kGrid + ci;
    const auto it = segments_.find(cell);
    if (it == segments_.end()) continue;
    for (const Segment& sgm : it->second) {
      const Vec2 p = sgm.a + image, q = sgm.b + image;
      if ((p[o] > line) == (q[o] > line)) continue;
      const double at = p[a] + (line - p[o]) * (q[a] - p[a]) / (q[o] - p[o]);
      if (at < lo || at > hi) continue;
      crossed.push_back(sgm.id * 8 + (unwrapped - w) / kGrid + 4);
    }
  }
  std::sort(crossed.begin(), crossed.end());
  const auto count = std::unique(crossed.begin(), crossed.end()) - crossed.begin();
  const bool targetInside = bestState == 1;
  return (count % 2 == 0) == targetInside ? 1 : 0;
}

bool GmshSurface::onTrim(const Vec2& uvIn) const {
  const Vec2 uv = wrap(uvIn);
  const int c = cellOf(uv);
  if (c < 0) return false;
  const auto it = segments_.find(c);
  if (it == segments_.end()) return false;
  // Roundoff of the parameters, not the sampling error of a curved trim: only
  // points the curve's own polyline passes through (straight trims) count.
  const double tol = 1e-9 * (uvMax_ - uvMin_).norm();
  for (const Segment& s : it->second) {
    const Vec2 ab = s.b - s.a;
    const double len2 = ab.squaredNorm();
    const double w = len2 > 0 ? std::clamp((uv - s.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    if ((s.a + w * ab - uv).norm() <= tol) return true;
  }
  return false;
}

bool GmshSurface::inside(const Vec2& uv) const {
  const int c = cellOf(uv);
  if (c < 0) return false;
  const signed char state = cells_[c].load(std::memory_order_relaxed);
  if (state == 1) return true;
  if (state == 2) return false;
  if (state == 3)
    if (const int parity = parityInside(uv); parity >= 0) return parity == 1;
  // No sampled trim to count with (an unmapped curve, a thin strip of cells):
  // Gmsh decides, within a budget, since one isInside can take milliseconds.
  if (insideLeft_.fetch_sub(1, std::memory_order_relaxed) <= 0) return true;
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

bool GmshSurface::insideByGmsh(const Vec2& uv) const {
  if (exactCrossingsLeft_.load(std::memory_order_relaxed) <= 0 ||
      exactCrossingsLeft_.fetch_sub(1, std::memory_order_relaxed) <= 0)
    return false;
  counters_->exactCrossings.fetch_add(1, std::memory_order_relaxed);
  Buffers& b = buffers();
  const Vec2 w = wrap(uv);
  b.uv[0] = w.x();
  b.uv[1] = w.y();
  return gmsh::model::isInside(2, tag_, b.uv) > 0;
}

void GmshSurface::value(const Vec2& uv, Local& e) const {
  Buffers& b = buffers();
  b.uv[0] = uv.x();
  b.uv[1] = uv.y();
  gmsh::model::getValue(2, tag_, b.uv, b.x);
  e.uv = uv;
  e.x = vec(b.x);
}

void GmshSurface::derivatives(Local& e) const {
  Buffers& b = buffers();
  b.uv[0] = e.uv.x();
  b.uv[1] = e.uv.y();
  gmsh::model::getDerivative(2, tag_, b.uv, b.d1);
  e.su = vec(b.d1, 0);
  e.sv = vec(b.d1, 1);
}

SurfacePoint GmshSurface::pointFrom(const Local& e) const {
  SurfacePoint s;
  s.x = e.x;
  s.uv = e.uv;
  const Vec3 cross = e.su.cross(e.sv);
  const double scale = std::max(e.su.squaredNorm(), e.sv.squaredNorm());
  // Same rule as isSingular: at a pole the cross product means nothing.
  if (cross.allFinite() && scale > 0 && cross.norm() > 1e-8 * scale)
    s.n = (normalSign_ * frameSign_) * cross.normalized();
  else
    s.n = normalAt(e.uv);
  return s;
}

Vec3 GmshSurface::normalAt(const Vec2& uv) const {
  Buffers& b = buffers();
  const auto regularNormal = [&](const Vec2& q, Vec3& n) {
    b.uv[0] = q.x();
    b.uv[1] = q.y();
    gmsh::model::getNormal(tag_, b.uv, b.n);
    gmsh::model::getDerivative(2, tag_, b.uv, b.d1);
    n = vec(b.n);
    if (!(n.allFinite() && n.norm() > 0.5 && !isSingular(b.d1))) return false;
    n = normalSign_ * n.normalized();
    return true;
  };
  Vec3 n;
  if (regularNormal(uv, n)) return n;
  // Singular parametrization: one direction of (u, v) collapses to a point.
  // A sphere's pole has a normal, the same limit all along the collapsed line;
  // a cone's apex has none: the normals along it spread by the cone's angle.
  // Points just off that line tell them apart; an apex gets the zero normal
  // (Metric6D: a conical point).
  const int along = vec(b.d1, 0).squaredNorm() < vec(b.d1, 1).squaredNorm() ? 0 : 1;
  const int across = 1 - along;
  const Vec2 span = uvMax_ - uvMin_;
  const double inward = uv[across] < 0.5 * (uvMin_[across] + uvMax_[across]) ? 1.0 : -1.0;
  for (double eps : {1e-6, 1e-4, 1e-2}) {
    Vec3 first = Vec3::Zero();
    bool have = false, spread = false;
    for (int k = 0; k < 8; ++k) {
      Vec2 q = uv;
      q[along] = uvMin_[along] + (k + 0.5) / 8.0 * span[along];
      q[across] += inward * eps * span[across];
      if (!regularNormal(q, n)) continue;
      if (!have) first = n;
      have = true;
      if ((n - first).norm() > 1e-2) spread = true;
    }
    if (have) return spread ? Vec3::Zero() : first;
  }
  return Vec3::UnitZ();
}

double GmshSurface::derivativeSine(const Vec2& uv) const {
  Local e;
  e.uv = uv;
  derivatives(e);
  // A derivative vanishing up to roundoff has a direction made of roundoff.
  const double su = e.su.norm(), sv = e.sv.norm();
  if (!(std::min(su, sv) > 1e-8 * std::max(su, sv))) return 0.0;
  return e.su.cross(e.sv).norm() / (su * sv);
}

SurfacePoint GmshSurface::evaluate(const Vec2& uv) const {
  Local e;
  value(uv, e);
  derivatives(e);
  return pointFrom(e);
}

// Minimizes |S(u, v) - p|^2 with first derivatives only (one getValue and one
// getDerivative per iteration; the second derivatives of an OCC B-spline cost
// several times more, uncached). The Hessian is J^T J + B, where B, the
// curvature term sum r_i S_i'', is learnt from the change of J along the steps
// (a PSB secant update: near the surface B is small and Gauss-Newton alone is
// fast; far from it the secant keeps convergence superlinear). Levenberg-
// Marquardt damping keeps the step finite where the parametrization degenerates
// (Su = 0 at a pole), and a step is taken only if it does not increase the
// distance. Converged when the 3D step is below 1e-12 of the patch size.
bool GmshSurface::newton(const Vec3& p, Vec2& uv, Local& e) const {
  uv = wrap(clamp(uv));
  value(uv, e);
  derivatives(e);
  // Roundoff of a point evaluation grows with the coordinates: a model far from
  // the origin cannot resolve 1e-12 of its own size.
  const double tol = 1e-12 * std::max(1.0, box_.diagonal()) + 1e-15 * e.x.lpNorm<Eigen::Infinity>();
  Eigen::Matrix2d curvature = Eigen::Matrix2d::Zero();
  double lambda = 0.0;
  long iterations = 0;
  const auto finish = [&](bool ok) {
    counters_->iterations.fetch_add(iterations, std::memory_order_relaxed);
    return ok;
  };
  Local trial;
  for (int it = 0; it < 40; ++it) {
    ++iterations;
    const Vec3 r = e.x - p;
    const double rn = r.norm();
    Vec2 g(e.su.dot(r), e.sv.dot(r));
    Eigen::Matrix2d jtj;
    jtj << e.su.dot(e.su), e.su.dot(e.sv), e.su.dot(e.sv), e.sv.dot(e.sv);
    const double scale = std::max(jtj.trace(), 1e-300);
    Eigen::Matrix2d h = jtj + curvature;
    if (!(h.determinant() > 1e-14 * jtj.squaredNorm() && h.trace() > 0)) h = jtj;
    // A bound of a non-periodic direction that the descent pushes against is
    // active: that parameter stays, the other one is solved alone. Without it
    // a minimum on the bound (crankarm's cone, trimmed at v = vmax) never
    // passes the gradient test and every such query took the global fallback.
    for (int k = 0; k < 2; ++k) {
      const bool periodic = k == 0 ? periodicU_ : periodicV_;
      if (periodic) continue;
      if ((uv[k] <= uvMin_[k] && g[k] > 0) || (uv[k] >= uvMax_[k] && g[k] < 0)) {
        g[k] = 0.0;
        h.row(k).setZero();
        h.col(k).setZero();
        h(k, k) = scale;
      }
    }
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
      const Vec2 d = unwrapped - uv;
      const double moved = (e.su * d.x() + e.sv * d.y()).norm();
      // The next step would not move the point: e is the answer, with no
      // further evaluation. (Damped, such a step means stalled, not converged.)
      if (moved < tol && (lambda < 1e-3 || attempt == 0)) return finish(true);
      // Evaluate inside the bounds: a closed but non-periodic BSpline (a sphere
      // from Rhino) would extrapolate past them.
      value(wrap(unwrapped), trial);
      const double nrn = (trial.x - p).norm();
      // Not farther, up to the roundoff of the evaluation: near the answer the
      // distance stops decreasing and a strict test would reject every step.
      if (nrn <= rn + tol) {
        derivatives(trial);
        // Secant pair of the curvature term: the change of J^T r along the
        // step, with r at the new point (structured quasi-Newton, Dennis-Gay-
        // Welsch); PSB keeps the 2x2 estimate symmetric.
        const Vec3 nr = trial.x - p;
        const Vec2 y((trial.su - e.su).dot(nr), (trial.sv - e.sv).dot(nr));
        const double ss = d.squaredNorm();
        if (ss > 0 && y.allFinite()) {
          const Vec2 res = y - curvature * d;
          curvature += (res * d.transpose() + d * res.transpose()) / ss -
                       (res.dot(d) / (ss * ss)) * (d * d.transpose());
        }
        uv = trial.uv;
        e = trial;
        lambda *= 0.1;
        if (lambda < 1e-12) lambda = 0.0;
        improved = true;
        break;
      }
      lambda = std::max(1e-6, 10 * lambda);
    }
    // No step helps: a minimum up to roundoff if the gradient says so.
    if (!improved) return finish(g.norm() <= std::sqrt(scale) * (1e-9 * rn + tol));
  }
  return finish(false);
}

bool GmshSurface::acrossSingularity(const Vec3& p, Vec2& uv, Local& e) const {
  const double scale = std::max(e.su.squaredNorm(), e.sv.squaredNorm());
  if (e.su.cross(e.sv).norm() > 1e-8 * scale && scale > 0) return false;
  const double rn = (e.x - p).norm();
  const double tol = 1e-12 * std::max(1.0, box_.diagonal()) + 1e-15 * e.x.lpNorm<Eigen::Infinity>();
  if (!(rn > tol)) return false;
  // At a pole, Su = 0 along the collapsed line: the gradient in u vanishes
  // there and the bound holds v, so Newton stops on the pole for any point whose
  // closest point lies across it (u + pi on a sphere; sphere_rhino's judged
  // error was 9x too large next to its poles). The way out is a start on the
  // right side: points at about p's distance from the pole, all around it.
  const int along = e.su.squaredNorm() < e.sv.squaredNorm() ? 0 : 1;
  const int across = 1 - along;
  const Vec2 span = uvMax_ - uvMin_;
  const double inward = uv[across] < 0.5 * (uvMin_[across] + uvMax_[across]) ? 1.0 : -1.0;
  const double speed = (across == 0 ? e.su : e.sv).norm();
  const double offset = std::min(0.25 * span[across], speed > 0 ? rn / speed : 1e-3 * span[across]);
  constexpr int kAround = 8;
  Local best, trial;
  double bestD = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kAround; ++k) {
    Vec2 q = uv;
    q[along] = uvMin_[along] + (k + 0.5) / kAround * span[along];
    q[across] += inward * offset;
    value(clamp(q), trial);
    const double d = (trial.x - p).norm();
    if (d < bestD) {
      bestD = d;
      best = trial;
    }
  }
  Vec2 restart = best.uv;
  Local r;
  newton(p, restart, r);
  if (!((r.x - p).norm() < rn)) return false;
  uv = restart;
  e = r;
  return true;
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
  Local e;
  bool ok = newton(p, uv, e);
  if (!ok) {
    counters_->newtonFailures.fetch_add(1, std::memory_order_relaxed);
    // Global OCC projection: right point but zero uv (Gmsh 4.8.4), hence the
    // inverse mapping; both may fail, the local answer then stands.
    Buffers& b = buffers();
    b.xyz[0] = p.x();
    b.xyz[1] = p.y();
    b.xyz[2] = p.z();
    try {
      {
        const std::lock_guard<std::mutex> lock(gmshFailingCallMutex());
        gmsh::model::getClosestPoint(2, tag_, b.xyz, b.closest, b.param);
      }
      // Its uv by our own Newton onto that (on-surface) point from the nearest
      // initial node: Gmsh's getParametrization recurses for minutes on some
      // faces (crankarm) and throws on others.
      const Vec3 closest = vec(b.closest);
      Vec2 global = nearestNodeUV(closest);
      Local g;
      newton(closest, global, g);
      if ((g.x - closest).norm() < 1e-6 * std::max(1.0, box_.diagonal())) {
        // Keep the image of the period next to the hint: continuity of uv.
        global = blendParameters(start, global, 1.0);
        if (newton(p, global, g) || (g.x - p).norm() < (e.x - p).norm()) {
          if ((g.x - p).norm() <= (e.x - p).norm()) {
            uv = global;
            e = g;
          }
        }
      }
    } catch (const std::string&) {
    }
  }
  if (acrossSingularity(p, uv, e)) counters_->acrossPole.fetch_add(1, std::memory_order_relaxed);
  // Trimmed faces: a projection past a trim curve or into a hole is pulled back
  // along the way from the (inside) start to the last point inside the face.
  // Away from the trim curves the cell cache answers; near them, a way from the
  // start that crosses no sampled trim segment stays on the start's side.
  const Vec2 end = blendParameters(start, uv, 1.0);
  const int c = cellOf(uv);
  const bool nearTrim = c < 0 || cells_[c].load(std::memory_order_relaxed) == 3;
  const bool check = nearTrim ? crossesTrim(start, end) != 0 : true;
  if (check && !inside(uv) && inside(start)) {
    Vec2 in = start, out = end;
    for (int i = 0; i < 12; ++i) {
      const Vec2 mid = 0.5 * (in + out);
      (inside(mid) ? in : out) = mid;
    }
    SurfacePoint pulled = evaluate(wrap(in));
    // A pull-back that moves the point farther than the projection is from p
    // is where the sampled test's coarseness shows (decideTrimCrossingsExactly).
    const bool doubtful = nearTrim && (pulled.x - e.x).norm() > (e.x - p).norm();
    if (!(doubtful && insideByGmsh(uv))) {
      counters_->trimmed.fetch_add(1, std::memory_order_relaxed);
      uv = wrap(in);
      pulled.trimmed = true;
      return pulled;
    }
  }
  SurfacePoint q = pointFrom(e);
  // On a trim curve up to roundoff: the midpoint of two vertices of a straight
  // trim (a plane's line edge) is on it too, and a vertex there makes a sliver
  // of zero height with the curve, whose splits make more (m6_screw: 351 nodes
  // within 1e-3 of one edge of a 1.6-wide plane).
  if (nearTrim && onTrim(uv)) {
    q.trimmed = true;
    return q;
  }
  // Held on a bound of a non-periodic direction: the unconstrained closest
  // point is past the face's edge there (crankarm's cone, cut at v = 0:
  // hundreds of vertices piled on one point of that circle).
  const Vec2 margin = 1e-9 * (uvMax_ - uvMin_);
  const bool heldU =
      !periodicU_ && (uv.x() <= uvMin_.x() + margin.x() || uv.x() >= uvMax_.x() - margin.x());
  const bool heldV =
      !periodicV_ && (uv.y() <= uvMin_.y() + margin.y() || uv.y() >= uvMax_.y() - margin.y());
  q.trimmed = heldU || heldV;
  return q;
}

}  // namespace remesh6d
