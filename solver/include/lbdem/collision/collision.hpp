#pragma once
// Collision operators on one node, in the deviation storage form g_i = f_i − w_i
// (lattice/d2q9.hpp). Each operator is a small stateless struct with `collide(g)`: g holds the
// populations after streaming and is overwritten with the post-collision values, and it returns
// the node's ρ and |u|² (CollisionMoments) for the kernels' health reduction. `collide` is a
// template on the lane type V: T for one node, simd::Vec<T> (lattice/simd.hpp) for a line of 8
// (double) or 16 (float) nodes at once, the same arithmetic lane by lane. The kernels
// are templated on the operator, so the choice happens once, outside the loop.
//
// Forcing: Guo, Zheng & Shi, Phys. Rev. E 65, 046308 (2002), second order. With a body force
// density F (lattice units; constant, independent of the local density), the velocity is
//   ρu = Σ f e + F/2,
// the equilibrium is taken at that u, and the source
//   S_i = w_i [ 3 (e_i − u)·F + 9 (e_i·u)(e_i·F) ]
// is added with the factor (1 − ω/2) (BGK) or split into its symmetric and antisymmetric
// parts with (1 − ω⁺/2), (1 − ω⁻/2) (TRT). Σ S = 0 and Σ S e = F, so collision conserves mass
// and adds exactly F of momentum: Σ f̃ e = ρu + F/2. That identity is how the facade
// recovers u from the stored post-collision state.
#include <cmath>
#include <string>

#include "lbdem/lattice/d2q9.hpp"
#include "lbdem/lattice/params.hpp"

namespace lbdem::lbm {

/// Density deviation, raw momentum Σ f e, and the Guo velocity of one node.
template <class V>
struct NodeMoments {
  V drho, rho, ux, uy;
};

/// What `collide` hands back of the node (or line of nodes) it collided, for the kernels'
/// per-step health reduction (lattice/step_health.hpp): ρ and δρ (eq. 6) and 3/2 |u|² of the
/// Guo velocity, all three computed for the equilibrium (eq. 4) anyway.
template <class V>
struct CollisionMoments {
  V rho, drho, uu15;
};

/// V: the lane type, T itself for one node or simd::Vec<T> for a line of nodes.
template <class V>
[[gnu::always_inline]] inline NodeMoments<V> node_moments(const V (&g)[d2q9::Q], V half_fx, V half_fy) {
  // eqs. (6)–(7) in deviation form: ρ = 1 + Σ g (Σ w = 1), Σ f e = Σ g e (Σ w e = 0).
  const V drho = ((g[0] + g[1]) + (g[2] + g[3])) + ((g[4] + g[5]) + (g[6] + g[7])) + g[8];
  const V jx = (g[1] + g[2] + g[8]) - (g[4] + g[5] + g[6]);
  const V jy = (g[2] + g[3] + g[4]) - (g[6] + g[7] + g[8]);
  const V rho = V(1) + drho;
  const V inv_rho = V(1) / rho;
  return {drho, rho, (jx + half_fx) * inv_rho, (jy + half_fy) * inv_rho};
}

/// Per-node factors shared by the direction pairs of one weight class (axis w = 1/9, diagonal
/// w = 1/36, rest w = 4/9): with a relaxation rate ω and Guo factor s = 1 − ω/2,
///   ω f_eq,i + S_i (even part) = A (9/2 (e·u)² − 3/2 u²) + B + a_i (e·u),   A = ω w ρ,
///   B = ω w δρ − 3 s w (u·F),   a_i = 9 s w (e_i·F);
///   ω f_eq,i + S_i (odd part)  = 3A (e·u) + b_i,                            b_i = 3 s w (e_i·F),
/// which is eq. (4) and Guo's source S_i = s w [3 (e_i − u)·F + 9 (e_i·u)(e_i·F)] sorted by
/// parity in e_i (a pair i, ī = i + 4 shares the even part and flips the odd one).
template <class V>
struct ClassFactors {
  V A, B, A3;
};

/// Direction constants of the pairs i = 1..4 (index i; 0 unused) for one relaxation rate.
template <class T>
struct PairSource {
  T even[5], odd[5];  // a_i and b_i above
  T u_dot_f[3];       // 3 s w for w class 0 (rest), 1 (axis), 2 (diagonal)
  T omega_w[3];       // ω w

