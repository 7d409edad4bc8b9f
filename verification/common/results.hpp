#pragma once
// Measured figures of a verification case, written to $LBDEM_RESULTS_DIR/<case>.json (and
// series to $LBDEM_RESULTS_DIR/<case>/<name>.csv) for ci/report.py, which renders
// report/REPORT.md: per case a table (quantity, measured, reference, tolerance, pass) and the
// PNGs that verification/<case>/plot.py draws from the series.
//
// The JSON is rewritten (atomically) after every record, so a case killed half-way still
// reports what it measured; several test programs may contribute to one case.
#include <string>
#include <vector>

#include "reference.hpp"

namespace lbdem::verify {

class Results {
 public:
  /// The per-process results of a case (created on first use, merged with the file on disk).
  static Results& of(const std::string& case_name);

  /// Record one figure. `reference` may be NaN when the tolerance is a bound (max/min).
  void record(const std::string& quantity, double measured, double reference, const std::string& tolerance,
              bool pass, const std::string& unit = "", const std::string& note = "");
  /// Record a figure with no pass/fail meaning (reported for information).
  void inform(const std::string& quantity, double measured, const std::string& unit = "",
              const std::string& note = "");
  /// Check `measured` against reference value `ref_name` (NaN if absent) with tolerance `tol_name`,
  /// record it and return whether it passes.
  bool check(const Reference& ref, const std::string& quantity, double measured, const std::string& tol_name,
             const std::string& ref_name = "", const std::string& unit = "");
  /// Check against an explicit reference value computed by the test (e.g. an analytic formula).
  bool check_against(const Reference& ref, const std::string& quantity, double measured, double reference,
                     const std::string& tol_name, const std::string& unit = "");
  /// Compare like check_against, but record the row as informative: the comparison is shown
  /// (with "not asserted" and the tolerance's reason) and not counted as a pass or a failure.
  /// For a reference claim that a tier reports but does not assert (e.g. a known, explained
  /// disagreement that a slower tier asserts).
  bool compare(const Reference& ref, const std::string& quantity, double measured, double reference,
               const std::string& tol_name, const std::string& unit = "");
  /// Write a CSV series (header names, column-major data) to <case>/<name>.csv.
  void series(const std::string& name, const std::vector<std::string>& header,
              const std::vector<std::vector<double>>& columns);

  static std::string results_dir();

 private:
  explicit Results(std::string case_name);
  void flush() const;
  std::string case_;
  struct Row {
    std::string quantity, unit, tolerance, note;
    double measured, reference;
    bool pass, informative;
  };
  std::vector<Row> rows_;
};

}  // namespace lbdem::verify
