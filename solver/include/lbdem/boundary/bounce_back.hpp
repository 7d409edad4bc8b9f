#pragma once
// Halfway bounce-back with the moving-wall term, eq. (16) (Ladd 1994), on the fluid's
// boundary-link list (lattice/geometry.hpp): for the link x_f → x_f + e_α,
//   f_ᾱ(x_f, t+1) = f̃_α(x_f, t) − 2 w_α ρ (e_α·u_w)/c_s²,
// ρ the local density of x_f (which conserves mass exactly for a tangentially moving wall), u_w
// the wall velocity at the link. The value goes into the solid node's ᾱ slot, which is exactly
// where x_f pulls f_ᾱ from, so the stream–collide kernel needs no branch.
//
// Three ways through the lists (the bodies' links and the domain walls', geometry.hpp), one rule:
//  - plain (the fluid alone, and the domain walls always): links into resting solids
//    (e_α·u_w = 0) are a copy between two precomputed offsets, done by the kernel just before
//    it updates the fluid row of the link (resting_links_of_row), while the lines are in cache
//    anyway; a separate pass over the lattice missed the cache twice per link. Links into
//    moving solids take the general rule;
//  - reference: every link through the general rule, serially (what the plain path is tested
//    against);
//  - exchange (the coupling's batch form, Fluid::LinkExchange), on the bodies' links only: u_w
//    per link in, f̃_α(x_f, t) and f_ᾱ(x_f, t+1) per link out — the two terms of the momentum
//    exchange (eq. 17). The fast path does them in the kernel's row pass too
//    (exchange_links_of_row), the reference in a pass of its own before the kernel. The walls
//    stay plain, indexed again only when their own list changes (Geometry::wall_version), so
//    a coupled step does not pay for the box's links.
//  - fused (the coupling's fast path, LinkExchange::row): the coupling does the links of a row
//    itself, u_w from its bodies and the momentum exchange summed as it goes, so that no
//    per-link array is written or read (coupling/coupler_links.cpp). Called where the exchange
//    would run: in the kernel's row pass, or for every row before the kernel on the reference
//    path. It writes the solid slots exactly as exchange_links_of_row does.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "lbdem/lattice/geometry.hpp"
#include "lbdem/lattice/populations.hpp"