  PairSource(double omega, double fx, double fy) {
    const double s = 1.0 - 0.5 * omega;
    for (int i = 1; i <= 4; ++i) {
      const double ef = d2q9::ex[i] * fx + d2q9::ey[i] * fy;
      even[i] = T(9.0 * s * d2q9::w[i] * ef);
      odd[i] = T(3.0 * s * d2q9::w[i] * ef);
    }
    even[0] = odd[0] = T(0);
    const double w_class[3] = {d2q9::w[0], d2q9::w[1], d2q9::w[2]};
    for (int k = 0; k < 3; ++k) {
      u_dot_f[k] = T(3.0 * s * w_class[k]);
      omega_w[k] = T(omega * w_class[k]);
    }
  }
  /// Weight class of direction i: 0 rest, 1 axis (odd i), 2 diagonal (even i).
  static constexpr int weight_class(int i) { return i == 0 ? 0 : (i % 2 == 1 ? 1 : 2); }
  template <class V>
  [[gnu::always_inline]] inline ClassFactors<V> factors(int k, const NodeMoments<V>& m, V u_dot_f_node) const {
    const V A = V(omega_w[k]) * m.rho;
    return {A, V(omega_w[k]) * m.drho - V(u_dot_f[k]) * u_dot_f_node, V(3) * A};
  }
};

/// What BGK and TRT share on one node: the moments (eqs. 6–7 with Guo's half force), the
/// per-class factors of the relaxation rate that acts on the symmetric part (ω for BGK, ω⁺ for
/// TRT), and from them the even part ω f_eq,i + S_i of a direction pair (see ClassFactors).
/// Each operator adds its own odd part and relaxation.
template <class T, class V>
struct EvenPart {
  NodeMoments<V> m;
  V uu15;  // 3/2 u²
  ClassFactors<V> c[3];
  const PairSource<T>& source;

  // Forced inline like the operators' collide (stream_collide.hpp): GCC kept this constructor
  // out of line in the kernel's partial lines (8 % of the sand scene's coupled-step samples).
  [[gnu::always_inline]] EvenPart(const V (&g)[d2q9::Q], const PairSource<T>& s, T half_fx, T half_fy, T fx, T fy)
      : m(node_moments(g, V(half_fx), V(half_fy))), source(s) {
    const V u_dot_f = m.ux * fx + m.uy * fy;
    uu15 = V(1.5) * (m.ux * m.ux + m.uy * m.uy);
    for (int k = 0; k < 3; ++k) c[k] = s.factors(k, m, u_dot_f);
  }
  const ClassFactors<V>& factors(int i) const { return c[PairSource<T>::weight_class(i)]; }
  /// e_i·u
  V projection(int i) const { return V(d2q9::ex[i]) * m.ux + V(d2q9::ey[i]) * m.uy; }
  /// ω f_eq,0 + S_0 of the rest population.
  V rest() const { return c[0].B - c[0].A * uu15; }
  /// ω f_eq,i + S_i, even part, for eu = e_i·u.
  V even(int i, V eu) const {
    const ClassFactors<V>& f = factors(i);
    return f.A * (V(4.5) * eu * eu - uu15) + f.B + V(source.even[i]) * eu;
  }
};

/// BGK, eq. (1): single relaxation time τ; ν = (τ − ½)/3, eq. (2):
///   f̃_i = (1 − ω) f_i + ω f_eq,i + S_i,  ω = 1/τ, S_i Guo's source with factor 1 − ω/2.
template <class T>
struct BGK {
  using value_type = T;  // arithmetic precision (may differ from the storage precision)
  T omega;          // 1/τ
  T force_x, force_y;
  T half_fx, half_fy;
  T keep;           // 1 − ω
  PairSource<T> source;

