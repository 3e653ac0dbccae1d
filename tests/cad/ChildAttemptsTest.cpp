// The tries in child processes that --volume uses for Gmsh's 3D mesher
// (cad/ChildAttempts.hpp): a try that throws or dies is followed by the next
// value, the first that returns wins, and nothing of the failed tries is kept.
#include <doctest/doctest.h>

#include <csignal>
#include <fstream>
#include <stdexcept>

#include "CadTestUtil.hpp"
#include "cad/ChildAttempts.hpp"

using namespace remesh6d;
namespace fs = std::filesystem;

TEST_CASE("child attempts: a throwing try and a crashing one are followed by the next value") {
  int parentCalls = 0;
  const ChildAttempts tried = firstSucceedingChild({1.0, 2.0, 3.0, 4.0}, [&](double v) {
    ++parentCalls;  // in the child: the parent's count must not move
    if (v == 1.0) throw std::runtime_error("boundary recovery failed");
    if (v == 2.0) std::raise(SIGSEGV);
    return "meshed with " + std::to_string(static_cast<int>(v));
  });
  CHECK(parentCalls == 0);
  REQUIRE(tried.succeeded);
  CHECK(tried.value == 3.0);
  CHECK(tried.result == "meshed with 3");
  REQUIRE(tried.failed.size() == 2);
  CHECK(tried.failed[0].value == 1.0);
  CHECK(tried.failed[0].reason == "boundary recovery failed");
  CHECK(tried.failed[1].value == 2.0);
  CHECK(tried.failed[1].reason.find("signal " + std::to_string(SIGSEGV)) != std::string::npos);
}

TEST_CASE("child attempts: every try failing is reported, each with its reason") {
  const ChildAttempts tried = firstSucceedingChild({1.0, 2.0}, [](double v) -> std::string {
    throw std::runtime_error("no tetrahedra at " + std::to_string(static_cast<int>(v)));
  });
  CHECK_FALSE(tried.succeeded);
  REQUIRE(tried.failed.size() == 2);
  CHECK(tried.failed[1].reason == "no tetrahedra at 2");
}

TEST_CASE("child attempts: a final failure stops the tries; files the winner writes stay") {
  const fs::path dir = test::scratchDir("child_attempts");
  const fs::path file = dir / "written.txt";
  int tries = 0;
  CHECK_THROWS_WITH_AS(firstSucceedingChild({1.0, 2.0},
                                            [&](double) -> std::string {
                                              throw FinalAttemptFailure("cannot write 'x.msh'");
                                            }),
                       "cannot write 'x.msh'", std::runtime_error);
  const ChildAttempts tried = firstSucceedingChild({5.0}, [&](double v) {
    ++tries;
    std::ofstream(file) << v;
    return std::string("ok");
  });
  CHECK(tried.succeeded);
  CHECK(tries == 0);
  std::ifstream in(file);
  double written = 0;
  in >> written;
  CHECK(written == 5.0);
}
