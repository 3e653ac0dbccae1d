// Per-query cost of the Gmsh-backed geometry. Skipped by default (timings are not
// a test); run with: cad_tests -tc="*per-query*" --no-skip
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>

#include "CadTestUtil.hpp"
#include "cad/GmshCurve.hpp"
#include "cad/GmshSession.hpp"
#include "cad/GmshSurface.hpp"

using namespace remesh6d;

TEST_CASE("per-query cost of GmshSurface / GmshCurve" * doctest::skip()) {
  GmshSession session(0);
  for (const char* name : {"filleted_box.brep", "torus.stp", "sphere_rhino.igs", "t20_data.step",
                           "cyl_seam_loop.brep"}) {
    const std::string path = std::string(REMESH6D_CAD_INPUTS) + "/" + name;
    loadCadFile(path);
    makeInitialMesh(path, 0.0);
    const CadModelData model = extractModel();
    long queries = 0, fallbacks = 0, insideCalls = 0, iterations = 0;
    double seconds = 0.0;
    for (const auto& patch : model.patches) {
      const GmshSurface surface(patch);
      // Midpoints of the triangle edges pushed off the surface along the normal:
      // the remesher's split query, hint = blend of the end parameters.
      const auto start = std::chrono::steady_clock::now();
      for (std::size_t f = 0; f < patch.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) {
          const auto& a = patch.nodes[patch.triangles[f][k]];
          const auto& b = patch.nodes[patch.triangles[f][(k + 1) % 3]];
          const Vec2 hint =
              surface.blendParameters(patch.cornerUV[f][k], patch.cornerUV[f][(k + 1) % 3], 0.5);
          surface.closestPoint(0.5 * (a.x + b.x), &hint);
          ++queries;
        }
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      fallbacks += surface.counters().newtonFailures;
      insideCalls += surface.counters().insideCalls;
      iterations += surface.counters().iterations;
    }
    double curveSeconds = 0.0;
    long curveQueries = 0;
    for (const auto& c : model.curves) {
      if (c.degenerate || c.nodes.size() < 2) continue;
      const GmshCurve curve(c);
      const auto start = std::chrono::steady_clock::now();
      for (std::size_t i = 0; i + 1 < c.nodes.size(); ++i) {
        const double hint = 0.5 * (c.t[i] + c.t[i + 1]);
        curve.closestPoint(0.5 * (c.x[i] + c.x[i + 1]), &hint);
        ++curveQueries;
      }
      curveSeconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    MESSAGE(std::string(name) << ": surface closestPoint "
                              << 1e6 * seconds / static_cast<double>(queries) << " us/query ("
                              << queries << " queries, "
                              << static_cast<double>(iterations) / static_cast<double>(queries)
                              << " Newton iterations/query, " << fallbacks << " global fallbacks, "
                              << insideCalls << " isInside calls); curve closestPoint "
                              << 1e6 * curveSeconds /
                                     static_cast<double>(std::max(1L, curveQueries))
                              << " us/query");
  }
}
