// The one place that starts and stops Gmsh, and turns its errors into exceptions.
// Gmsh is a process-wide singleton: at most one GmshSession may be alive at a time.
#pragma once

#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

namespace remesh6d {

class GmshSession {
 public:
  // verbosity 0: silent; 1: errors and warnings; 2: plus Gmsh's info lines;
  // 3 and more: Gmsh's debug output.
  explicit GmshSession(int verbosity = 0);
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

  static bool active();
};

// Held around the Gmsh calls whose failure is routine (a global projection, an
// inverse mapping that does not converge) when patches run on threads: Gmsh
// reports an error through its process-wide message state before throwing, and
// Gmsh 4.8.4 documents no thread safety for that path. The evaluations
// (getValue, getDerivative, getNormal) do not fail and run unlocked.
std::mutex& gmshFailingCallMutex();

// First line of a (possibly multi-line) message, trimmed: our errors are one line.
std::string firstLine(const std::string& message);

// Gmsh 4.8.4 throws std::string (General.AbortOnError = 2). Calls fn() and rethrows
// such a string as std::runtime_error("<context>: <first line>").
template <class Fn>
decltype(auto) gmshCall(const std::string& context, Fn&& fn) {
  try {
    return std::forward<Fn>(fn)();
  } catch (const std::string& message) {
    throw std::runtime_error(context + ": " + firstLine(message));
  }
}

}  // namespace remesh6d
