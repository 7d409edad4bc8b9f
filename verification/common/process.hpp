#pragma once
// Runs the lbdem executable (path from $LBDEM_BINARY, set by CTest) and captures its output.
#include <string>

namespace lbdem::verify {

struct CommandResult {
  int exit_code = -1;  // the process's exit code (128 + signal if it was killed)
  std::string output;  // stdout and stderr, interleaved
};

/// Runs `lbdem <args>` through the shell, stdout and stderr captured together.
CommandResult run_lbdem(const std::string& args);

}  // namespace lbdem::verify
