// What a run reports: the terminal summary and the JSON report.
#pragma once

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "remesh/RemeshOptions.hpp"
#include "remesh/RemeshStats.hpp"
#include "report/MeshQuality.hpp"

namespace remesh6d {

struct RunSummary {
  std::string input;
  std::string output;
  RemeshOptions options;
  QualitySummary quality;
  bool lengthPercentiles = true;  // false when summed over patches (min, max, fraction only)
  RemeshStats stats;
  // CAD runs: the corner repair's curve edges split, rounds kept and undone.
  bool cad = false;
  long cornerSplits = 0;
  int cornerRounds = 0, cornerUndone = 0;
  // CAD runs: curve nodes taken off at narrow CAD corners, rounds kept and undone.
  long widenedNodes = 0;
  int widenRounds = 0, widenUndone = 0;
  // CAD runs: stranded needles' curve edges halved, rounds that kept a group of
  // patches and rounds that undid one (splitStrandedNeedles).
  long strandSplits = 0;
  int strandRounds = 0, strandUndone = 0;
  long slideNodes = 0, slidNodes = 0;  // curve nodes tried, moved (cad/CurveNodeSlide)
  int slideRounds = 0;
  // CAD runs: triangles alone in a CAD corner narrower than theta_min / 2, which
  // the quality asked does not count (BadTriangles), and the surfaces they are on.
  long forcedCornerTriangles = 0;
  std::vector<int> forcedCornerSurfaces;
  long initialTriangles = 0;
  // CAD runs with --volume: the tetrahedra, the Mesh.RandomFactor3D that meshed
  // them and the tries it took (0 tries: no volume meshed).
  long tetrahedra = 0, flatTetrahedra = 0, mendedTetrahedra = 0;
  double volumeRandomFactor = 0.0;
  bool volumeOptimized = true;
  int volumeAttempts = 0;
  std::vector<std::pair<std::string, double>> phaseSeconds;  // in run order
  bool qualityReached = true;
  std::vector<std::string> degraded;  // one line per patch (or surface) below the quality asked
  std::vector<std::string> warnings;  // anything else the user should know, one line each
};

void printSummary(std::ostream& out, const RunSummary& s);
// Writes the report into `file` (a temporary; errors name `path`, the report).
void writeJsonReport(const std::string& file, const std::string& path, const RunSummary& s);

}  // namespace remesh6d