  BGK(double tau, double fx, double fy)
      : omega(T(1.0 / tau)), force_x(T(fx)), force_y(T(fy)), half_fx(T(0.5 * fx)), half_fy(T(0.5 * fy)),
        keep(T(1.0 - 1.0 / tau)), source(1.0 / tau, fx, fy) {}

  template <class V>
  [[gnu::always_inline]] inline CollisionMoments<V> collide(V (&g)[d2q9::Q]) const {
    const EvenPart<T, V> e(g, source, half_fx, half_fy, force_x, force_y);
    g[0] = V(keep) * g[0] + e.rest();
#pragma GCC unroll 4
    for (int i = 1; i <= 4; ++i) {
      const int o = i + 4;
      const V eu = e.projection(i);
      const V even = e.even(i, eu);
      const V odd = e.factors(i).A3 * eu + V(source.odd[i]);
      g[i] = V(keep) * g[i] + (even + odd);
      g[o] = V(keep) * g[o] + (even - odd);
    }
    return {e.m.rho, e.m.drho, e.uu15};
  }
};

/// TRT (Ginzburg 2005; d'Humières & Ginzburg 2009): the symmetric part of f relaxes with
/// τ⁺ = τ (viscosity, eq. 2), the antisymmetric part with τ⁻ fixed by the "magic" parameter
/// Λ = (τ⁺ − ½)(τ⁻ − ½). Λ = 3/16 puts halfway bounce-back walls exactly at mid-link for
/// Poiseuille flow (slip u_s = (g/ν)(16Λ − 3)/24 vanishes, SPEC.md §4). For a pair (i, ī):
///   f̃_i = f_i − [ω⁺ (f⁺ − f⁺_eq) − S⁺_i] ∓ [ω⁻ (f⁻ − f⁻_eq) − S⁻_i],  f^± = (f_i ± f_ī)/2,
/// the even parts with ω⁺ and 1 − ω⁺/2, the odd parts with ω⁻ and 1 − ω⁻/2 (Guo, by parity).
template <class T>
struct TRT {
  using value_type = T;
  T omega_plus, omega_minus;
  T force_x, force_y;
  T half_fx, half_fy;
  T keep_rest;                 // 1 − ω⁺ (the rest population is purely symmetric)
  T half_plus, half_minus;     // ω±/2
  PairSource<T> plus, minus;   // even parts with ω⁺, odd parts with ω⁻

  static double tau_minus(double tau_plus, double magic) { return 0.5 + magic / (tau_plus - 0.5); }

  TRT(double tau, double magic, double fx, double fy)
      : omega_plus(T(1.0 / tau)), omega_minus(T(1.0 / tau_minus(tau, magic))), force_x(T(fx)),
        force_y(T(fy)), half_fx(T(0.5 * fx)), half_fy(T(0.5 * fy)), keep_rest(T(1.0 - 1.0 / tau)),
        half_plus(T(0.5 / tau)), half_minus(T(0.5 / tau_minus(tau, magic))), plus(1.0 / tau, fx, fy),
        minus(1.0 / tau_minus(tau, magic), fx, fy) {}

