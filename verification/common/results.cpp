#include "results.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace lbdem::verify {
namespace fs = std::filesystem;

namespace {
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}
/// A figure in a failure message, to the digits the JSON keeps.
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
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

namespace {
std::vector<Results::Row> read_rows(const fs::path& path) {
  std::vector<Results::Row> rows;
  std::ifstream in(path);
  if (!in) return rows;
  try {
    auto j = nlohmann::json::parse(in);
    for (const auto& r : j.at("rows"))
      rows.push_back({r.value("quantity", ""), r.value("unit", ""), r.value("tolerance", ""),
                      r.value("note", ""), from_json(r["measured"]), from_json(r["reference"]),
                      r.value("pass", false), r.value("informative", false)});
  } catch (...) {
    rows.clear();
  }
  return rows;
}

/// An exclusive lock on `<path>.lock` for the lifetime of the object: ctest runs the tests of
/// one case (coupling_schemes and its drag sweeps, say) as parallel processes that all write
/// <case>.json.
class FileLock {
 public:
  explicit FileLock(const fs::path& path) {
    fs::create_directories(path.parent_path());
    fd_ = ::open((path.string() + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);
  }
  ~FileLock() {
    if (fd_ < 0) return;
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};
}  // namespace

// rows_ holds only the rows this process stored: flush() merges them into the file's rows, so the
// rows of earlier runs and of other processes stay, and no stale copy of another process's row
// is written back over its newer value.
Results::Results(std::string case_name) : case_(std::move(case_name)) {}

void Results::store(const Row& row) {
  bool replaced = false;
  for (auto& r : rows_)
    if (r.quantity == row.quantity) {
      r = row;
      replaced = true;
    }
  if (!replaced) rows_.push_back(row);
  flush();
}

void Results::record(const std::string& quantity, double measured, double reference,
                     const std::string& tolerance, bool pass, const std::string& unit,
                     const std::string& note, std::source_location where) {
  const Row row{quantity, unit, tolerance, note, measured, reference, pass, false};
  store(row);
  if (!pass) fail(row, "", where);
}

void Results::fail(const Row& row, const std::string& tol_name, const std::source_location& where) const {
  ADD_FAILURE_AT(where.file_name(), static_cast<int>(where.line()))
      << case_ << ": " << row.quantity << ": measured " << number(row.measured) << ", reference "
      << number(row.reference) << ", tolerance " << row.tolerance
      << (tol_name.empty() ? "" : " (" + tol_name + ")") << (row.note.empty() ? "" : ": " + row.note);
}

void Results::inform(const std::string& quantity, double measured, const std::string& unit,
                     const std::string& note) {
  store({quantity, unit, "", note, measured, std::numeric_limits<double>::quiet_NaN(), true, true});
}

void Results::expect(const std::string& quantity, double measured, const std::string& tol_name,
                     const std::string& ref_name, const std::string& unit, std::source_location where) {
  const double reference =
      ref_name.empty() ? std::numeric_limits<double>::quiet_NaN() : reference_data().value(ref_name);
  expect_against(quantity, measured, reference, tol_name, unit, where);
}

void Results::expect_against(const std::string& quantity, double measured, double reference,
                             const std::string& tol_name, const std::string& unit,
                             std::source_location where) {
  const Tolerance& tol = reference_data().tolerance(tol_name);
  const Row row{
      quantity, unit, tol.describe(), tol.reason, measured, reference, tol.accepts(measured, reference),
      false};
  store(row);
  if (!row.pass) fail(row, tol_name, where);
}

bool Results::compare(const std::string& quantity, double measured, double reference,
                      const std::string& tol_name, const std::string& unit) {
  const Tolerance& tol = reference_data().tolerance(tol_name);
  const bool pass = tol.accepts(measured, reference);
  store({quantity, unit, tol.describe(), "not asserted in this tier: " + tol.reason, measured, reference,
         pass, true});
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
  // Under the case's lock: the rows on disk (other processes of the same case wrote some since
  // this one read the file), each replaced by this process's row of the same quantity, then
  // this process's new rows. Without it, parallel tests of one case dropped each other's rows.
  const fs::path path = fs::path(results_dir()) / (case_ + ".json");
  const FileLock lock(path);
  std::vector<Row> rows = read_rows(path);
  for (const auto& mine : rows_) {
    bool replaced = false;
    for (auto& r : rows)
      if (r.quantity == mine.quantity) r = mine, replaced = true;
    if (!replaced) rows.push_back(mine);
  }
  nlohmann::json j;
  j["case"] = case_;
  j["rows"] = nlohmann::json::array();
  for (const auto& r : rows)
    j["rows"].push_back({{"quantity", r.quantity},
                         {"measured", finite_or_null(r.measured)},
                         {"reference", finite_or_null(r.reference)},
                         {"tolerance", r.tolerance},
                         {"pass", r.pass},
                         {"informative", r.informative},
                         {"unit", r.unit},
                         {"note", r.note}});
  write_atomically(path, j.dump(2));
}

}  // namespace lbdem::verify
