#pragma once
// Errors with the exit codes of the reliability contract (SPEC.md §6):
//   exit 2 — bad input: the message names the JSON path and the rule broken;
//   exit 3 — numerical failure: the message names the step, the place and the quantity.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace lbdem {

enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitNumerical = 3 };

/// A scene (or command-line override) violates a rule. `path` is a JSON pointer-like path
/// such as "/fluid/viscosity"; `rule` says what was expected.
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string path, std::string rule)
      : std::runtime_error(path + ": " + rule), path_(std::move(path)), rule_(std::move(rule)) {}
  const std::string& path() const { return path_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string path_;
  std::string rule_;
};

/// The simulation left its validity domain: non-finite or negative density, Mach above its
/// bound, DEM overlap beyond a fraction of the radius, ...
class NumericalError : public std::runtime_error {
 public:
  NumericalError(std::int64_t step, std::string place, std::string quantity)
      : std::runtime_error("numerical failure at step " + std::to_string(step) + ", " + place + ": " +
                           quantity),
        step_(step),
        place_(std::move(place)),
        quantity_(std::move(quantity)) {}
  std::int64_t step() const { return step_; }
  const std::string& place() const { return place_; }
  const std::string& quantity() const { return quantity_; }

 private:
  std::int64_t step_;
  std::string place_;
  std::string quantity_;
};

}  // namespace lbdem