  template <class V>
  [[gnu::always_inline]] inline CollisionMoments<V> collide(V (&g)[d2q9::Q]) const {
    const EvenPart<T, V> e(g, plus, half_fx, half_fy, force_x, force_y);
    // ω⁻ f⁻_eq = 3 ω⁻ w ρ (e·u): only A3 of the minus factors is used.
    const V minus_axis = V(3) * (V(minus.omega_w[1]) * e.m.rho);
    const V minus_diagonal = V(3) * (V(minus.omega_w[2]) * e.m.rho);
    g[0] = V(keep_rest) * g[0] + e.rest();
#pragma GCC unroll 4
    for (int i = 1; i <= 4; ++i) {
      const int o = i + 4;
      const V eu = e.projection(i);
      const V even = e.even(i, eu);  // ω⁺ f⁺_eq + S⁺
      const V odd = (i % 2 == 1 ? minus_axis : minus_diagonal) * eu + V(minus.odd[i]);  // ω⁻ f⁻_eq + S⁻
      const V relax_plus = V(half_plus) * (g[i] + g[o]) - even;
      const V relax_minus = V(half_minus) * (g[i] - g[o]) - odd;
      g[i] = g[i] - relax_plus - relax_minus;
      g[o] = g[o] - relax_plus + relax_minus;
    }
    return {e.m.rho, e.m.drho, e.uu15};
  }
};

/// MRT (Lallemand & Luo, Phys. Rev. E 61, 6546 (2000), their D2Q9 moments), with Guo's source
/// taken to moment space and relaxed per moment. The populations are taken to the orthogonal moments
///   m = (δρ, e, ε, j_x, q_x, j_y, q_y, p_xx, p_xy),  M_ki = (1, 3|e_i|² − 4, 9/2|e_i|⁴ − 21/2|e_i|² + 4,
///   e_x, (3|e_i|² − 5) e_x, e_y, (3|e_i|² − 5) e_y, e_x² − e_y², e_x e_y),
/// each relaxed to its equilibrium m_eq = (δρ, −2δρ + 3ρu², δρ − 3ρu², ρu_x, −ρu_x, ρu_y, −ρu_y,
/// ρ(u_x² − u_y²), ρ u_x u_y) (the moments of eq. (4) minus those of the rest state w_i) at its
/// own rate, then taken back with M⁻¹ = Mᵀ diag(1/9, 1/36, 1/36, 1/6, 1/12, 1/6, 1/12, 1/4, 1/4):
///   m̃ = m − s (m − m_eq) + (1 − s/2) Ŝ,
///   Ŝ = (0, 6 u·F, −6 u·F, F_x, −F_x, F_y, −F_y, 2(u_x F_x − u_y F_y), u_x F_y + u_y F_x),
/// the moments of Guo's S_i (Σ_i M_ki S_i, worked out from the S_i of BGK above).
/// Rates: p_xx, p_xy at s_ν = 1/τ (the viscosity of eq. 2); q at s_q = 1/τ⁻ from the magic Λ as
/// TRT (so halfway walls sit at mid-link as TRT's); e (the trace of the stress: the bulk
/// viscosity ζ = c_s² (1/s_e − ½) of the same Chapman–Enskog expansion that gives eq. 2; BGK and
/// TRT have ζ = ν) and ε (a ghost mode) at their own s_e, s_ε. The conserved moments keep
/// δρ̃ = δρ and j̃ = j + F at any rate. With s_e = s_ε = 1/τ the operator is TRT, and with
/// s_q = 1/τ as well BGK, to round-off (verification/lbm_kernels). Smaller s_e damps the
/// compressional (sound) modes that a moving boundary excites; Dellar, Phys. Rev. E 64, 031203
/// (2001) finds an enhanced bulk viscosity useful for suppressing artifacts in under-resolved
/// shear flows (his abstract).
/// Measured near τ = ½ (reference-data/dkt_uhlmann2005/findings.md, session 9): with Λ = 3/16 the
/// q moments barely relax (s_q = 0.053 at τ = 0.51), and s_e or s_ε away from 1/τ then diverges
/// (a 128² lid-driven cavity at s_e = 1 or s_ε = 1; the DKT at L&L's rates); Λ ≤ 0.05
/// (s_q ≥ 0.17) was stable at every s_e, s_ε tried.
template <class T>
struct MRT {
  using value_type = T;
  T force_x, force_y;
  T half_fx, half_fy;
  T s_e, s_eps, s_q, s_nu;            // relaxation rates of e, ε, q, p
  T g_e, g_eps, g_q, g_nu;            // Guo's factors 1 − s/2

  MRT(double tau, double magic, double bulk_rate, double epsilon_rate, double fx, double fy)
      : force_x(T(fx)), force_y(T(fy)), half_fx(T(0.5 * fx)), half_fy(T(0.5 * fy)), s_e(T(bulk_rate)),
        s_eps(T(epsilon_rate)), s_q(T(1.0 / TRT<double>::tau_minus(tau, magic))), s_nu(T(1.0 / tau)),
        g_e(T(1.0 - 0.5 * bulk_rate)), g_eps(T(1.0 - 0.5 * epsilon_rate)),
        g_q(T(1.0 - 0.5 / TRT<double>::tau_minus(tau, magic))), g_nu(T(1.0 - 0.5 / tau)) {}

