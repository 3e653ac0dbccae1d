// remesh6d's command line: every option, its default and its help text in one table.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "cad/CadLoader.hpp"
#include "pipeline/AnalyticPipeline.hpp"

namespace remesh6d {

struct CommandLine {
  std::string input;          // a CAD file (STEP, IGES, BREP, .geo), or empty with --surface
  std::string surface;        // an analytic surface: f1, f2, f3, f4, sphere, torus
  std::string output;         // -o; default: <input stem>.msh or <surface>.msh
  std::string report;         // --report out.json
  double size = 0.0;          // --size L (6D, absolute)
  double relativeSize = 0.0;  // --relative-size r: L = r * model diagonal
  long targetTriangles = 0;   // --target-triangles N
  RemeshOptions remesh;       // s, theta_min, I, J, K, inversion, relaxation
  InitialMeshKind initial = InitialMeshKind::Automatic;
  int initialResolution = 0;
  double initialSize = 0.0;  // CAD: size of Gmsh's initial mesh (0: diagonal / 20)
  double initialTurnDeg = kDefaultInitialTurnDeg;  // CAD: --initial-turn
  int threads = 0;                                 // 0: all cores
  int verbosity = 1;
  bool volume = false;
  // OpenCASCADE healing at import (Gmsh's Geometry.OCCFix*, OCCSewFaces).
  bool fixDegenerated = false, fixSmallEdges = false, fixSmallFaces = false;
  std::string sewFaces = "auto";  // auto: IGES files with more than one face
  std::vector<std::pair<std::string, double>> gmshNumbers;  // -setnumber Name value
  bool help = false;
};

// Throws std::invalid_argument with a one-line message naming the option.
CommandLine parseCommandLine(int argc, char** argv);

std::string helpText();

}  // namespace remesh6d
