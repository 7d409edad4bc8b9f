#include "results.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

namespace lbdem::verify {
namespace fs = std::filesystem;

namespace {
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}
double from_json(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}
void write_atomically(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
  }
  fs::rename(tmp, path);
}
}  // namespace

std::string Results::results_dir() {
  const char* env = std::getenv("LBDEM_RESULTS_DIR");
  return env ? std::string(env) : std::string("results");
}

Results& Results::of(const std::string& case_name) {
  static std::map<std::string, std::unique_ptr<Results>> all;
  auto& slot = all[case_name];
  if (!slot) slot.reset(new Results(case_name));
  return *slot;
}

Results::Results(std::string case_name) : case_(std::move(case_name)) {
  std::ifstream in(fs::path(results_dir()) / (case_ + ".json"));
  if (!in) return;
  try {
    auto j = nlohmann::json::parse(in);
    for (const auto& r : j.at("rows"))
      rows_.push_back({r.value("quantity", ""), r.value("unit", ""), r.value("tolerance", ""),
                       r.value("note", ""), from_json(r["measured"]), from_json(r["reference"]),
                       r.value("pass", false), r.value("informative", false)});
  } catch (...) {
    rows_.clear();
  }
}

void Results::record(const std::string& quantity, double measured, double reference,
                     const std::string& tolerance, bool pass, const std::string& unit,
                     const std::string& note) {
  Row row{quantity, unit, tolerance, note, measured, reference, pass, false};
  bool replaced = false;
  for (auto& r : rows_)
    if (r.quantity == quantity) {
      r = row;
      replaced = true;
    }
  if (!replaced) rows_.push_back(row);
  flush();
}

void Results::inform(const std::string& quantity, double measured, const std::string& unit,
                     const std::string& note) {
  record(quantity, measured, std::numeric_limits<double>::quiet_NaN(), "", true, unit, note);
  rows_.back().informative = true;
  for (auto& r : rows_)
    if (r.quantity == quantity) r.informative = true;
  flush();
}

bool Results::check(const Reference& ref, const std::string& quantity, double measured,
                    const std::string& tol_name, const std::string& ref_name, const std::string& unit) {
  double reference = std::numeric_limits<double>::quiet_NaN();
  if (!ref_name.empty()) reference = ref.value(ref_name);
  return check_against(ref, quantity, measured, reference, tol_name, unit);
}

bool Results::check_against(const Reference& ref, const std::string& quantity, double measured,
                            double reference, const std::string& tol_name, const std::string& unit) {
  const Tolerance& tol = ref.tolerance(tol_name);
  bool pass = tol.accepts(measured, reference);
  record(quantity, measured, reference, tol.describe(), pass, unit, tol.reason);
  return pass;
}

bool Results::compare(const Reference& ref, const std::string& quantity, double measured, double reference,
                      const std::string& tol_name, const std::string& unit) {
  const Tolerance& tol = ref.tolerance(tol_name);
  const bool pass = tol.accepts(measured, reference);
  record(quantity, measured, reference, tol.describe(), pass, unit, "not asserted in this tier: " + tol.reason);
  for (auto& r : rows_)
    if (r.quantity == quantity) r.informative = true;
  flush();
  return pass;
}

void Results::series(const std::string& name, const std::vector<std::string>& header,
                     const std::vector<std::vector<double>>& columns) {
  std::string text;
  for (size_t i = 0; i < header.size(); ++i) text += (i ? "," : "") + header[i];
  text += "\n";
  size_t n = 0;
  for (const auto& c : columns) n = std::max(n, c.size());
  char buf[64];
  for (size_t k = 0; k < n; ++k) {
    for (size_t i = 0; i < columns.size(); ++i) {
      if (i) text += ",";
      if (k < columns[i].size()) {
        std::snprintf(buf, sizeof buf, "%.17g", columns[i][k]);
        text += buf;
      }
    }
    text += "\n";
  }
  write_atomically(fs::path(results_dir()) / case_ / (name + ".csv"), text);
}

void Results::flush() const {
  nlohmann::json j;
  j["case"] = case_;
  j["rows"] = nlohmann::json::array();
  for (const auto& r : rows_)
    j["rows"].push_back({{"quantity", r.quantity},
                         {"measured", finite_or_null(r.measured)},
                         {"reference", finite_or_null(r.reference)},
                         {"tolerance", r.tolerance},
                         {"pass", r.pass},
                         {"informative", r.informative},
                         {"unit", r.unit},
                         {"note", r.note}});
  write_atomically(fs::path(results_dir()) / (case_ + ".json"), j.dump(2));
}

}  // namespace lbdem::verify