namespace lbdem::lbm {

/// The node density deviation Σ f̃_i of the post-collision populations at `fluid`, summed in
/// direction order (every path sums it so, bit for bit).
template <class T>
inline T node_drho(const Populations<T>& p, std::size_t fluid) {
  T drho = T(0);
  for (int i = 0; i < d2q9::Q; ++i) drho += p.at(i, fluid);
  return drho;
}

/// Eq. (16)'s bounced value f_ᾱ = f̃_α − 2 w_α ρ (e_α·u_w)/c_s² (storage form, ρ = 1 + drho).
template <class T>
inline T moving_wall_value(T f_out, int a, double eu, T drho) {
  return f_out - T(2.0 * d2q9::w[a] * eu / d2q9::cs2) * (T(1) + drho);
}

/// Eq. (16) for one link with wall velocity u_w, read only: (f̃_α, f_ᾱ) in storage (deviation)
/// form. ρ is the fluid node's own, or ρ0 = 1 with `reference_density` (coupling/params.hpp,
/// WallDensity).
template <class T>
inline std::pair<T, T> bounced_pair(const Populations<T>& p, const BoundaryLink& l, const Vec& u_w,
                                    bool reference_density = false) {
  const std::size_t fluid = p.index(l.x, l.y);
  const int a = l.direction;
  const double eu = d2q9::ex[a] * u_w[0] + d2q9::ey[a] * u_w[1];
  const T f_out = p.at(a, fluid);
  if (eu == 0.0) return {f_out, f_out};
  return {f_out, moving_wall_value(f_out, a, eu, reference_density ? T(0) : node_drho(p, fluid))};
}

/// Eq. (16) for one link with wall velocity u_w: writes f_ᾱ into the solid slot and returns
/// (f̃_α, f_ᾱ) in storage (deviation) form.
template <class T>
inline std::pair<T, T> bounce_back_link(Populations<T>& p, const BoundaryLink& l, const Vec& u_w,
                                        bool reference_density = false) {
  const auto pair = bounced_pair(p, l, u_w, reference_density);
  p.at(d2q9::opposite[l.direction], p.index(l.solid_x(), l.solid_y())) = pair.second;
  return pair;
}

/// Eq. (16) for link l in a row pass (exchange_links_of_row, and the coupling's fused rows,
/// coupling/coupler_links.cpp), e_α·u_w = eu: writes f_ᾱ into the solid slot and returns
/// (f̃_α, f_ᾱ) in storage form. The links of a node are consecutive, so its density (`local`) is
/// summed once: `last` is the node whose deviation `drho` holds.
template <class T>
[[gnu::always_inline]] inline std::pair<T, T> bounce_row_link(Populations<T>& p, const BoundaryLink& l,
                                                              double eu, bool local, std::size_t& last,
                                                              T& drho) {
  const std::size_t fluid = p.index(l.x, l.y);
  const int a = l.direction;
  const T f_out = p.at(a, fluid);
  T f_back = f_out;
  if (eu != 0.0) {
    if (local && fluid != last) drho = node_drho(p, fluid), last = fluid;
    f_back = moving_wall_value(f_out, a, eu, drho);
  }
  p.at(d2q9::opposite[a], p.index(l.solid_x(), l.solid_y())) = f_back;
  return {f_out, f_back};
}

/// The batch link exchange (see the header comment): velocity[k] is u_w of link k of the
/// current list; f_out[k], f_back[k] receive the full populations after the pass.
struct LinkExchange {
  std::vector<Vec> velocity;
  std::vector<double> f_out, f_back;
  bool reference_density = false;  // ρ0 = 1 in eq. (16) instead of the fluid node's ρ
  /// Fused: when `context` is set, row_double / row_float (by storage precision) do the links of
  /// fluid row y, and velocity, f_out and f_back are not used. Not with shell links.
  void* context = nullptr;
  void (*row_double)(void* context, Populations<double>& p, const Geometry& geo, int y) = nullptr;
  void (*row_float)(void* context, Populations<float>& p, const Geometry& geo, int y) = nullptr;
  bool fused() const { return context != nullptr; }
  template <class T>
  void row(Populations<T>& p, const Geometry& geo, int y) const {
    if constexpr (std::is_same_v<T, double>)
      row_double(context, p, geo, y);
    else
      row_float(context, p, geo, y);
  }
};

/// The bounce-back pass of one storage precision, with the split into resting and moving links
/// of the plain path (re-derived whenever the geometry's version changes).
template <class T>
class BounceBack {
 public:
  /// Before the stream–collide kernel. After the plain path, pass resting_links_of_row to the
  /// kernel as its before-row step (resting_in_kernel() is then true for that one kernel call).
  template <bool Reference>
  void apply(Populations<T>& p, const Geometry& geo, LinkExchange* exchange) {
    resting_in_kernel_ = false;
    exchange_in_kernel_ = nullptr;
    if (!exchange) {
      if (geo.shell_links > 0)
        throw std::logic_error("lbm::Fluid: shell links (zones) need the coupling's link exchange");
      plain<Reference>(p, geo, /*bodies=*/true);
      return;
    }
    // The domain walls' links as the plain fluid's (outside the exchange), the bodies' through it.
    const auto n = static_cast<std::ptrdiff_t>(geo.links.size());
    if (exchange->fused()) {
      if (geo.shell_links > 0)
        throw std::logic_error("lbm::Fluid: the fused link exchange does not take shell links");
      plain<Reference>(p, geo, /*bodies=*/false);
      if (Reference) {
        for (int y = 0; y < geo.ny; ++y) exchange->row(p, geo, y);
      } else {
        exchange_in_kernel_ = exchange;
      }
      return;
    }
    if (exchange->velocity.size() != geo.links.size())
      throw std::logic_error("lbm::Fluid: the link exchange does not match the current boundary links");
    exchange->f_out.resize(geo.links.size());
    exchange->f_back.resize(geo.links.size());
    plain<Reference>(p, geo, /*bodies=*/false);
    if (geo.shell_links > 0) {
      shell_exchange(p, geo, *exchange);
      return;
    }
    if (!Reference) {
      // The fast path does the links of each row in the kernel, just before the row
      // (exchange_links_of_row): a separate pass missed the cache on each of the nine
      // directions of every link's fluid node (measured 22 % of a coupled step, 576 discs).
      exchange_in_kernel_ = exchange;
      return;
    }
    // The links are independent (each writes its own solid slot).
#pragma omp parallel for schedule(static) if (n > 16384)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      const BoundaryLink& l = geo.links[std::size_t(k)];
      const auto [f_out, f_back] =
          bounce_back_link(p, l, exchange->velocity[std::size_t(k)], exchange->reference_density);
      exchange->f_out[std::size_t(k)] = double(f_out) + d2q9::w[l.direction];
      exchange->f_back[std::size_t(k)] = double(f_back) + d2q9::w[l.direction];
    }
  }

