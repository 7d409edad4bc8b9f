#pragma once
// Measured figures of a verification case, written to $LBDEM_RESULTS_DIR/<case>.json (and
// series to $LBDEM_RESULTS_DIR/<case>/<name>.csv) for ci/report.py, which renders
// report/REPORT.md: per case a table (quantity, measured, reference, tolerance, pass) and the
// PNGs that verification/<case>/plot.py draws from the series.
//
// The JSON is rewritten (atomically) after every record, so a case killed half-way still
// reports what it measured; several test programs may contribute to one case.
#include <source_location>
#include <string>
#include <vector>

#include "reference.hpp"

namespace lbdem::verify {

class Results {
 public:
  /// The per-process results of a case (created on first use, merged with the file on disk).
  static Results& of(const std::string& case_name);

  /// Record one figure and assert its pass flag: a row that does not pass is a failure of the
  /// running test (reported at the caller's line). `reference` may be NaN when the tolerance is a
  /// bound (max/min).
  void record(const std::string& quantity, double measured, double reference, const std::string& tolerance,
              bool pass, const std::string& unit = "", const std::string& note = "",
              std::source_location where = std::source_location::current());
  /// Record a figure with no pass/fail meaning (reported for information).
  void inform(const std::string& quantity, double measured, const std::string& unit = "",
              const std::string& note = "");
  /// Record `measured` against the case's reference value `ref_name` (none: NaN, for a bound)
  /// with the case's tolerance `tol_name` (reference-data/<case>/meta.json), and assert it: a
  /// failure names the quantity, the measured and reference values and the tolerance. Recording
  /// and asserting are one call, so a check cannot be left unasserted.
  void expect(const std::string& quantity, double measured, const std::string& tol_name,
              const std::string& ref_name = "", const std::string& unit = "",
              std::source_location where = std::source_location::current());
  /// Like expect, against a reference value computed by the test (e.g. an analytic formula).
  void expect_against(const std::string& quantity, double measured, double reference,
                      const std::string& tol_name, const std::string& unit = "",
                      std::source_location where = std::source_location::current());
  /// Compare like expect_against, but record the row as informative: the comparison is shown
  /// (with "not asserted" and the tolerance's reason) and not counted as a pass or a failure.
  /// For a reference claim that a tier reports but does not assert (e.g. a known, explained
  /// disagreement that a slower tier asserts). Returns whether it would pass.
  bool compare(const std::string& quantity, double measured, double reference, const std::string& tol_name,
               const std::string& unit = "");
  /// Write a CSV series (header names, column-major data) to <case>/<name>.csv.
  void series(const std::string& name, const std::vector<std::string>& header,
              const std::vector<std::vector<double>>& columns);

  static std::string results_dir();
  /// The case's reference values and tolerances (Reference::of of the same case).
  const Reference& reference_data() const { return Reference::of(case_); }

  /// One row of <case>.json.
  struct Row {
    std::string quantity, unit, tolerance, note;
    double measured, reference;
    bool pass, informative;
  };

 private:
  explicit Results(std::string case_name);
  /// Adds or replaces the row of the same quantity and rewrites the JSON.
  void store(const Row& row);
  /// Reports a row that does not pass as a failure of the running test, at the caller's line.
  void fail(const Row& row, const std::string& tol_name, const std::source_location& where) const;
  void flush() const;
  std::string case_;
  std::vector<Row> rows_;
};

}  // namespace lbdem::verify
