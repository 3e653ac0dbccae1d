#include "judge/JudgeReport.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace remesh6d {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// JSON has no inf or nan: they become null.
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

std::string vec(const Vec3& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

double relative(double value, double diagonal) {
  return diagonal > 0.0 ? value / diagonal : 0.0;
}

// Appends "key": value pairs with the commas and the indentation of one object.
class Object {
 public:
  Object(std::ostringstream& out, int indent) : out_(out), pad_(indent, ' ') { out_ << "{"; }
  void add(const std::string& key, const std::string& rawValue) {
    out_ << (first_ ? "\n" : ",\n") << pad_ << "  " << quoted(key) << ": " << rawValue;
    first_ = false;
  }
  void close() { out_ << "\n" << pad_ << "}"; }

 private:
  std::ostringstream& out_;
  std::string pad_;
  bool first_ = true;
};

std::string distanceJson(const DistanceFigures& d, double diagonal, int indent) {
  std::ostringstream s;
  Object o(s, indent);
  o.add("max", num(d.max));
  o.add("rms", num(d.rms));
  o.add("mean", num(d.mean));
  o.add("max_relative", num(relative(d.max, diagonal)));
  o.add("rms_relative", num(relative(d.rms, diagonal)));
  o.add("where", vec(d.where));
  o.add("samples", std::to_string(d.samples));
  o.close();
  return s.str();
}

}  // namespace

std::string judgeJson(const JudgeFigures& f, const std::string& mesh, int indent) {
  std::ostringstream s;
  Object o(s, indent);
  const int in = indent + 2;
  o.add("mesh", quoted(mesh));
  o.add("reference", quoted(f.reference));
  o.add("diagonal", num(f.diagonal));
  o.add("mean_dimension", num(f.meanDimension));
  o.add("mesh_area", num(f.meshArea));
  o.add("reference_area", num(f.referenceArea));
  {
    const TopologyFigures& t = f.topology;
    std::ostringstream ts;
    Object to(ts, in);
    to.add("vertices", std::to_string(t.vertices));
    to.add("unused_vertices", std::to_string(t.unusedVertices));
    to.add("triangles", std::to_string(t.triangles));
    to.add("degenerate_triangles", std::to_string(t.degenerateTriangles));
    to.add("edges", std::to_string(t.edges));
    to.add("boundary_edges", std::to_string(t.boundaryEdges));
    to.add("non_manifold_edges", std::to_string(t.nonManifoldEdges));
    to.add("misoriented_edges", std::to_string(t.misorientedEdges));
    to.add("duplicate_nodes", std::to_string(t.duplicateNodes));
    to.add("components", std::to_string(t.components));
    to.add("self_intersections", std::to_string(t.selfIntersections));
    to.add("euler_characteristic", std::to_string(t.eulerCharacteristic));
    to.close();
    o.add("topology", ts.str());
  }
  {
    std::ostringstream es;
    Object eo(es, in);
    eo.add("hausdorff", num(f.hausdorff));
    eo.add("hausdorff_relative", num(relative(f.hausdorff, f.diagonal)));
    eo.add("mesh_to_surface", distanceJson(f.meshToSurface, f.diagonal, in + 2));
    if (f.surfaceToMesh.measured)
      eo.add("surface_to_mesh", distanceJson(f.surfaceToMesh, f.diagonal, in + 2));
    eo.close();
    o.add("error", es.str());
  }
  {
    std::ostringstream ns;
    Object no(ns, in);
    no.add("max_deg", num(f.normalMaxDeg));
    no.add("mean_deg", num(f.normalMeanDeg));
    no.add("max_unoriented_deg", num(f.normalMaxUnorientedDeg));
    no.add("inverted", std::to_string(f.inverted));
    no.close();
    o.add("normals", ns.str());
  }
  {
    std::ostringstream qs;
    Object qo(qs, in);
    qo.add("min_angle_deg", num(f.angleMinDeg));
    qo.add("mean_min_angle_deg", num(f.angleMeanMinDeg));
    qo.add("max_angle_deg", num(f.angleMaxDeg));
    qo.add("stretch_max", num(f.stretchMax));
    qo.add("stretch_mean", num(f.stretchMean));
    qo.add("stretch_median", num(f.stretchMedian));
    qo.close();
    o.add("quality_3d", qs.str());
  }
  if (f.has6D) {
    std::ostringstream ss;
    Object so(ss, in);
    so.add("s", num(f.anisotropy));
    so.add("normal_weight", num(f.normalWeight));
    so.add("min_angle_deg", num(f.angle6DMinDeg));
    so.add("mean_min_angle_deg", num(f.angle6DMeanMinDeg));
    std::string h = "[";
    for (std::size_t i = 0; i < f.angle6DHistogram.size(); ++i)
      h += (i ? ", " : "") + std::to_string(f.angle6DHistogram[i]);
    so.add("min_angle_histogram_5deg", h + "]");
    if (f.hasLengths) {
      so.add("target_length", num(f.targetLength));
      so.add("length_min", num(f.lengthMin));
      so.add("length_p05", num(f.lengthP05));
      so.add("length_median", num(f.lengthMedian));
      so.add("length_p95", num(f.lengthP95));
      so.add("length_max", num(f.lengthMax));
      so.add("length_fraction_in_range", num(f.lengthFractionInRange));
    }
    so.close();
    o.add("quality_6d", ss.str());
  }
  o.add("seconds", num(f.seconds));
  o.close();
  return s.str();
}

