#include "geometry/analytic/GraphSurface.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "geometry/analytic/BoxNewton.hpp"

namespace remesh6d {
namespace {

// The tanh fronts are ~0.05 wide: a 0.02 grid puts a few samples across each, so
// every basin of the distance function contains a sample.
constexpr int kGrid = 101;
constexpr int kCurveSamples = 1001;
// Curvature is sampled more finely (0.0067) to catch its peak at the fronts' knees.
constexpr int kCurvatureGrid = 301;
constexpr int kCurvatureCurveSamples = 3001;
// The grid cells are grouped in kBlocks x kBlocks blocks for the pruning.
constexpr int kBlocks = 10;
constexpr int kBlockCells = (kGrid - 1) / kBlocks;
static_assert(kBlocks * kBlockCells == kGrid - 1, "blocks tile the grid");
static_assert((kCurvatureGrid - 1) % kBlocks == 0, "curvature samples align on blocks");
// Candidates of the global search polished by Newton.
constexpr int kCandidates = 6;
// Newton steps longer than this could leave the basin of the start.
constexpr double kMaxStep = 0.1;
// A critical point of the distance closer to p than the reach of the patch is the
// closest point (Federer's theorem on sets of positive reach). The reach is at most
// 1 / (max curvature); this factor leaves room for the sampling of the maximum
// and for the bottlenecks that curvature does not see.
constexpr double kReachFraction = 0.25;

inline double gridCoord(int i, int n) {
  return -1.0 + 2.0 * i / (n - 1);
}

// Indices of the (at most k) smallest values among the discrete local minima of a
// row-major n x n grid.
std::vector<int> gridMinima(const std::vector<double>& v, int n, int k) {
  std::vector<std::pair<double, int>> minima;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = v[j * n + i];
      bool isMin = true;
      for (int dj = -1; dj <= 1 && isMin; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj;
          if ((di || dj) && ii >= 0 && ii < n && jj >= 0 && jj < n && v[jj * n + ii] < x) {
            isMin = false;
            break;
          }
        }
      if (isMin) minima.emplace_back(x, j * n + i);
    }
  const int m = std::min<int>(k, minima.size());
  std::partial_sort(minima.begin(), minima.begin() + m, minima.end());
  std::vector<int> out;
  for (int c = 0; c < m; ++c) out.push_back(minima[c].second);
  return out;
}

// The same over a 1D sample.
std::vector<int> sampleMinima(const std::vector<double>& v, int k) {
  const int n = v.size();
  std::vector<std::pair<double, int>> minima;
  for (int i = 0; i < n; ++i)
    if ((i == 0 || v[i - 1] >= v[i]) && (i == n - 1 || v[i + 1] >= v[i]))
      minima.emplace_back(v[i], i);
  const int m = std::min<int>(k, minima.size());
  std::partial_sort(minima.begin(), minima.begin() + m, minima.end());
  std::vector<int> out;
  for (int c = 0; c < m; ++c) out.push_back(minima[c].second);
  return out;
}

// Largest absolute principal curvature of the graph at (x, y).
double graphCurvature(const HeightJet& h) {
  const double w2 = 1.0 + h.fx * h.fx + h.fy * h.fy;
  // Shape operator (I + g g^T)^{-1} Hess / sqrt(w2); (I + g g^T)^{-1} = I - g g^T / w2.
  Eigen::Matrix2d ginv;
  ginv << 1.0 - h.fx * h.fx / w2, -h.fx * h.fy / w2, -h.fx * h.fy / w2, 1.0 - h.fy * h.fy / w2;
  Eigen::Matrix2d hess;
  hess << h.fxx, h.fxy, h.fxy, h.fyy;
  const Eigen::Matrix2d s = ginv * hess / std::sqrt(w2);
  const double mean = 0.5 * s.trace();
  const double disc = mean * mean - s.determinant();
  return std::abs(mean) + std::sqrt(std::max(0.0, disc));
}

// Border curve point and derivatives at parameter t.
struct BorderJet {
  Vec3 c, dc, ddc;
};

BorderJet borderJet(const HeightFunction& f, const Vec2& mid, const Vec2& dir, double t) {
  const Vec2 xy = mid + t * dir;
  const HeightJet h = f.jet(xy[0], xy[1]);
  const double fd = h.fx * dir[0] + h.fy * dir[1];
  const double fdd =
      h.fxx * dir[0] * dir[0] + 2.0 * h.fxy * dir[0] * dir[1] + h.fyy * dir[1] * dir[1];
  return {Vec3(xy[0], xy[1], h.f), Vec3(dir[0], dir[1], fd), Vec3(0.0, 0.0, fdd)};
}

double maxBorderCurvature(const HeightFunction& f, const Vec2& mid, const Vec2& dir) {
  double kmax = 0.0;
  for (int i = 0; i < kCurvatureCurveSamples; ++i) {
    const BorderJet b = borderJet(f, mid, dir, gridCoord(i, kCurvatureCurveSamples));
    // The curve lies in a vertical plane, parametrised by arc length in xy.
    const double s2 = b.dc.squaredNorm();
    kmax = std::max(kmax, std::abs(b.ddc.z()) / (s2 * std::sqrt(s2)));
  }
  return kmax;
}

const Vec2 kBorderMid[4] = {Vec2(0, -1), Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0)};
const Vec2 kBorderDir[4] = {Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0), Vec2(0, -1)};

}  // namespace

