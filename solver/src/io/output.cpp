#include "lbdem/io/output.hpp"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "lbdem/core/archive.hpp"

namespace lbdem::io {
namespace fs = std::filesystem;

void write_file_atomically(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw IoError("cannot create the folder " + target.parent_path().string() + ": " + ec.message());
  fs::path tmp = target;
  tmp += ".tmp." + std::to_string(::getpid());
  bool written = false;
  {
    std::ofstream out(tmp, std::ios::binary);
    if (out) {
      write(out);
      out.flush();
      out.close();  // close() writes what is still buffered: a full disk shows here
      written = !out.fail();
    }
  }
  // A failed write leaves no temporary behind, and the previous version of `path` whole.
  if (written) fs::rename(tmp, target, ec);
  if (!written || ec) {
    fs::remove(tmp, ec);
    throw IoError("cannot write " + target.string() + (written ? " (rename failed)" : ""));
  }
}

void write_json_atomically(const std::string& path, const nlohmann::json& j) {
  write_file_atomically(path, j.dump(2) + "\n");
}

CsvSeries::CsvSeries(const std::string& path, std::vector<std::string> columns)
    : path_(path), out_(path, std::ios::binary), columns_(std::move(columns)) {
  if (!out_) throw IoError("cannot write " + path);
  std::string header;
  for (size_t i = 0; i < columns_.size(); ++i) header += (i ? "," : "") + columns_[i];
  append(header + "\n");
}

CsvSeries::CsvSeries(const std::string& path, std::vector<std::string> columns, std::uintmax_t keep_bytes)
    : path_(path), columns_(std::move(columns)) {
  std::string header;
  for (size_t i = 0; i < columns_.size(); ++i) header += (i ? "," : "") + columns_[i];
  std::string first;
  std::ifstream in(path, std::ios::binary);
  std::getline(in, first);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size < keep_bytes || first != header || keep_bytes < header.size() + 1)
    throw CheckpointError(path + " does not hold the rows the checkpoint counts (" +
                          std::to_string(keep_bytes) + " bytes under the header of this scene)");
  fs::resize_file(path, keep_bytes, ec);
  if (ec) throw IoError("cannot cut " + path + " back to the checkpoint: " + ec.message());
  out_.open(path, std::ios::binary | std::ios::app);
  if (!out_) throw IoError("cannot write " + path);
  whole_bytes_ = keep_bytes;
}

void CsvSeries::row(const std::vector<double>& values) {
  std::string line;
  char buf[40];
  for (size_t i = 0; i < values.size(); ++i) {
    line += (i ? "," : "");
    if (!std::isfinite(values[i])) continue;  // an undefined value is an empty cell, never "nan"
    std::snprintf(buf, sizeof buf, "%.10g", values[i]);
    line += buf;
  }
  append(line + "\n");
}

void CsvSeries::append(const std::string& text) {
  out_ << text;
  out_.flush();  // a killed run keeps every complete row
  if (!out_) {
    // Cut the part of the row that reached the disk: the file ends with its last whole row.
    out_.close();
    std::error_code ec;
    fs::resize_file(path_, whole_bytes_, ec);
    throw IoError("cannot write " + path_ + " (the file keeps its rows up to the last whole one)");
  }
  whole_bytes_ += text.size();
}

namespace {
/// The text of a Float32 DataArray, "%.7g" nine to a line: the same text for a field given whole
/// or a row at a time, written out in chunks of about 64 KiB.
class FloatArrayText {
 public:
  explicit FloatArrayText(std::ostream& out) : out_(out) {}
  void add(float v) {
    // std::to_chars with a precision is printf's "%.7g" ([charconv.to.chars]): the same bytes
    // (checked on 2e7 floats, and the coarse sand run's five fluid VTIs are byte-identical), and
    // that run's output timer went from 1.44 to 0.37 s (snprintf: about 3 s a snapshot at the
    // paper's resolution).
    char buf[32];
    const auto end = std::to_chars(buf, buf + sizeof buf, double(v), std::chars_format::general, 7).ptr;
    text_.append(buf, end);
    text_.push_back(++count_ % 9 == 0 ? '\n' : ' ');
    if (text_.size() >= (std::size_t(1) << 16)) flush();
  }
  void finish() {
    text_.push_back('\n');
    flush();
  }

