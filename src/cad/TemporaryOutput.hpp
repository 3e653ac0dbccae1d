// Output written to a temporary file next to its destination, renamed over it only
// on success: a failed run never leaves a partial or stale-looking file behind.
#pragma once

#include <string>

namespace remesh6d {

class TemporaryOutput {
 public:
  // The temporary name keeps the destination's extension, since Gmsh chooses the
  // format by extension. Throws std::runtime_error when the folder does not exist.
  explicit TemporaryOutput(const std::string& destination);
  ~TemporaryOutput();  // removes the temporary file unless commit() succeeded
  TemporaryOutput(const TemporaryOutput&) = delete;
  TemporaryOutput& operator=(const TemporaryOutput&) = delete;

  const std::string& path() const { return temporary_; }
  // Renames the temporary file to the destination (atomic on one file system).
  void commit();

 private:
  std::string destination_;
  std::string temporary_;
  bool committed_ = false;
};

// Lower-case extension with its dot (".msh"), empty when there is none.
std::string lowerExtension(const std::string& path);

}  // namespace remesh6d
