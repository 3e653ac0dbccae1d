// `remesh6d stats`: the judge on the command line, for our meshes and any other
// tool's. Lives with the Gmsh-linked code (remesh6d_cad) because it reads mesh
// files and CAD references through Gmsh.
#pragma once

#include <string>

namespace remesh6d {

// argv as main() received it, with argv[1] == "stats" (a leading "stats" is
// skipped; without it the options start at argv[1]). Prints the summary to
// stdout (unless -q) and errors as one line to stderr. Returns 0 on success, 2
// on any failure (bad option, unreadable file, no surface elements).
int runStatsCommand(int argc, char** argv);

// The usage text of `remesh6d stats`.
std::string statsHelpText();

}  // namespace remesh6d