GraphSurface::GraphSurface(std::shared_ptr<const HeightFunction> f) : f_(std::move(f)) {
  gridHeights_.resize(kGrid * kGrid);
  for (int j = 0; j < kGrid; ++j)
    for (int i = 0; i < kGrid; ++i)
      gridHeights_[j * kGrid + i] = f_->value(gridCoord(i, kGrid), gridCoord(j, kGrid));

  double kmax = 1e-300, hessMax = 0.0;
  blockZmin_.assign(kBlocks * kBlocks, 1e300);
  blockZmax_.assign(kBlocks * kBlocks, -1e300);
  constexpr int kFinePerBlock = (kCurvatureGrid - 1) / kBlocks;
  for (int j = 0; j < kCurvatureGrid; ++j)
    for (int i = 0; i < kCurvatureGrid; ++i) {
      const HeightJet h = f_->jet(gridCoord(i, kCurvatureGrid), gridCoord(j, kCurvatureGrid));
      kmax = std::max(kmax, graphCurvature(h));
      hessMax = std::max({hessMax, std::abs(h.fxx), std::abs(h.fxy), std::abs(h.fyy)});
      // A sample on a block edge belongs to both blocks.
      for (int bj = std::max(0, (j - 1) / kFinePerBlock);
           bj <= std::min(kBlocks - 1, j / kFinePerBlock); ++bj)
        for (int bi = std::max(0, (i - 1) / kFinePerBlock);
             bi <= std::min(kBlocks - 1, i / kFinePerBlock); ++bi) {
          double& lo = blockZmin_[bj * kBlocks + bi];
          double& hi = blockZmax_[bj * kBlocks + bi];
          lo = std::min(lo, h.f);
          hi = std::max(hi, h.f);
        }
    }
  // Between samples the height leaves their range by at most the interpolation
  // error, ~ |Hess| h^2 / 4 for spacing h; doubled since the Hessian itself is sampled.
  const double fineStep = 2.0 / (kCurvatureGrid - 1);
  const double margin = hessMax * fineStep * fineStep + 1e-12;
  for (int b = 0; b < kBlocks * kBlocks; ++b) {
    blockZmin_[b] -= margin;
    blockZmax_[b] += margin;
  }
  for (int k = 0; k < 4; ++k)
    kmax = std::max(kmax, maxBorderCurvature(*f_, kBorderMid[k], kBorderDir[k]));
  acceptRadius_ = kReachFraction / kmax;

  // Height range: the grid extremes polished by Newton on +-f (the extremes may be
  // interior, on a border or at a corner; the box solver handles all three).
  const Vec2 lo(-1, -1), hi(1, 1);
  double zmin = 1e300, zmax = -1e300;
  for (const double sign : {1.0, -1.0}) {
    std::vector<double> v(gridHeights_.size());
    for (size_t c = 0; c < v.size(); ++c) v[c] = sign * gridHeights_[c];
    for (const int c : gridMinima(v, kGrid, 4)) {
      const auto objective = [&](const Vec2& w) {
        const HeightJet h = f_->jet(w[0], w[1]);
        detail::Jet2 j;
        j.value = sign * h.f;
        j.grad = sign * Vec2(h.fx, h.fy);
        j.hess << sign * h.fxx, sign * h.fxy, sign * h.fxy, sign * h.fyy;
        return j;
      };
      const Vec2 start(gridCoord(c % kGrid, kGrid), gridCoord(c / kGrid, kGrid));
      const Vec2 w = detail::minimizeInBox(objective, start, lo, hi, kMaxStep, nullptr);
      const double z = std::min(sign * f_->value(w[0], w[1]), v[c]) * sign;
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
    }
  }
  box_.min = Vec3(-1, -1, zmin);
  box_.max = Vec3(1, 1, zmax);
}

namespace {
SurfacePoint pointFromJet(const Vec2& uv, const HeightJet& h) {
  SurfacePoint s;
  s.x = Vec3(uv[0], uv[1], h.f);
  s.n = Vec3(-h.fx, -h.fy, 1.0).normalized();
  s.uv = uv;
  return s;
}
}  // namespace

