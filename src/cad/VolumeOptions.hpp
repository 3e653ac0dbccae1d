// Gmsh's 3D mesher on our surface mesh (--volume): the options its 4.8.4
// Delaunay needs there, set before generate(3). -setnumber is applied after
// them, so the user's values win.
#pragma once

namespace remesh6d {

// `surfaceNodes`: the nodes of the surface mesh written back into the model.
void setVolumeMeshingOptions(long surfaceNodes);

}  // namespace remesh6d
