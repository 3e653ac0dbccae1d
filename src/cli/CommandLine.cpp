#include "cli/CommandLine.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "geometry/analytic/AnalyticModel.hpp"

namespace remesh6d {

namespace {

struct OptionSpec {
  std::vector<std::string> names;
  std::string metavar;  // empty: a flag without value
  std::string help;
  std::string defaultValue;
  std::function<void(CommandLine&, const std::string&)> apply;
};

[[noreturn]] void bad(const std::string& option, const std::string& what,
                      const std::string& value) {
  throw std::invalid_argument(option + ": expected " + what + ", got '" + value + "'");
}

double number(const std::string& option, const std::string& value) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
    bad(option, "a number", value);
  return x;
}
double positive(const std::string& option, const std::string& value) {
  const double x = number(option, value);
  if (!(x > 0.0)) bad(option, "a positive number", value);
  return x;
}
double nonNegative(const std::string& option, const std::string& value) {
  const double x = number(option, value);
  if (!(x >= 0.0)) bad(option, "a number >= 0", value);
  return x;
}
long integer(const std::string& option, const std::string& value, long min) {
  errno = 0;
  char* end = nullptr;
  const long x = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno == ERANGE || x < min)
    bad(option, "an integer >= " + std::to_string(min), value);
  return x;
}

