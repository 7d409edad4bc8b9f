#pragma once
// Structure-of-arrays storage of the nine D2Q9 populations with a one-node halo.
//
// Layout of one direction: rows y = −1 .. ny (halo rows included), each row `stride` values
// long, node x = 0 at column offset kAlign so that every row of interior nodes starts on a
// 64-byte boundary (the kernel writes whole aligned rows with non-temporal stores); x = −1
// and x = nx are the halo columns. All nine arrays are one 64-byte aligned allocation.
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

#include "lbdem/lattice/d2q9.hpp"

namespace lbdem::lbm {

template <class T>
class Populations {
 public:
  static constexpr int kAlign = 64 / static_cast<int>(sizeof(T));  // values per cache line

  Populations(int nx, int ny)
      : nx_(nx), ny_(ny), stride_(round_up(kAlign + nx + 1, kAlign)),
        size_(static_cast<std::size_t>(stride_) * static_cast<std::size_t>(ny + 2)) {
    void* p = std::aligned_alloc(64, d2q9::Q * size_ * sizeof(T));
    if (!p) throw std::bad_alloc();
    data_.reset(static_cast<T*>(p));
  }

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int stride() const { return stride_; }
  /// Values per direction (halo and padding included).
  std::size_t size() const { return size_; }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(stride_) + static_cast<std::size_t>(x + kAlign);
  }
  T* dir(int i) { return data_.get() + static_cast<std::size_t>(i) * size_; }
  const T* dir(int i) const { return data_.get() + static_cast<std::size_t>(i) * size_; }
  T& at(int i, std::size_t n) { return dir(i)[n]; }
  T at(int i, std::size_t n) const { return dir(i)[n]; }

 private:
  static int round_up(int v, int m) { return (v + m - 1) / m * m; }
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  int nx_, ny_, stride_;
  std::size_t size_;
  std::unique_ptr<T[], Free> data_;
};

}  // namespace lbdem::lbm