  template <class V>
  [[gnu::always_inline]] inline CollisionMoments<V> collide(V (&g)[d2q9::Q]) const {
    // m = M g (eqs. 6–7 for δρ and j).
    const V axis = (g[1] + g[3]) + (g[5] + g[7]);
    const V diag = (g[2] + g[4]) + (g[6] + g[8]);
    const V drho = g[0] + axis + diag;
    const V e = V(2) * diag - axis - V(4) * g[0];
    const V eps = V(4) * g[0] - V(2) * axis + diag;
    const V dx_axis = g[1] - g[5], dy_axis = g[3] - g[7];
    const V dx_diag = (g[2] - g[4]) - (g[6] - g[8]), dy_diag = (g[2] + g[4]) - (g[6] + g[8]);
    const V jx = dx_axis + dx_diag, jy = dy_axis + dy_diag;
    const V qx = dx_diag - V(2) * dx_axis, qy = dy_diag - V(2) * dy_axis;
    const V pxx = (g[1] + g[5]) - (g[3] + g[7]);
    const V pxy = (g[2] + g[6]) - (g[4] + g[8]);
    // Guo's velocity and the equilibrium moments.
    const V rho = V(1) + drho;
    const V inv_rho = V(1) / rho;
    const V ux = (jx + V(half_fx)) * inv_rho, uy = (jy + V(half_fy)) * inv_rho;
    const V uu = ux * ux + uy * uy;
    const V uf = ux * V(force_x) + uy * V(force_y);
    const V rho_uu3 = V(3) * rho * uu;
    // m̃ = m − s (m − m_eq) + (1 − s/2) Ŝ.
    const V e_t = e - V(s_e) * (e - (rho_uu3 - V(2) * drho)) + V(g_e) * (V(6) * uf);
    const V eps_t = eps - V(s_eps) * (eps - (drho - rho_uu3)) - V(g_eps) * (V(6) * uf);
    const V jx_t = jx + V(force_x), jy_t = jy + V(force_y);
    const V qx_t = qx - V(s_q) * (qx + rho * ux) - V(g_q) * V(force_x);
    const V qy_t = qy - V(s_q) * (qy + rho * uy) - V(g_q) * V(force_y);
    const V pxx_t = pxx - V(s_nu) * (pxx - rho * (ux * ux - uy * uy)) +
                    V(g_nu) * (V(2) * (ux * V(force_x) - uy * V(force_y)));
    const V pxy_t = pxy - V(s_nu) * (pxy - rho * ux * uy) + V(g_nu) * (ux * V(force_y) + uy * V(force_x));
    // g̃ = M⁻¹ m̃.
    const V r = drho * V(1.0 / 9.0), E = e_t * V(1.0 / 36.0), Ep = eps_t * V(1.0 / 36.0);
    const V X = jx_t * V(1.0 / 6.0), Y = jy_t * V(1.0 / 6.0);
    const V QX = qx_t * V(1.0 / 12.0), QY = qy_t * V(1.0 / 12.0);
    const V P = pxx_t * V(0.25), Pxy = pxy_t * V(0.25);
    const V axis_even = r - E - V(2) * Ep;
    const V diag_even = r + V(2) * E + Ep;
    const V ax = X - V(2) * QX, ay = Y - V(2) * QY;  // odd parts of the axis pairs
    const V dx = X + QX, dy = Y + QY;                 // odd parts of the diagonals, per component
    g[0] = r - V(4) * E + V(4) * Ep;
    g[1] = axis_even + P + ax;
    g[5] = axis_even + P - ax;
    g[3] = axis_even - P + ay;
    g[7] = axis_even - P - ay;
    g[2] = diag_even + Pxy + (dx + dy);
    g[6] = diag_even + Pxy - (dx + dy);
    g[4] = diag_even - Pxy + (dy - dx);
    g[8] = diag_even - Pxy - (dy - dx);
    return {rho, drho, V(1.5) * uu};
  }
};

const char* collision_name(CollisionOperator op);

}  // namespace lbdem::lbm
