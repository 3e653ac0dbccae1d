// Loading a CAD file into the current Gmsh model (OpenCASCADE kernel), with the
// healing Gmsh offers, and the coarse initial mesh the remesher starts from.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace remesh6d {

struct HealingOptions {
  // ShapeFix passes of OpenCASCADE run by Gmsh at import. Off by default, as in
  // Gmsh: with Gmsh 4.8.4 each of them (and sewing) turns the sphere of
  // sphere_rhino.igs and the cone of cone.brep into "Impossible to mesh periodic
  // surface" (checked with the gmsh binary), while every file of cad_inputs
  // meshes without them.
  bool fixDegenerated = false;
  bool fixSmallEdges = false;
  bool fixSmallFaces = false;
  // Sewing joins faces that arrive as separate sheets. Automatic = only for IGES
  // files with more than one face (Gmsh reads IGES faces unsewn, and sewing a
  // single periodic face breaks it, see above); STEP and BREP solids already
  // share their curves, and sewing an assembly could merge faces of two solids.
  enum class Sew { kAutomatic, kOn, kOff };
  Sew sewFaces = Sew::kAutomatic;
};

// Opens `path` (.step/.stp, .iges/.igs, .brep, .geo) into a fresh current model of
// the running GmshSession. Throws std::runtime_error with one line naming the
// file when it is missing or unreadable, not a CAD file, an empty model, or a
// model without surfaces.
// `overrides` ("-setnumber Name value") are applied after our options: they win.
using GmshNumbers = std::vector<std::pair<std::string, double>>;
void applyGmshNumbers(const GmshNumbers& numbers);  // throws std::runtime_error naming the option
void loadCadFile(const std::string& path, const HealingOptions& healing = {},
                 const GmshNumbers& overrides = {});

// The default initial mesh size: the model's bounding-box diagonal / 20. Coarse on
// purpose: the remesher refines where the 6D metric asks, and a finer start only
// costs time (the paper starts from far worse meshes).
double defaultInitialSize(double diagonal);

// The default of makeInitialMesh's `turnDeg`: measured on hammer.iges at 32k, s = 0.5
// (docs/method.md, "Initial meshes").
constexpr double kDefaultInitialTurnDeg = 45.0;

// Meshes every curve and surface with Gmsh's own mesher, element size `size`
// (<= 0: defaultInitialSize), Gmsh's curvature-based sizing off (the 6D metric
// is our sizing). With turnDeg > 0, surfaces whose triangles turn the normal by
// more than turnDeg get a smaller size, never below size / 16, and the model is
// meshed again (InitialSizes.hpp). Throws std::runtime_error naming `path` and
// the surfaces without triangles when a surface fails to mesh.
void makeInitialMesh(const std::string& path, double size, double turnDeg = kDefaultInitialTurnDeg,
                     const GmshNumbers& overrides = {});

}  // namespace remesh6d