  /// Whether the kernel that follows must copy the resting links (and clears the request).
  bool take_resting_in_kernel() {
    return std::exchange(resting_in_kernel_, false);
  }

  /// The link exchange the kernel that follows must do row by row (and clears the request), or
  /// nullptr.
  LinkExchange* take_exchange_in_kernel() {
    return std::exchange(exchange_in_kernel_, nullptr);
  }

  /// The exchange links whose fluid node is in row y (geo.row_links), eq. (16) with u_w of the
  /// exchange, f̃_α and f_ᾱ of each link into it. Race-free inside the parallel kernel for the
  /// reason resting_links_of_row is; the density of a fluid node with several moving links is
  /// summed once (the links of a node are consecutive), the same sum bit for bit.
  static void exchange_links_of_row(Populations<T>& p, const Geometry& geo, LinkExchange& ex, int y) {
    // The fluid nodes of a row's links are scattered (a body's surface): the hardware
    // prefetchers do not see them, and the kernel reaches most of their lines only after the
    // links. Fetch the lines of the links kPrefetchRows rows ahead while this row is updated.
    const bool local = !ex.reference_density;
    if (y + kPrefetchRows < geo.ny) prefetch_row(p, geo, y + kPrefetchRows, local);
    if (ex.fused()) {
      ex.row(p, geo, y);
      return;
    }
    std::size_t last = ~std::size_t(0);
    T drho = T(0);
    for (int k = geo.row_links[std::size_t(y)]; k < geo.row_links[std::size_t(y) + 1]; ++k) {
      const BoundaryLink& l = geo.links[std::size_t(k)];
      const Vec& u_w = ex.velocity[std::size_t(k)];
      const int a = l.direction;
      const auto [f_out, f_back] =
          bounce_row_link(p, l, d2q9::ex[a] * u_w[0] + d2q9::ey[a] * u_w[1], local, last, drho);
      ex.f_out[std::size_t(k)] = double(f_out) + d2q9::w[a];
      ex.f_back[std::size_t(k)] = double(f_back) + d2q9::w[a];
    }
  }

  /// The exchange when Shell links are present (Ladd's shell, both ends fluid), for both paths:
  /// a shell link writes the slot (x_s, ᾱ) that its reverse link reads as its f̃, so every link
  /// first reads (f̃_α and ρ of its own node, eq. 16) and only then all of them write. Each slot
  /// still has one writer (only x_f pulls f_ᾱ from x_s), so both passes are parallel, and the
  /// pair of a shell amounts to a swap of the two slots with the moving-wall terms. This runs
  /// before the kernel: a row's writes reach the rows on both sides of it.
  void shell_exchange(Populations<T>& p, const Geometry& geo, LinkExchange& ex) {
    const auto n = static_cast<std::ptrdiff_t>(geo.links.size());
    back_.resize(geo.links.size());
#pragma omp parallel if (n > 16384)
    {
#pragma omp for schedule(static)
      for (std::ptrdiff_t k = 0; k < n; ++k) {
        const BoundaryLink& l = geo.links[std::size_t(k)];
        const auto [f_out, f_back] = bounced_pair(p, l, ex.velocity[std::size_t(k)], ex.reference_density);
        back_[std::size_t(k)] = f_back;
        ex.f_out[std::size_t(k)] = double(f_out) + d2q9::w[l.direction];
        ex.f_back[std::size_t(k)] = double(f_back) + d2q9::w[l.direction];
      }
#pragma omp for schedule(static)
      for (std::ptrdiff_t k = 0; k < n; ++k) {
        const BoundaryLink& l = geo.links[std::size_t(k)];
        p.at(d2q9::opposite[l.direction], p.index(l.solid_x(), l.solid_y())) = back_[std::size_t(k)];
      }
    }
  }

  static constexpr int kPrefetchRows = 2;
  /// The lines the links of row y read and write: f̃_α at the fluid node, all nine directions
  /// there when eq. (16) takes the node's own density (`local`), and the solid slot.
  /// Forced inline: out of line, a function whose body is prefetches only is taken by GCC's IPA
  /// pure-const analysis for one without effects, and its calls are deleted (GCC 12 compiled this
  /// one to a bare `ret`, so until then the prefetches never ran).
  [[gnu::always_inline]] static void prefetch_row(const Populations<T>& p, const Geometry& geo, int y,
                                                  bool local) {
#if defined(__GNUC__)
    std::size_t last = ~std::size_t(0);
    for (int k = geo.row_links[std::size_t(y)]; k < geo.row_links[std::size_t(y) + 1]; ++k) {
      const BoundaryLink& l = geo.links[std::size_t(k)];
      const std::size_t fluid = p.index(l.x, l.y);
      if (!local) {
        __builtin_prefetch(p.dir(l.direction) + fluid);
      } else if (fluid / Populations<T>::kAlign != last) {  // one prefetch per line of nodes
        last = fluid / Populations<T>::kAlign;
        for (int i = 0; i < d2q9::Q; ++i) __builtin_prefetch(p.dir(i) + fluid);
      }
      __builtin_prefetch(p.dir(d2q9::opposite[l.direction]) + p.index(l.solid_x(), l.solid_y()), 1);
    }
#else
    (void)p, (void)geo, (void)y, (void)local;
#endif
  }

