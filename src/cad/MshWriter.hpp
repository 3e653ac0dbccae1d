// Writes one patch mesh (a TriMesh of the core) to a file through Gmsh, as a
// discrete surface with a per-triangle view: the output of analytic-surface runs.
#pragma once

#include <string>
#include <vector>

#include "initial/TriangleSoup.hpp"
#include "mesh/TriMesh.hpp"

namespace remesh6d {

// Writes the alive faces of `mesh` to `path`, the format chosen by the extension
// (.msh: MSH 4.1 ASCII; anything else Gmsh writes: .stl, .vtk, .mesh, ...).
// `faceValues` holds one value per alive face, in face order; they become the
// view `viewName` (ElementData), saved into the file too when it is a .msh.
// Uses the running GmshSession, or a private one when none is alive; the caller's
// current Gmsh model is left untouched. Writes a temporary file in the same folder
// and renames it, so no partial file is left on failure. Throws std::runtime_error.
void writeTriMesh(const TriMesh& mesh, const std::vector<double>& faceValues,
                  const std::string& viewName, const std::string& path);

// The same for a triangle soup (any mesh, manifold or not; `faceValues` one per
// triangle, in order). Points no triangle uses are left out.
void writeTriangleSoup(const TriangleSoup& soup, const std::vector<double>& faceValues,
                       const std::string& viewName, const std::string& path);

}  // namespace remesh6d