std::string format(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

const std::vector<OptionSpec>& options() {
  static const RemeshOptions d;
  static const std::vector<OptionSpec> table = {
      {{"-o", "--output"},
       "FILE",
       "output mesh; the format follows the extension (.msh 4.1, .stl, .vtk, .mesh, ...)",
       "<input name>.msh",
       [](CommandLine& c, const std::string& v) { c.output = v; }},
      {{"--surface"},
       "NAME",
       "remesh an analytic surface: f1, f2, f3, f4, sphere or torus",
       "",
       [](CommandLine& c, const std::string& v) {
         (void)makeAnalyticModel(v);  // validates the name
         c.surface = v;
       }},
      {{"--size"},
       "L",
       "target 6D edge length, absolute (default: from --target-triangles)",
       "",
       [](CommandLine& c, const std::string& v) { c.size = positive("--size", v); }},
      {{"--relative-size"},
       "R",
       "target 6D edge length as a fraction of the model's diagonal",
       "",
       [](CommandLine& c, const std::string& v) {
         c.relativeSize = positive("--relative-size", v);
       }},
      {{"--target-triangles"},
       "N",
       "choose L so that about N triangles come out (the 6D area over sqrt(3)/4 L^2, with thin "
       "faces and graded sizes foreseen)",
       "20000",
       [](CommandLine& c, const std::string& v) {
         c.targetTriangles = integer("--target-triangles", v, 1);
       }},
      {{"-s", "--anisotropy"},
       "S",
       "anisotropy s >= 0 of the embedding (0: isotropic)",
       format(d.anisotropy),
       [](CommandLine& c, const std::string& v) {
         c.remesh.anisotropy = nonNegative("--anisotropy", v);
       }},
      {{"--min-angle"},
       "DEG",
       "theta_min (degrees, in (0, 60)); theta_max = 180 - 2 theta_min",
       format(d.minAngleDeg),
       [](CommandLine& c, const std::string& v) {
         const double x = number("--min-angle", v);
         if (!(x > 0.0 && x < 60.0)) bad("--min-angle", "an angle in (0, 60) degrees", v);
         c.remesh.minAngleDeg = x;
       }},
      {{"-I", "--outer-iterations"},
       "N",
       "I of OPTIMIZING (Fig. 8)",
       std::to_string(d.outerIterations),
       [](CommandLine& c, const std::string& v) {
         c.remesh.outerIterations = static_cast<int>(integer("--outer-iterations", v, 0));
       }},
      {{"-J", "--collapse-iterations"},
       "N",
       "J of OPTIMIZING (Fig. 8)",
       std::to_string(d.collapseIterations),
       [](CommandLine& c, const std::string& v) {
         c.remesh.collapseIterations = static_cast<int>(integer("--collapse-iterations", v, 0));
       }},
      {{"-K", "--smooth-iterations"},
       "N",
       "K of OPTIMIZING (Fig. 8)",
       std::to_string(d.smoothIterations),
       [](CommandLine& c, const std::string& v) {
         c.remesh.smoothIterations = static_cast<int>(integer("--smooth-iterations", v, 0));
       }},
      {{"--inversion-angle"},
       "DEG",
       "a face is inverted when its normal is more than DEG from the surface normal",
       format(d.inversionAngleDeg),
       [](CommandLine& c, const std::string& v) {
         const double x = number("--inversion-angle", v);
         if (!(x > 0.0 && x <= 180.0)) bad("--inversion-angle", "an angle in (0, 180]", v);
         c.remesh.inversionAngleDeg = x;
       }},
      {{"--relaxation"},
       "W",
       "smoothing step towards the barycentre, in (0, 1]",
       format(d.relaxation),
       [](CommandLine& c, const std::string& v) {
         const double x = number("--relaxation", v);
         if (!(x > 0.0 && x <= 1.0)) bad("--relaxation", "a number in (0, 1]", v);
         c.remesh.relaxation = x;
       }},
      {{"--initial"},
       "KIND",
       "analytic initial mesh: auto, marching, grid or octahedron",
       "auto",
       [](CommandLine& c, const std::string& v) { c.initial = parseInitialMeshKind(v); }},
      {{"--initial-resolution"},
       "N",
       "analytic initial mesh: grid cells per axis (auto: 10 marching, 64 grid)",
       "auto",
       [](CommandLine& c, const std::string& v) {
         c.initialResolution = static_cast<int>(integer("--initial-resolution", v, 1));
       }},
      {{"--initial-size"},
       "H",
       "CAD: element size of Gmsh's initial mesh",
       "diagonal / 20",
       [](CommandLine& c, const std::string& v) { c.initialSize = positive("--initial-size", v); }},
      {{"--initial-turn"},
       "DEG",
       "CAD: surfaces whose initial triangles turn the normal by more than DEG are meshed again "
       "finer (0: off)",
       format(kDefaultInitialTurnDeg),
       [](CommandLine& c, const std::string& v) {
         const double x = nonNegative("--initial-turn", v);
         if (!(x < 180.0)) bad("--initial-turn", "an angle in [0, 180)", v);
         c.initialTurnDeg = x;
       }},
      {{"--threads"},
       "N",
       "threads for the patch stage",
       "all cores",
       [](CommandLine& c, const std::string& v) {
         c.threads = static_cast<int>(integer("--threads", v, 1));
       }},
      {{"--volume"},
       "",
       "CAD: also mesh every closed volume with tetrahedra (Gmsh)",
       "off",
       [](CommandLine& c, const std::string&) { c.volume = true; }},
      {{"--occ-fix-degenerated"},
       "",
       "CAD: Geometry.OCCFixDegenerated at import",
       "off",
       [](CommandLine& c, const std::string&) { c.fixDegenerated = true; }},
      {{"--occ-fix-small-edges"},
       "",
       "CAD: Geometry.OCCFixSmallEdges at import",
       "off",
       [](CommandLine& c, const std::string&) { c.fixSmallEdges = true; }},
      {{"--occ-fix-small-faces"},
       "",
       "CAD: Geometry.OCCFixSmallFaces at import",
       "off",
       [](CommandLine& c, const std::string&) { c.fixSmallFaces = true; }},
      {{"--occ-sew-faces"},
       "WHEN",
       "CAD: Geometry.OCCSewFaces: auto (IGES with >1 face), on, off",
       "auto",
       [](CommandLine& c, const std::string& v) {
         if (v != "auto" && v != "on" && v != "off") bad("--occ-sew-faces", "auto, on or off", v);
         c.sewFaces = v;
       }},
      {{"--report"},
       "FILE",
       "write the run's figures as JSON",
       "",
       [](CommandLine& c, const std::string& v) { c.report = v; }},
      {{"-v", "--verbosity"},
       "N",
       "0 silent, 1 summary, 2 progress per stage, 3 per pass",
       "1",
       [](CommandLine& c, const std::string& v) {
         c.verbosity = static_cast<int>(integer("--verbosity", v, 0));
       }},
      {{"-h", "--help"},
       "",
       "print this help",
       "",
       [](CommandLine& c, const std::string&) { c.help = true; }},
  };
  return table;
}

}  // namespace