SurfacePoint GraphSurface::evaluate(const Vec2& uv) const {
  return pointFromJet(uv, f_->jet(uv[0], uv[1]));
}

namespace {
// The objective's jet with the height jet it came from: the final point and its
// normal are read from it instead of evaluating f once more.
struct DistanceJet : detail::Jet2 {
  HeightJet h;
};
}  // namespace

SurfacePoint GraphSurface::localSolve(const Vec3& p, const Vec2& start, double* dist2) const {
  // E(x, y) = |(x, y, f) - p|^2 / 2 with its exact gradient and Hessian.
  const auto objective = [&](const Vec2& w) {
    const HeightJet h = f_->jet(w[0], w[1]);
    const double rx = w[0] - p.x(), ry = w[1] - p.y(), rz = h.f - p.z();
    DistanceJet j;
    j.h = h;
    j.value = 0.5 * (rx * rx + ry * ry + rz * rz);
    j.grad = Vec2(rx + rz * h.fx, ry + rz * h.fy);
    j.hess << 1.0 + h.fx * h.fx + rz * h.fxx, h.fx * h.fy + rz * h.fxy, h.fx * h.fy + rz * h.fxy,
        1.0 + h.fy * h.fy + rz * h.fyy;
    return j;
  };
  DistanceJet last;
  const Vec2 w = detail::minimizeInBox(objective, start, Vec2(-1, -1), Vec2(1, 1), kMaxStep, &last);
  const SurfacePoint s = pointFromJet(w, last.h);
  *dist2 = (s.x - p).squaredNorm();
  return s;
}

void GraphSurface::globalSolve(const Vec3& p, SurfacePoint* best, double* bestD2) const {
  // Best local minima of the sampled squared distance, over the blocks whose box
  // comes closer to p than the best point so far (all of them for far points).
  std::pair<double, int> cand[kCandidates];
  int ncand = 0;
  constexpr double kBlockSize = 2.0 / kBlocks;
  constexpr int kSpan = kBlockCells + 3;  // the block's samples and a ring around them
  double d2[kSpan * kSpan];
  for (int bj = 0; bj < kBlocks; ++bj)
    for (int bi = 0; bi < kBlocks; ++bi) {
      const double x0 = -1.0 + bi * kBlockSize, y0 = -1.0 + bj * kBlockSize;
      const double ex = std::max({x0 - p.x(), 0.0, p.x() - x0 - kBlockSize});
      const double ey = std::max({y0 - p.y(), 0.0, p.y() - y0 - kBlockSize});
      const double ez = std::max(
          {blockZmin_[bj * kBlocks + bi] - p.z(), 0.0, p.z() - blockZmax_[bj * kBlocks + bi]});
      if (ex * ex + ey * ey + ez * ez >= *bestD2) continue;
      const int i0 = bi * kBlockCells, j0 = bj * kBlockCells;
      for (int j = -1; j <= kBlockCells + 1; ++j)
        for (int i = -1; i <= kBlockCells + 1; ++i) {
          const int gi = i0 + i, gj = j0 + j;
          double& v = d2[(j + 1) * kSpan + (i + 1)];
          if (gi < 0 || gj < 0 || gi >= kGrid || gj >= kGrid) {
            v = 1e300;
            continue;
          }
          const double dx = gridCoord(gi, kGrid) - p.x(), dy = gridCoord(gj, kGrid) - p.y();
          const double dz = gridHeights_[gj * kGrid + gi] - p.z();
          v = dx * dx + dy * dy + dz * dz;
        }
      // Samples on the block's low edges belong to the previous block, except at
      // the square's low border, so that each sample is considered once.
      for (int j = (bj == 0 ? 0 : 1); j <= kBlockCells; ++j)
        for (int i = (bi == 0 ? 0 : 1); i <= kBlockCells; ++i) {
          const double v = d2[(j + 1) * kSpan + (i + 1)];
          bool isMin = true;
          for (int dj = -1; dj <= 1 && isMin; ++dj)
            for (int di = -1; di <= 1; ++di)
              if (d2[(j + 1 + dj) * kSpan + (i + 1 + di)] < v) {
                isMin = false;
                break;
              }
          if (!isMin || (ncand == kCandidates && v >= cand[ncand - 1].first)) continue;
          int k = ncand < kCandidates ? ncand++ : kCandidates - 1;
          for (; k > 0 && cand[k - 1].first > v; --k) cand[k] = cand[k - 1];
          cand[k] = {v, (j0 + j) * kGrid + (i0 + i)};
        }
    }
  for (int c = 0; c < ncand; ++c) {
    const int idx = cand[c].second;
    double d;
    SurfacePoint s =
        localSolve(p, Vec2(gridCoord(idx % kGrid, kGrid), gridCoord(idx / kGrid, kGrid)), &d);
    if (s.uv.cwiseAbs().maxCoeff() >= 1.0) {
      // An optimum on the border can hide an interior one less than a grid step
      // away, in the same sampled basin: restart from one step inside.
      double dIn;
      Vec2 inward = s.uv;
      for (int i = 0; i < 2; ++i)
        if (std::abs(inward[i]) >= 1.0) inward[i] -= std::copysign(2.0 / (kGrid - 1), inward[i]);
      const SurfacePoint in = localSolve(p, inward, &dIn);
      if (dIn < d) {
        d = dIn;
        s = in;
      }
    }
    if (d < *bestD2) {
      *bestD2 = d;
      *best = s;
    }
    // The candidates come best first; one within the reach settles it.
    if (*bestD2 <= acceptRadius_ * acceptRadius_) break;
  }
}

