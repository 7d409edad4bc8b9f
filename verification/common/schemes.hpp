#pragma once
// The coupling schemes a verification case runs for (coupling/schemes.hpp registers them).
#include <cstdlib>
#include <string>
#include <vector>

namespace lbdem::verify {

/// Every registered coupling scheme, in the order the cases tabulate them.
inline const std::vector<std::string> kAllSchemes = {"bounce_back_non_shell", "galilean_invariant", "psm",
                                                     "ladd_shell"};

/// $LBDEM_COUPLING_SCHEME (ci/verify.sh --coupling NAME) when set, else `fallback`.
inline std::vector<std::string> schemes_under_test(const std::vector<std::string>& fallback = kAllSchemes) {
  const char* one = std::getenv("LBDEM_COUPLING_SCHEME");
  if (one && *one) return {one};
  return fallback;
}

}  // namespace lbdem::verify
