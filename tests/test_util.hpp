// Helpers shared by the test files: the message of an expected SceneError, and a run of the dem
// binary with its exit status and combined output.
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "scene.hpp"

namespace dem::test {

/// The message of the exception E (dem::SceneError unless named) that f() throws; a test failure
/// when it throws anything else or nothing.
template <class E = dem::SceneError, class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than the expected exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "the expected exception was not thrown";
  return "";
}

struct CmdResult {
  int rc;
  std::string output;
};

/// Run `DEM_BINARY args` (unpinned, passive OpenMP threads), stdout and stderr into `log`.
inline CmdResult runDem(const std::string& args, const std::string& log) {
  const std::string cmd =
      std::string("OMP_PROC_BIND=false OMP_WAIT_POLICY=passive ") + DEM_BINARY + " " + args + " > " + log + " 2>&1";
  const int st = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WEXITSTATUS(st), ss.str()};
}

}  // namespace dem::test
