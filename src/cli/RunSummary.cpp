#include "cli/RunSummary.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace remesh6d {

namespace {
std::string jsonEscape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (static_cast<unsigned char>(c) < 0x20) continue;  // no control characters in paths
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}
}  // namespace

void printSummary(std::ostream& out, const RunSummary& s) {
  const QualitySummary& q = s.quality;
  out << std::fixed;
  out << "Info    : remesh6d " << s.input << " -> " << s.output << "\n";
  out << "Info    : L = " << std::setprecision(6) << s.options.targetLength
      << " (6D), s = " << s.options.anisotropy << ", h = " << s.options.scale
      << ", theta_min = " << std::setprecision(1) << s.options.minAngleDeg << " deg\n";
  out << "Info    : " << s.initialTriangles << " initial triangles -> " << q.triangles
      << " triangles, " << q.vertices << " vertices\n";
  out << std::setprecision(2) << "Info    : smallest 6D angle " << q.minAngleDeg << " deg, mean "
      << q.meanMinAngleDeg << " deg";
  if (q.inverted >= 0) out << ", " << q.inverted << " inverted";
  out << "\n";
  out << std::setprecision(3) << "Info    : 6D edge length / L: min " << q.lengthMin;
  if (s.lengthPercentiles)
    out << ", 5% " << q.lengthP05 << ", median " << q.lengthMedian << ", 95% " << q.lengthP95;
  out << ", max " << q.lengthMax << "; " << std::setprecision(1) << 100.0 * q.lengthFractionInRange
      << "% in [0.5, 1.5]\n";
  out << "Info    : " << s.stats.flips << " flips, " << s.stats.splits << " splits, "
      << s.stats.collapses << " collapses, " << s.stats.moves << " moves";
  if (s.stats.flipGuardHits > 0) out << ", flip guard hit " << s.stats.flipGuardHits << " times";
  if (s.stats.splitGuardHits > 0) out << ", split guard hit " << s.stats.splitGuardHits << " times";
  if (s.stats.foldRetries > 0)
    out << ", " << s.stats.foldRetries << " patches remeshed again for crossing triangles";
  out << "\n";
  if (s.cornerSplits + s.cornerUndone > 0)
    out << "Info    : corner repair: " << s.cornerSplits << " curve edges split in "
        << s.cornerRounds << " rounds, " << s.cornerUndone << " undone\n";
  if (s.widenedNodes + s.widenUndone > 0)
    out << "Info    : narrow corners: " << s.widenedNodes << " curve nodes taken off in "
        << s.widenRounds << " rounds, " << s.widenUndone << " undone\n";
  if (s.strandSplits + s.strandUndone > 0)
    out << "Info    : stranded needles: " << s.strandSplits << " curve edges split in "
        << s.strandRounds << " rounds, " << s.strandUndone << " undone\n";
  if (s.slidNodes > 0)
    out << "Info    : curve nodes slid along their curves: " << s.slidNodes << " of "
        << s.slideNodes << " tried, in " << s.slideRounds << " rounds\n";
  if (s.forcedCornerTriangles > 0) {
    out << "Info    : " << s.forcedCornerTriangles
        << " triangles alone in CAD corners narrower than theta_min / 2, not counted against"
           " their surfaces:";
    for (std::size_t i = 0; i < s.forcedCornerSurfaces.size(); ++i)
      out << (i ? ", " : " ") << s.forcedCornerSurfaces[i];
    out << "\n";
  }
  out << "Info    : time";
  double total = 0.0;
  for (const auto& [name, t] : s.phaseSeconds) {
    out << " " << name << " " << std::setprecision(3) << t << " s,";
    total += t;
  }
  out << " total " << total << " s\n";
  for (const std::string& w : s.warnings) out << "Warning : " << w << "\n";
  for (const std::string& d : s.degraded) out << "Warning : " << d << "\n";
  out.unsetf(std::ios::floatfield);
}

