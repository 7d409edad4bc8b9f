// The incremental rebuild of the fluid's geometry (lattice/geometry.hpp): after a few nodes
// changed between fluid and solid (a body of the coupling moved, SPEC.md §1.4), only the runs
// of their rows and the links of the nodes next to them are derived again; the rest of the
// lists is copied. The result is the full rebuild's element for element (same order: rows in
// turn, links by fluid node then direction), which a test checks over a moving packing.
#include <algorithm>
#include <vector>

#include "lbdem/lattice/geometry.hpp"

namespace lbdem::lbm {

namespace {

/// A list indexed by row (runs or links, with row_index[y] .. row_index[y + 1] the entries of
/// row y) built again row by row: the previous list moves to `old`, and `row(y, begin, end)`
/// appends row y's new entries given where its old ones are in `old`.
template <class T, class Row>
void rebuild_rows(std::vector<T>& list, std::vector<int>& row_index, std::vector<T>& old,
                  std::vector<int>& old_index, int ny, Row&& row) {
  old.swap(list);
  old_index.swap(row_index);
  list.clear();
  row_index.resize(std::size_t(ny) + 1);
  for (int y = 0; y < ny; ++y) {
    row_index[std::size_t(y)] = int(list.size());
    row(y, std::size_t(old_index[std::size_t(y)]), std::size_t(old_index[std::size_t(y) + 1]));
  }
  row_index[std::size_t(ny)] = int(list.size());
}

}  // namespace

void Geometry::update() {
  // One record per node, the first (its flag before the first change).
  std::stable_sort(changes.begin(), changes.end(),
                   [](const Change& a, const Change& b) { return a.node < b.node; });
  rows_.clear();
  nodes_.clear();
  const auto w = std::uint32_t(nx);
  for (std::size_t c = 0; c < changes.size(); ++c) {
    if (c > 0 && changes[c].node == changes[c - 1].node) continue;
    const int x = int(changes[c].node % w), y = int(changes[c].node / w);
    const bool was = changes[c].before == kFluid || changes[c].before == kZouHe;
    if (was != fluid_like(x, y)) was ? --fluid_nodes : ++fluid_nodes;
    rows_.push_back(y);
    // A flag enters the links of its own node and of its eight neighbours (across a periodic
    // side too, where bodies are seen across it).
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int xx = x + dx, yy = y + dy;
        wrap_across(xx, yy);
        if (inside(xx, yy)) nodes_.push_back(std::uint32_t(xx) + w * std::uint32_t(yy));
      }
  }
  std::sort(nodes_.begin(), nodes_.end());
  nodes_.erase(std::unique(nodes_.begin(), nodes_.end()), nodes_.end());
  // rows_ is sorted already (the records are by node, so by row).
  rows_.erase(std::unique(rows_.begin(), rows_.end()), rows_.end());

  // Runs: the changed rows scanned again, the others copied.
  std::size_t r = 0;
  rebuild_rows(runs, row_runs, old_runs_, old_row_runs_, ny, [&](int y, std::size_t j, std::size_t end) {
    if (r < rows_.size() && rows_[r] == y) {
      add_row_runs(y);
      ++r;
    } else {
      runs.insert(runs.end(), old_runs_.begin() + std::ptrdiff_t(j), old_runs_.begin() + std::ptrdiff_t(end));
    }
  });

  // Links: per row, the old links merged with those of the touched nodes derived again. Only a
  // node on the domain's edge has wall links: the walls' list is merged when one is touched.
  merge_links(links, row_links, old_links_, old_row_links_, nodes_, false);
  edge_nodes_.clear();
  for (const std::uint32_t n : nodes_) {
    const auto x = n % w, y = n / w;
    if (x == 0 || y == 0 || x + 1 == w || int(y) + 1 == ny) edge_nodes_.push_back(n);
  }
  if (!edge_nodes_.empty()) {
    merge_links(wall_links, row_wall_links, old_wall_links_, old_row_wall_links_, edge_nodes_, true);
    ++wall_version;
  }
}

void Geometry::merge_links(std::vector<BoundaryLink>& list, std::vector<int>& row_index, std::vector<BoundaryLink>& old,
                           std::vector<int>& old_index, const std::vector<std::uint32_t>& nodes, bool walls) {
  const auto w = std::uint32_t(nx);
  std::size_t k = 0;
  rebuild_rows(list, row_index, old, old_index, ny, [&](int y, std::size_t j, std::size_t end) {
    for (; k < nodes.size() && int(nodes[k] / w) == y; ++k) {
      const int x = int(nodes[k] % w);
      for (; j < end && old[j].x < x; ++j) list.push_back(old[j]);
      for (; j < end && old[j].x == x; ++j) {
      }
      add_node_links(x, y, walls);
    }
    list.insert(list.end(), old.begin() + std::ptrdiff_t(j), old.begin() + std::ptrdiff_t(end));
  });
}

}  // namespace lbdem::lbm
