#include "cad/GmshSession.hpp"

#include <gmsh.h>

#include <atomic>

namespace remesh6d {

namespace {
std::atomic<bool> sessionAlive{false};
}

GmshSession::GmshSession(int verbosity) {
  if (sessionAlive.exchange(true))
    throw std::logic_error("GmshSession: Gmsh is already initialized");
  // No argv and no gmshrc: the user's Gmsh configuration must not change our output.
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", verbosity > 0 ? 1 : 0);
  gmsh::option::setNumber("General.Verbosity", verbosity <= 0   ? 0
                                               : verbosity == 1 ? 2
                                               : verbosity == 2 ? 4
                                                                : 99);
  // 2 = throw from the API, so that every failure reaches us as an exception.
  gmsh::option::setNumber("General.AbortOnError", 2);
}

GmshSession::~GmshSession() {
  try {
    gmsh::finalize();
  } catch (...) {
    // A destructor must not throw; finalize failing leaves nothing to clean up.
  }
  sessionAlive = false;
}

bool GmshSession::active() {
  return sessionAlive;
}

std::mutex& gmshFailingCallMutex() {
  static std::mutex m;
  return m;
}

std::string firstLine(const std::string& message) {
  std::string line = message.substr(0, message.find('\n'));
  const auto begin = line.find_first_not_of(" \t\r");
  const auto end = line.find_last_not_of(" \t\r");
  return begin == std::string::npos ? std::string("unknown Gmsh error")
                                    : line.substr(begin, end - begin + 1);
}

}  // namespace remesh6d