  /// The resting links whose fluid node is in row y. Race-free inside the parallel kernel: a
  /// link writes the one solid slot that only its fluid node reads, and reads a fluid value of
  /// the current lattice, which the kernel does not write.
  void resting_links_of_row(Populations<T>& p, int y) const {
    T* base = p.dir(0);
    for (int k = resting_row_[y]; k < resting_row_[y + 1]; ++k) base[resting_[k].to] = base[resting_[k].from];
  }

 private:
  static void general(Populations<T>& p, const Geometry& geo, const BoundaryLink& l) {
    bounce_back_link(p, l, geo.link_velocity(l));
  }

  /// The plain rule on the wall links and, with `bodies`, on the bodies' links too: the
  /// reference serially, the fast path with the resting ones left to the kernel's row pass.
  template <bool Reference>
  void plain(Populations<T>& p, const Geometry& geo, bool bodies) {
    if (Reference) {
      for (const BoundaryLink& l : geo.wall_links) general(p, geo, l);
      if (bodies)
        for (const BoundaryLink& l : geo.links) general(p, geo, l);
      return;
    }
    // The walls alone are indexed again only when their list changes (a node next to a side);
    // with the bodies' links, whenever the geometry does.
    const std::uint64_t version = bodies ? geo.version : geo.wall_version;
    if (version_ != version || indexed_bodies_ != bodies) index_links(p, geo, bodies);
    version_ = version;
    indexed_bodies_ = bodies;
    resting_in_kernel_ = !resting_.empty();
    for (const BoundaryLink& l : moving_) general(p, geo, l);
  }

  /// Resting links as offsets from dir(0) (from = α·size + x_f, to = ᾱ·size + x_s, the same in
  /// both lattices), by row of the fluid node (the walls' before the bodies' in a row); moving
  /// ones as copies of the link.
  void index_links(const Populations<T>& p, const Geometry& geo, bool bodies) {
    resting_.clear();
    moving_.clear();
    resting_row_.assign(static_cast<std::size_t>(geo.ny) + 1, 0);
    const std::size_t size = p.size();
    auto add = [&](const std::vector<BoundaryLink>& list, const std::vector<int>& rows, int y) {
      for (int k = rows[std::size_t(y)]; k < rows[std::size_t(y) + 1]; ++k) {
        const BoundaryLink& l = list[std::size_t(k)];
        const Vec u = geo.link_velocity(l);
        if (d2q9::ex[l.direction] * u[0] + d2q9::ey[l.direction] * u[1] != 0.0)
          moving_.push_back(l);
        else
          resting_.push_back({static_cast<std::size_t>(l.direction) * size + p.index(l.x, l.y),
                              static_cast<std::size_t>(d2q9::opposite[l.direction]) * size +
                                  p.index(l.solid_x(), l.solid_y())});
      }
    };
    for (int y = 0; y < geo.ny; ++y) {
      resting_row_[std::size_t(y)] = static_cast<int>(resting_.size());
      add(geo.wall_links, geo.row_wall_links, y);
      if (bodies) add(geo.links, geo.row_links, y);
    }
    resting_row_[std::size_t(geo.ny)] = static_cast<int>(resting_.size());
  }

  struct Offsets {
    std::size_t from, to;
  };
  std::vector<T> back_;  // shell_exchange's bounced values between its two passes
  std::vector<Offsets> resting_;
  std::vector<BoundaryLink> moving_;
  std::vector<int> resting_row_;  // resting_[resting_row_[y] .. resting_row_[y + 1]]: fluid row y
  bool indexed_bodies_ = true;    // whether the index holds the bodies' links as well
  bool resting_in_kernel_ = false;
  LinkExchange* exchange_in_kernel_ = nullptr;
  std::uint64_t version_ = ~std::uint64_t(0);
};

}  // namespace lbdem::lbm
