#pragma once
// Strict reading of a JSON object: every access knows its JSON path, every violation is a
// SceneError naming the path and the rule, and keys nobody read are rejected as unknown.
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "lbdem/core/error.hpp"

namespace lbdem {

/// Numeric range rule for a field.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range any() { return {}; }
  std::string describe() const;
  bool contains(double v) const;
};

class JsonObject {
 public:
  JsonObject(const nlohmann::json& j, std::string path);

  const std::string& path() const { return path_; }
  std::string child_path(const std::string& key) const;
  bool has(const std::string& key) const;

  double number(const std::string& key, Range r = Range::any());
  double number_or(const std::string& key, double fallback, Range r = Range::any());
  std::optional<double> optional_number(const std::string& key, Range r = Range::any());
  long long integer(const std::string& key, long long lo, long long hi);
  long long integer_or(const std::string& key, long long fallback, long long lo, long long hi);
  std::optional<long long> optional_integer(const std::string& key, long long lo, long long hi);
  bool boolean_or(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  /// A string that must be one of `allowed`.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& fallback = "");
  std::array<double, 2> vec2(const std::string& key, Range r = Range::any());
  std::array<double, 2> vec2_or(const std::string& key, std::array<double, 2> fallback,
                                Range r = Range::any());
  JsonObject object(const std::string& key);
  std::optional<JsonObject> optional_object(const std::string& key);
  /// An array of objects (may be absent → empty).
  std::vector<JsonObject> object_array(const std::string& key);
  /// The keys of an object-valued field (for maps such as materials).
  std::vector<std::string> keys() const;
  const nlohmann::json& raw() const { return j_; }
  /// Marks `key` as read without interpreting it.
  void skip(const std::string& key) { used_.insert(key); }
  /// Throws for the first key that was never read ("unknown key").
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& rule) const;

 private:
  const nlohmann::json& field(const std::string& key);
  double checked_number(const nlohmann::json& v, const std::string& key, Range r) const;
  const nlohmann::json& j_;
  std::string path_;
  std::set<std::string> used_;
};

}  // namespace lbdem
