#include "judge/cad/StatsCommand.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "cad/GmshSession.hpp"
#include "cad/MeshReader.hpp"
#include "cad/MshWriter.hpp"
#include "geometry/analytic/AnalyticModel.hpp"
#include "judge/AnalyticReference.hpp"
#include "judge/JudgeReport.hpp"
#include "judge/MeshJudge.hpp"
#include "judge/TriangleTree.hpp"

namespace remesh6d {
namespace {

constexpr int kSuccess = 0;
constexpr int kFailure = 2;

struct StatsOptions {
  std::string mesh, ref, surface, report, viewOutput;
  JudgeOptions judge;
  double refSize = 0.0;
  int verbosity = 1;
  bool help = false;
};

double number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw std::invalid_argument("option " + option + ": '" + text + "' is not a number");
  return v;
}

long integer(const std::string& option, const std::string& text, long min) {
  const double v = number(option, text);
  if (v != std::floor(v) || v < static_cast<double>(min))
    throw std::invalid_argument("option " + option + ": '" + text +
                                "' must be an integer >= " + std::to_string(min));
  return static_cast<long>(v);
}

StatsOptions parse(int argc, char** argv) {
  StatsOptions o;
  int i = 1;
  if (argc > 1 && std::string(argv[1]) == "stats") i = 2;
  auto value = [&](const std::string& option) -> std::string {
    if (i + 1 >= argc) throw std::invalid_argument("option " + option + " needs a value");
    return argv[++i];
  };
  bool haveS = false, haveH = false;
  for (; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      o.help = true;
    } else if (a == "--ref") {
      o.ref = value(a);
    } else if (a == "--surface") {
      o.surface = value(a);
    } else if (a == "--report") {
      o.report = value(a);
    } else if (a == "--view-output") {
      o.viewOutput = value(a);
    } else if (a == "--h") {
      o.judge.scale = number(a, value(a));
      if (!(o.judge.scale > 0)) throw std::invalid_argument("option --h: must be > 0");
      haveH = true;
    } else if (a == "-s") {
      o.judge.anisotropy = number(a, value(a));
      if (o.judge.anisotropy < 0) throw std::invalid_argument("option -s: must be >= 0");
      haveS = true;
    } else if (a == "--size") {
      o.judge.targetLength = number(a, value(a));
      if (!(o.judge.targetLength > 0)) throw std::invalid_argument("option --size: must be > 0");
    } else if (a == "--subdivisions") {
      o.judge.subdivisions = static_cast<int>(integer(a, value(a), 1));
    } else if (a == "--samples") {
      o.judge.surfaceSamples = static_cast<std::size_t>(integer(a, value(a), 1));
    } else if (a == "--ref-size") {
      o.refSize = number(a, value(a));
      if (!(o.refSize > 0)) throw std::invalid_argument("option --ref-size: must be > 0");
    } else if (a == "--threads") {
      o.judge.threads = static_cast<int>(integer(a, value(a), 0));
    } else if (a == "-q" || a == "--quiet") {
      o.verbosity = 0;
    } else if (a == "-v") {
      o.verbosity = static_cast<int>(integer(a, value(a), 0));
    } else if (!a.empty() && a[0] == '-') {
      throw std::invalid_argument("unknown option '" + a + "' (see remesh6d stats --help)");
    } else if (o.mesh.empty()) {
      o.mesh = a;
    } else {
      throw std::invalid_argument("unexpected argument '" + a + "' (one mesh file only)");
    }
  }
  if (o.help) return o;
  if (o.mesh.empty()) throw std::invalid_argument("stats: no mesh file given");
  if (o.ref.empty() == o.surface.empty())
    throw std::invalid_argument("stats: give exactly one of --ref MODEL and --surface NAME");
  if (o.judge.targetLength > 0 && !haveS)
    throw std::invalid_argument("option --size: the 6D lengths need -s too");
  if (!o.viewOutput.empty() && !haveS)
    throw std::invalid_argument("option --view-output: the 6D angles need -s too");
  if (haveH && !haveS) throw std::invalid_argument("option --h: the 6D figures need -s too");
  return o;
}

