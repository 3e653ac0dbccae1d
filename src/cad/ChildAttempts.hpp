// Tries a step that can fail for good in its own process, in a forked child per
// try, one value after another until one succeeds. Gmsh 4.8.4's 3D mesher is such
// a step: its boundary recovery fails or crashes on some perturbations of our
// exactly coplanar points and not on others, and a failed generate(3) leaves its
// mesh lock set, so the same process cannot try again. What the successful child
// wrote to files stays; what it changed in memory is lost with it, so it reports
// back a line of text.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace remesh6d {

// Thrown by an attempt for a failure that another value would not mend (the
// output cannot be written): no further child is tried.
class FinalAttemptFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ChildAttempts {
  struct Failure {
    double value = 0.0;
    std::string reason;  // the attempt's exception, or how the child died
  };
  bool succeeded = false;
  double value = 0.0;           // the value that succeeded
  std::string result;           // what the successful attempt returned
  std::vector<Failure> failed;  // in the order tried
};

// Runs attempt(value) in a child process for each of `values` in turn, until
// one returns; a child that throws, exits or is killed by a signal is a failed
// try. The parent does not run `attempt` itself. A FinalAttemptFailure ends the
// tries; it is rethrown in the parent as std::runtime_error with its message.
ChildAttempts firstSucceedingChild(const std::vector<double>& values,
                                   const std::function<std::string(double)>& attempt);

}  // namespace remesh6d