CommandLine parseCommandLine(int argc, char** argv) {
  CommandLine c;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-setnumber") {  // Gmsh's own spelling, passed to Gmsh as is
      if (i + 2 >= argc) throw std::invalid_argument("-setnumber: expected a name and a value");
      c.gmshNumbers.emplace_back(argv[i + 1],
                                 number("-setnumber " + std::string(argv[i + 1]), argv[i + 2]));
      i += 2;
      continue;
    }
    if (arg.size() > 1 && arg[0] == '-') {
      std::string name = arg, value;
      bool inlineValue = false;
      if (const auto eq = arg.find('='); eq != std::string::npos && arg.rfind("--", 0) == 0) {
        name = arg.substr(0, eq);
        value = arg.substr(eq + 1);
        inlineValue = true;
      }
      const OptionSpec* spec = nullptr;
      for (const OptionSpec& o : options())
        for (const std::string& n : o.names)
          if (n == name) spec = &o;
      if (!spec) throw std::invalid_argument(name + ": unknown option (see --help)");
      if (!spec->metavar.empty() && !inlineValue) {
        if (i + 1 >= argc) throw std::invalid_argument(name + ": expected a value");
        value = argv[++i];
      }
      spec->apply(c, value);
      continue;
    }
    if (!c.input.empty())
      throw std::invalid_argument(arg + ": only one input file is accepted (already '" + c.input +
                                  "')");
    c.input = arg;
  }
  if (c.help) return c;
  if (c.input.empty() && c.surface.empty())
    throw std::invalid_argument("no input: give a CAD file or --surface NAME (see --help)");
  if (!c.input.empty() && !c.surface.empty())
    throw std::invalid_argument("--surface: give either a CAD file or --surface, not both");
  const int sizeOptions = (c.size > 0) + (c.relativeSize > 0) + (c.targetTriangles > 0);
  if (sizeOptions > 1)
    throw std::invalid_argument(
        "--size: give only one of --size, --relative-size and --target-triangles");
  if (sizeOptions == 0) c.targetTriangles = 20000;
  if (c.output.empty()) {
    std::string stem = c.surface;
    if (stem.empty()) {
      const auto slash = c.input.find_last_of('/');
      stem = c.input.substr(slash == std::string::npos ? 0 : slash + 1);
      stem = stem.substr(0, stem.find_last_of('.'));
    }
    c.output = stem + ".msh";
  }
  return c;
}

std::string helpText() {
  std::ostringstream s;
  s << "usage: remesh6d MODEL.(step|stp|iges|igs|brep|geo) [options]\n"
       "       remesh6d --surface (f1|f2|f3|f4|sphere|torus) [options]\n"
       "       remesh6d stats MESH (--ref MODEL | --surface NAME) [options]   (remesh6d stats "
       "--help)\n\n"
       "Remeshes a CAD model or an analytic surface into a curvature-adapted anisotropic\n"
       "triangle mesh: isotropic in the 6D embedding (x, h s n(x)), stretched along low\n"
       "curvature in 3D. Exit status: 0 success, 1 mesh written but some patch below the\n"
       "quality asked, 2 failure.\n\noptions:\n";
  for (const OptionSpec& o : options()) {
    std::string names;
    for (const std::string& n : o.names) names += (names.empty() ? "" : ", ") + n;
    if (!o.metavar.empty()) names += " " + o.metavar;
    s << "  " << names;
    s << std::string(names.size() < 28 ? 28 - names.size() : 1, ' ') << o.help;
    if (!o.defaultValue.empty()) s << " [default: " << o.defaultValue << "]";
    s << "\n";
  }
  s << "  -setnumber NAME VALUE       set a Gmsh option (e.g. -setnumber Mesh.Algorithm 6)\n";
  return s.str();
}

}  // namespace remesh6d
