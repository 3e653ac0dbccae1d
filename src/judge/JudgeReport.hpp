// The judge's figures as JSON (for scripts/compare and a remesh run's --report)
// and as a terminal summary.
#pragma once

#include <ostream>
#include <string>

#include "judge/MeshJudge.hpp"

namespace remesh6d {

// One JSON object; `indent` spaces before every inner line, so the object can be
// embedded as a value in a larger report.
std::string judgeJson(const JudgeFigures& f, const std::string& mesh, int indent = 0);

// Writes judgeJson to `path` through a temporary file (no half-written report);
// throws std::runtime_error naming the path when it cannot be written.
void writeJudgeJson(const std::string& path, const JudgeFigures& f, const std::string& mesh);

void printJudgeSummary(std::ostream& out, const JudgeFigures& f, const std::string& mesh);

}  // namespace remesh6d