 private:
  void flush() {
    out_.write(text_.data(), std::streamsize(text_.size()));
    text_.clear();
  }
  std::ostream& out_;
  std::string text_;
  std::size_t count_ = 0;
};
void append_values(std::ostringstream& o, const double* v, size_t n) {
  char buf[32];
  for (size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%.10g", v[i]);
    o << buf << ((i + 1) % 6 == 0 ? '\n' : ' ');
  }
  o << "\n";
}
void append_field(std::ostringstream& o, const std::string& name, int components,
                  const std::vector<double>& values) {
  const int out_comp = components == 2 ? 3 : components;  // VTK vectors have 3 components
  o << "<DataArray type=\"Float64\" Name=\"" << name
    << "\" NumberOfComponents=\"" << out_comp << "\" format=\"ascii\">\n";
  if (components == 2) {
    std::vector<double> v3;
    v3.reserve(values.size() / 2 * 3);
    for (size_t i = 0; i + 1 < values.size(); i += 2) {
      v3.push_back(values[i]);
      v3.push_back(values[i + 1]);
      v3.push_back(0.0);
    }
    append_values(o, v3.data(), v3.size());
  } else {
    append_values(o, values.data(), values.size());
  }
  o << "</DataArray>\n";
}
}  // namespace

void write_vti(const std::string& path, int nx, int ny, double dx, const std::vector<LatticeRowField>& fields) {
  write_file_atomically(path, [&](std::ostream& o) {
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      << "<ImageData WholeExtent=\"0 " << nx - 1 << " 0 " << ny - 1 << " 0 0\" Origin=\"" << 0.5 * dx << " "
      << 0.5 * dx << " 0\" Spacing=\"" << dx << " " << dx << " " << dx << "\">\n"
      << "<Piece Extent=\"0 " << nx - 1 << " 0 " << ny - 1 << " 0 0\">\n<PointData>\n";
    std::vector<float> row;
    for (const auto& f : fields) {
      // VTK vectors have 3 components: a 2-component field is written with a zero third.
      o << "<DataArray type=\"Float32\" Name=\"" << f.name << "\" NumberOfComponents=\""
        << (f.components == 2 ? 3 : f.components) << "\" format=\"ascii\">\n";
      row.resize(std::size_t(nx) * std::size_t(f.components));
      FloatArrayText text(o);
      for (int y = 0; y < ny; ++y) {
        f.row(y, row.data());
        for (int x = 0; x < nx; ++x) {
          for (int c = 0; c < f.components; ++c) text.add(row[std::size_t(x) * std::size_t(f.components) + c]);
          if (f.components == 2) text.add(0.0f);
        }
      }
      text.finish();
      o << "</DataArray>\n";
    }
    o << "</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
  });
}

void write_vtp_points(const std::string& path, const std::vector<double>& xy,
                      const std::vector<PointField>& fields) {
  const size_t n = xy.size() / 2;
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
    << "<PolyData>\n<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n << "\">\n<Points>\n";
  append_field(o, "points", 2, xy);
  o << "</Points>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << i << ((i + 1) % 16 ? ' ' : '\n');
  o << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << i + 1 << ((i + 1) % 16 ? ' ' : '\n');
  o << "\n</DataArray>\n</Verts>\n<PointData>\n";
  for (const auto& f : fields) append_field(o, f.name, f.components, f.values);
  o << "</PointData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_file_atomically(path, o.str());
}

void write_vtp_lines(const std::string& path, const std::vector<double>& xy,
                     const std::vector<std::pair<int, int>>& lines,
                     const std::vector<PointField>& cell_fields) {
  const size_t n = xy.size() / 2;
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
    << "<PolyData>\n<Piece NumberOfPoints=\"" << n << "\" NumberOfLines=\"" << lines.size()
    << "\">\n<Points>\n";
  append_field(o, "points", 2, xy);
  o << "</Points>\n<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& [a, b] : lines) o << a << ' ' << b << '\n';
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (size_t i = 0; i < lines.size(); ++i) o << 2 * (i + 1) << ((i + 1) % 16 ? ' ' : '\n');
  o << "\n</DataArray>\n</Lines>\n<CellData>\n";
  for (const auto& f : cell_fields) append_field(o, f.name, f.components, f.values);
  o << "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_file_atomically(path, o.str());
}

void PvdIndex::restore(Entries entries) {
  entries_ = std::move(entries);
  if (!entries_.empty()) return write();
  std::error_code ec;
  fs::remove(path_, ec);
}

void PvdIndex::add(double time, const std::string& file) {
  entries_.emplace_back(time, file);
  write();
}

void PvdIndex::write() const {
  std::ostringstream o;
  o.precision(10);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
  for (const auto& [t, f] : entries_) o << "<DataSet timestep=\"" << t << "\" file=\"" << f << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  write_file_atomically(path_, o.str());
}

}  // namespace lbdem::io
