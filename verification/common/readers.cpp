#include "readers.hpp"

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lbdem::verify {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("missing " + path);
  return nlohmann::json::parse(in);
}

std::vector<std::vector<double>> read_csv_columns(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("missing " + path);
  std::vector<std::vector<double>> cols;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    std::istringstream ls(line);
    std::vector<double> row;
    std::string tok;
    bool numeric = true;
    while (ls >> tok) {
      try {
        size_t used = 0;
        row.push_back(std::stod(tok, &used));
        if (used != tok.size()) numeric = false;
      } catch (...) {
        numeric = false;
      }
    }
    if (!numeric || row.empty()) continue;  // header
    if (cols.empty()) cols.resize(row.size());
    for (size_t i = 0; i < row.size() && i < cols.size(); ++i) cols[i].push_back(row[i]);
  }
  return cols;
}

std::map<std::string, std::vector<double>> read_csv_named(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("missing " + path);
  auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) out.push_back(cell);
    return out;
  };
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty");
  const std::vector<std::string> header = cells(line);
  std::vector<std::vector<double>> cols(header.size());
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto row = cells(line);
    for (std::size_t k = 0; k < header.size(); ++k) {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (k < row.size()) {
        try {
          std::size_t used = 0;
          v = std::stod(row[k], &used);
        } catch (...) {
        }
      }
      cols[k].push_back(v);
    }
  }
  std::map<std::string, std::vector<double>> named;
  for (std::size_t k = 0; k < header.size(); ++k) named[header[k]] = std::move(cols[k]);
  return named;
}

std::vector<double> read_vtk_array(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("missing " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const auto at = text.find("Name=\"" + name + "\"");
  if (at == std::string::npos) throw std::runtime_error(path + ": no DataArray " + name);
  const auto begin = text.find('>', at) + 1;
  const auto end = text.find("</DataArray>", begin);
  std::istringstream values(text.substr(begin, end - begin));
  std::vector<double> out;
  for (double v; values >> v;) out.push_back(v);
  return out;
}

double sum_vtk_array(const std::string& path, const std::string& name) {
  double sum = 0;
  for (const double v : read_vtk_array(path, name)) sum += v;
  return sum;
}

std::string last_snapshot(const std::string& dir, const std::string& kind) {
  std::string best;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(kind, 0) == 0 && n.size() > 4 && n.substr(n.size() - 4) == ".vtp" && n > best) best = n;
  }
  return best.empty() ? best : dir + "/" + best;
}

}  // namespace lbdem::verify
