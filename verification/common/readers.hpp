#pragma once
// Readers of the files the cases compare: JSON (summaries, resolved scenes, case lists), CSV
// columns (reference data) and the ASCII VTK XML files `lbdem run` writes (particles_*.vtp,
// bonds_*.vtp). Written once here so that no test carries its own parser.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lbdem::verify {

/// The JSON document in `path` (throws when the file is missing or not JSON).
nlohmann::json read_json(const std::string& path);

/// Columns of a whitespace- or comma-separated CSV file ('#' comments and a non-numeric header
/// line are skipped).
std::vector<std::vector<double>> read_csv_columns(const std::string& path);

/// Columns of a comma-separated CSV file with a header line, by name (monitors.csv, the
/// ensemble.csv of ci/ensemble.py); a cell that is not a number reads as NaN.
std::map<std::string, std::vector<double>> read_csv_named(const std::string& path);

/// The values of the DataArray `name` in an ASCII VTK XML file (throws when the file or the
/// array is missing).
std::vector<double> read_vtk_array(const std::string& path, const std::string& name);
/// Sum of the values of the DataArray `name` in an ASCII VTK XML file.
double sum_vtk_array(const std::string& path, const std::string& name);

/// The last snapshot of a kind ("particles_", "bonds_") in an output folder (the names carry the
/// step, zero-padded); empty when there is none.
std::string last_snapshot(const std::string& dir, const std::string& kind);

}  // namespace lbdem::verify