void writeJudgeJson(const std::string& path, const JudgeFigures& f, const std::string& mesh) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path + ": cannot write the report");
    out << judgeJson(f, mesh) << "\n";
    if (!out.flush()) throw std::runtime_error(path + ": cannot write the report");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write the report");
  }
}

void printJudgeSummary(std::ostream& out, const JudgeFigures& f, const std::string& mesh) {
  const TopologyFigures& t = f.topology;
  const auto flags = out.flags();
  const auto precision = out.precision();
  out << "Info    : " << mesh << " against " << f.reference << " (diagonal " << std::setprecision(6)
      << f.diagonal << ")\n";
  out << "Info    : " << t.triangles << " triangles, " << t.vertices << " vertices, " << t.edges
      << " edges, " << t.components << " component(s), Euler characteristic "
      << t.eulerCharacteristic << "\n";
  out << "Info    : " << t.boundaryEdges << " boundary edges, " << t.nonManifoldEdges
      << " non-manifold edges, " << t.misorientedEdges << " misoriented edges, " << t.duplicateNodes
      << " duplicate nodes, " << t.degenerateTriangles << " degenerate triangles, "
      << t.unusedVertices << " unused vertices, " << t.selfIntersections
      << " crossing triangle pairs\n";
  out << std::scientific << std::setprecision(3);
  out << "Info    : Hausdorff " << f.hausdorff << " (" << relative(f.hausdorff, f.diagonal)
      << " of diagonal)\n";
  out << "Info    : mesh -> surface: max " << f.meshToSurface.max << ", RMS " << f.meshToSurface.rms
      << " (" << relative(f.meshToSurface.rms, f.diagonal) << ")\n";
  if (f.surfaceToMesh.measured)
    out << "Info    : surface -> mesh: max " << f.surfaceToMesh.max << ", RMS "
        << f.surfaceToMesh.rms << " (" << f.surfaceToMesh.samples << " samples)\n";
  out << std::fixed << std::setprecision(2);
  out << "Info    : normal deviation max " << f.normalMaxDeg << " deg, mean " << f.normalMeanDeg
      << " deg, " << f.inverted << " inverted\n";
  out << "Info    : 3D angles min " << f.angleMinDeg << " deg, mean of min " << f.angleMeanMinDeg
      << " deg, max " << f.angleMaxDeg << " deg; stretch max " << f.stretchMax << ", median "
      << f.stretchMedian << "\n";
  if (f.has6D) {
    out << "Info    : 6D (s = " << f.anisotropy << ") angles min " << f.angle6DMinDeg
        << " deg, mean of min " << f.angle6DMeanMinDeg << " deg; histogram (5 deg bins):";
    for (long c : f.angle6DHistogram) out << " " << c;
    out << "\n";
    if (f.hasLengths)
      out << std::setprecision(3) << "Info    : 6D edge length / L: min " << f.lengthMin << ", 5% "
          << f.lengthP05 << ", median " << f.lengthMedian << ", 95% " << f.lengthP95 << ", max "
          << f.lengthMax << "; " << std::setprecision(1) << 100.0 * f.lengthFractionInRange
          << "% in [0.5, 1.5]\n";
  }
  out << std::setprecision(2) << "Info    : judged in " << f.seconds << " s\n";
  out.flags(flags);
  out.precision(precision);
}

}  // namespace remesh6d