bool isCadFile(const std::string& path) {
  std::string ext = path.substr(
      path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.') + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* e : {"step", "stp", "iges", "igs", "brep", "brp", "geo"})
    if (ext == e) return true;
  return false;
}

int run(const StatsOptions& o) {
  // Gmsh reads the mesh (and the CAD reference); verbosity 3+ shows its messages.
  GmshSession session(o.verbosity >= 3 ? 2 : 0);
  const TriangleSoup mesh = readTriangleMesh(o.mesh);
  JudgeFigures figures;
  if (!o.surface.empty()) {
    const AnalyticModel model = makeAnalyticModel(o.surface);
    figures = judgeMesh(mesh, makeAnalyticReference(model), o.judge);
  } else if (isCadFile(o.ref)) {
    const CadReference cad(o.ref, o.refSize, o.judge.threads);
    if (o.verbosity >= 2)
      std::cout << "Info    : reference " << o.ref << ": " << cad.patches() << " patches, "
                << cad.fineTriangles() << " guide triangles of size " << cad.sampleSize() << "\n";
    figures = judgeMesh(mesh, cad.reference(), o.judge);
  } else {
    // Another mesh as the reference (e.g. a very fine one): closest points on it.
    const TriangleMeshSurface other(readTriangleMesh(o.ref));
    JudgeReference r;
    r.name = o.ref;
    r.surface = &other;
    r.box = other.boundingBox();
    r.parameterHints = false;
    r.sample = [&other](std::size_t n) { return sampleTriangles(other.soup(), n); };
    figures = judgeMesh(mesh, r, o.judge);
  }
  if (o.verbosity >= 1) printJudgeSummary(std::cout, figures, o.mesh);
  if (!o.report.empty()) writeJudgeJson(o.report, figures, o.mesh);
  if (!o.viewOutput.empty())
    writeTriangleSoup(mesh, figures.angle6DPerTriangle, "min 6D angle", o.viewOutput);
  return kSuccess;
}

}  // namespace

std::string statsHelpText() {
  return "Usage: remesh6d stats MESH (--ref MODEL | --surface NAME) [options]\n"
         "Judges any triangle mesh Gmsh reads (.msh, .stl, ...) against an exact surface.\n"
         "  --ref MODEL        CAD reference (.step/.stp, .iges/.igs, .brep, .geo), or a\n"
         "                     mesh file used as the reference surface\n"
         "  --surface NAME     analytic reference: f1, f2, f3, f4, sphere, torus\n"
         "  --report FILE      write the figures as JSON\n"
         "  -s S               6D figures with anisotropy S (h = mean bounding-box size\n"
         "                     of the reference, as the remesher's h of a CAD model)\n"
         "  --h H              h of the 6D figures instead (needs -s): the remesher's\n"
         "                     options.h of its --report, e.g. for an analytic surface\n"
         "  --size L           6D edge lengths relative to L (needs -s)\n"
         "  --view-output FILE write the judged mesh with the per-triangle view \"min 6D\n"
         "                     angle\" (degrees, the remesher's measure; needs -s)\n"
         "  --subdivisions K   K x K samples per triangle (default 8)\n"
         "  --samples N        surface samples (default 16 per triangle, 2e5..4e6)\n"
         "  --ref-size H       size of the CAD reference's guide mesh (default diagonal/100)\n"
         "  --threads N        worker threads (default: all cores)\n"
         "  -q, -v N           quiet; verbosity (2: reference info, 3: Gmsh messages)\n"
         "Exit status: 0 success, 2 failure.\n";
}

int runStatsCommand(int argc, char** argv) {
  try {
    const StatsOptions o = parse(argc, argv);
    if (o.help) {
      std::cout << statsHelpText();
      return kSuccess;
    }
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "Error   : " << firstLine(e.what()) << "\n";
    return kFailure;
  }
}

}  // namespace remesh6d