void writeJsonReport(const std::string& file, const std::string& path, const RunSummary& s) {
  {
    std::ofstream f(file);
    if (!f) throw std::runtime_error(path + ": cannot write the report");
    const QualitySummary& q = s.quality;
    f << std::setprecision(10);
    f << "{\n  \"input\": \"" << jsonEscape(s.input) << "\",\n  \"output\": \""
      << jsonEscape(s.output) << "\",\n";
    f << "  \"options\": {\"L\": " << s.options.targetLength << ", \"s\": " << s.options.anisotropy
      << ", \"h\": " << s.options.scale << ", \"theta_min\": " << s.options.minAngleDeg
      << ", \"I\": " << s.options.outerIterations << ", \"J\": " << s.options.collapseIterations
      << ", \"K\": " << s.options.smoothIterations
      << ", \"inversion_angle\": " << s.options.inversionAngleDeg << "},\n";
    f << "  \"initial_triangles\": " << s.initialTriangles << ",\n";
    f << "  \"triangles\": " << q.triangles << ",\n  \"vertices\": " << q.vertices << ",\n";
    f << "  \"min_6d_angle\": " << q.minAngleDeg
      << ",\n  \"mean_min_6d_angle\": " << q.meanMinAngleDeg << ",\n  \"inverted\": " << q.inverted
      << ",\n";
    f << "  \"edge_length_over_L\": {\"min\": " << q.lengthMin;
    if (s.lengthPercentiles)
      f << ", \"p05\": " << q.lengthP05 << ", \"median\": " << q.lengthMedian
        << ", \"p95\": " << q.lengthP95;
    else  // summed over patches: only min, max and the fraction are exact
      f << ", \"p05\": null, \"median\": null, \"p95\": null";
    f << ", \"max\": " << q.lengthMax << ", \"fraction_in_0.5_1.5\": " << q.lengthFractionInRange
      << "},\n";
    f << "  \"operations\": {\"flips\": " << s.stats.flips << ", \"splits\": " << s.stats.splits
      << ", \"collapses\": " << s.stats.collapses << ", \"moves\": " << s.stats.moves
      << ", \"flip_guard_hits\": " << s.stats.flipGuardHits
      << ", \"split_guard_hits\": " << s.stats.splitGuardHits
      << ", \"fold_retries\": " << s.stats.foldRetries << "},\n";
    const RemeshStats& r = s.stats;
    f << "  \"refused\": {\"split_inverted\": " << r.splitRefusedInverted
      << ", \"split_fold_guard\": " << r.splitRefusedFoldGuard
      << ", \"split_trimmed\": " << r.splitRefusedTrimmed
      << ", \"collapse_topology\": " << r.collapseRefusedTopology
      << ", \"collapse_length\": " << r.collapseRefusedLength
      << ", \"collapse_inverted\": " << r.collapseRefusedInverted
      << ", \"collapse_fold\": " << r.collapseRefusedFold
      << ", \"flip_length\": " << r.flipRefusedLength << ", \"flip_deferred\": " << r.flipDeferred
      << "},\n";
    if (s.cad)
      f << "  \"corner_repair\": {\"curve_edges_split\": " << s.cornerSplits
        << ", \"rounds\": " << s.cornerRounds << ", \"rounds_undone\": " << s.cornerUndone
        << "},\n  \"narrow_corners\": {\"curve_nodes_taken_off\": " << s.widenedNodes
        << ", \"rounds\": " << s.widenRounds << ", \"rounds_undone\": " << s.widenUndone
        << "},\n  \"stranded_needles\": {\"curve_edges_split\": " << s.strandSplits
        << ", \"rounds\": " << s.strandRounds << ", \"rounds_undone\": " << s.strandUndone
        << "},\n  \"curve_slides\": {\"nodes_tried\": " << s.slideNodes
        << ", \"nodes_moved\": " << s.slidNodes << ", \"rounds\": " << s.slideRounds
        << "},\n  \"forced_corner_triangles\": " << s.forcedCornerTriangles << ",\n";
    if (s.cad && s.volumeAttempts > 0)
      f << "  \"volume\": {\"tetrahedra\": " << s.tetrahedra << ", \"flat\": " << s.flatTetrahedra
        << ", \"flat_removed\": " << s.mendedTetrahedra
        << ", \"random_factor\": " << s.volumeRandomFactor
        << ", \"optimized\": " << (s.volumeOptimized ? "true" : "false")
        << ", \"tries\": " << s.volumeAttempts << "},\n";
    f << "  \"seconds\": {";
    for (std::size_t i = 0; i < s.phaseSeconds.size(); ++i)
      f << (i ? ", " : "") << "\"" << s.phaseSeconds[i].first << "\": " << s.phaseSeconds[i].second;
    f << "},\n  \"quality_reached\": " << (s.qualityReached ? "true" : "false") << ",\n";
    const auto strings = [&](const char* name, const std::vector<std::string>& list) {
      f << "  \"" << name << "\": [";
      for (std::size_t i = 0; i < list.size(); ++i)
        f << (i ? ", " : "") << "\"" << jsonEscape(list[i]) << "\"";
      f << "]";
    };
    strings("below_quality", s.degraded);
    f << ",\n";
    strings("warnings", s.warnings);
    f << "\n}\n";
    if (!f) throw std::runtime_error(path + ": cannot write the report");
  }
}

}  // namespace remesh6d
