#include "cad/TemporaryOutput.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace remesh6d {

namespace fs = std::filesystem;

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

TemporaryOutput::TemporaryOutput(const std::string& destination) : destination_(destination) {
  const fs::path dest(destination);
  if (dest.filename().empty()) throw std::runtime_error("'" + destination + "': not a file name");
  const fs::path folder = dest.has_parent_path() ? dest.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw std::runtime_error("'" + destination + "': folder '" + folder.string() +
                             "' does not exist");
  // pid + counter: two runs, or two writes of one run, never share a temporary.
  static std::atomic<int> counter{0};
  const std::string unique = std::to_string(::getpid()) + "-" + std::to_string(counter++);
  temporary_ =
      (folder / ("." + dest.stem().string() + ".part-" + unique + dest.extension().string()))
          .string();
}

TemporaryOutput::~TemporaryOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temporary_, ec);
  }
}

void TemporaryOutput::commit() {
  std::error_code ec;
  if (!fs::exists(temporary_, ec))
    throw std::runtime_error("'" + destination_ + "': nothing was written");
  fs::rename(temporary_, destination_, ec);
  if (ec)
    throw std::runtime_error("'" + destination_ + "': cannot rename the output: " + ec.message());
  committed_ = true;
}

}  // namespace remesh6d