SurfacePoint GraphSurface::closestPoint(const Vec3& p, const Vec2* hint) const {
  // Without a hint, the point below or above p is a cheap start whose distance
  // already bounds the search.
  const Vec2 below(p.x(), p.y());
  double d2;
  SurfacePoint best = localSolve(p, hint ? *hint : below, &d2);
  if (d2 <= acceptRadius_ * acceptRadius_) return best;
  if (hint) {
    // A far-off local optimum from the hint would leave the search nearly unpruned.
    double d2Below;
    const SurfacePoint s = localSolve(p, below, &d2Below);
    if (d2Below < d2) {
      d2 = d2Below;
      best = s;
    }
  }
  globalSolve(p, &best, &d2);
  return best;
}

GraphBorderCurve::GraphBorderCurve(std::shared_ptr<const HeightFunction> f, const Vec2& mid,
                                   const Vec2& dir)
    : f_(std::move(f)), mid_(mid), dir_(dir) {
  samples_.resize(kCurveSamples);
  for (int i = 0; i < kCurveSamples; ++i) {
    const Vec2 xy = mid_ + gridCoord(i, kCurveSamples) * dir_;
    samples_[i] = f_->value(xy[0], xy[1]);
  }
  acceptRadius_ = kReachFraction / std::max(1e-300, maxBorderCurvature(*f_, mid_, dir_));
}

CurvePoint GraphBorderCurve::evaluate(double t) const {
  const BorderJet b = borderJet(*f_, mid_, dir_, t);
  CurvePoint c;
  c.x = b.c;
  c.tangent = b.dc.normalized();
  c.t = t;
  return c;
}

CurvePoint GraphBorderCurve::localSolve(const Vec3& p, double start, double* dist2) const {
  const auto objective = [&](double t) {
    const BorderJet b = borderJet(*f_, mid_, dir_, t);
    const Vec3 r = b.c - p;
    return detail::Jet1{0.5 * r.squaredNorm(), r.dot(b.dc), b.dc.squaredNorm() + r.dot(b.ddc)};
  };
  const double t = detail::minimizeInInterval(objective, start, -1.0, 1.0, kMaxStep, nullptr);
  const CurvePoint c = evaluate(t);
  *dist2 = (c.x - p).squaredNorm();
  return c;
}

CurvePoint GraphBorderCurve::closestPoint(const Vec3& p, const double* hint) const {
  CurvePoint best;
  double bestD2 = 1e300;
  if (hint) {
    best = localSolve(p, *hint, &bestD2);
    if (bestD2 <= acceptRadius_ * acceptRadius_) return best;
  }
  std::vector<double> d2(kCurveSamples);
  for (int i = 0; i < kCurveSamples; ++i) {
    const Vec2 xy = mid_ + gridCoord(i, kCurveSamples) * dir_;
    d2[i] = (Vec3(xy[0], xy[1], samples_[i]) - p).squaredNorm();
  }
  for (const int c : sampleMinima(d2, kCandidates)) {
    double cand;
    CurvePoint s = localSolve(p, gridCoord(c, kCurveSamples), &cand);
    if (std::abs(s.t) >= 1.0) {
      // As for the patch: an interior optimum may hide next to an end.
      double dIn;
      const CurvePoint in =
          localSolve(p, s.t - std::copysign(2.0 / (kCurveSamples - 1), s.t), &dIn);
      if (dIn < cand) {
        cand = dIn;
        s = in;
      }
    }
    if (cand < bestD2) {
      bestD2 = cand;
      best = s;
    }
    if (bestD2 <= acceptRadius_ * acceptRadius_) break;
  }
  return best;
}

std::vector<std::unique_ptr<Curve>> makeGraphBorderCurves(
    const std::shared_ptr<const HeightFunction>& f) {
  std::vector<std::unique_ptr<Curve>> curves;
  for (int k = 0; k < 4; ++k)
    curves.push_back(std::make_unique<GraphBorderCurve>(f, kBorderMid[k], kBorderDir[k]));
  return curves;
}

}  // namespace remesh6d
