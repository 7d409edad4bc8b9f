#pragma once
// Output files: every file is written to a temporary name and renamed into place, so a killed
// run leaves each finished file whole (SPEC.md §6). VTK XML in ASCII (portable, no base64),
// readable by ParaView: VTI for lattice fields, VTP for discs and bonds, PVD as the time index.
#include <cstdint>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lbdem::io {

/// A write that did not complete (disk full, read-only folder, a file where a folder should
/// be): `lbdem run` stops with exit code 1, "I/O failure" (README, exit codes).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `text` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomically(const std::string& path, const std::string& text);
/// The same with the text streamed by `write(out)` (large files: no copy of the whole text).
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);
void write_json_atomically(const std::string& path, const nlohmann::json& j);

/// A CSV time series that grows row by row; each row is flushed, and the header states units.
/// A row that cannot be written whole is cut off again (the file keeps its whole rows) and
/// throws IoError. A non-finite value is written as an empty cell.
class CsvSeries {
 public:
  CsvSeries() = default;
  CsvSeries(const std::string& path, std::vector<std::string> columns);
  /// Continues an existing series (a restart, io/checkpoint.hpp): cuts the file back to its
  /// first `keep_bytes` bytes (the rows written up to the checkpoint) and appends after them.
  /// Throws CheckpointError when the file is shorter or its header names other columns.
  CsvSeries(const std::string& path, std::vector<std::string> columns, std::uintmax_t keep_bytes);
  void row(const std::vector<double>& values);
  bool open() const { return out_.is_open(); }
  /// Bytes of the file up to its last whole row.
  std::uintmax_t whole_bytes() const { return whole_bytes_; }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void append(const std::string& text);
  std::string path_;
  std::ofstream out_;
  std::uintmax_t whole_bytes_ = 0;  // size of the file up to its last whole row
  std::vector<std::string> columns_;
};

/// A field on the lattice produced a row at a time: row(y, out) writes the nx × components values
/// of row y to out (components interleaved). The writer never holds more than a row of it.
struct LatticeRowField {
  std::string name;
  int components = 1;
  std::function<void(int y, float* out)> row;
};

/// ImageData (.vti) with cell spacing dx and origin at the first node centre, streamed row by row
/// (scalar: 1 component, vector: 2, stored as 3 for VTK): at the paper's resolution the text of a
/// snapshot is 60 MB, which the former whole-text writer held twice (its buffer and the string),
/// beside whole-lattice copies of the fields.
void write_vti(const std::string& path, int nx, int ny, double dx, const std::vector<LatticeRowField>& fields);

struct PointField {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

/// PolyData (.vtp) of points (discs: use a "radius" field and ParaView's Glyph filter).
void write_vtp_points(const std::string& path, const std::vector<double>& xy,
                      const std::vector<PointField>& fields);
/// PolyData (.vtp) of line segments (bonds) between point pairs.
void write_vtp_lines(const std::string& path, const std::vector<double>& xy,
                     const std::vector<std::pair<int, int>>& lines,
                     const std::vector<PointField>& cell_fields);

/// A ParaView collection (.pvd) listing (time, file) pairs; rewritten atomically on each add.
class PvdIndex {
 public:
  PvdIndex() = default;
  explicit PvdIndex(std::string path) : path_(std::move(path)) {}
  void add(double time, const std::string& file);
  bool empty() const { return entries_.empty(); }
  using Entries = std::vector<std::pair<double, std::string>>;
  const Entries& entries() const { return entries_; }
  /// A restart: the entries up to the checkpoint; the file is rewritten with them (removed when
  /// there are none), dropping what a run killed after the checkpoint had listed.
  void restore(Entries entries);

 private:
  void write() const;
  std::string path_;
  Entries entries_;
};

}  // namespace lbdem::io
