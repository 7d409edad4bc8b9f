#pragma once
// The D2Q9 velocity set with the paper's numbering, eq. (3), its weights, eq. (5), and the
// equilibrium, eq. (4), in lattice units (δx = δt = c = 1, c_s² = 1/3).
//
//      4   3   2        e0 = ( 0, 0)                    w0 = 4/9
//        \ | /          e1 = ( 1, 0)  e3 = ( 0, 1)      w1,3,5,7 = 1/9
//      5 — 0 — 1        e5 = (-1, 0)  e7 = ( 0,-1)
//        / | \          e2 = ( 1, 1)  e4 = (-1, 1)      w2,4,6,8 = 1/36
//      6   7   8        e6 = (-1,-1)  e8 = ( 1,-1)      opposite(i) = i ± 4
//
// Storage form. The lattice stores the deviation g_i = f_i − w_i from the rest state (ρ = 1,
// u = 0) rather than f_i itself. Every relation used here is affine in f with the rest state as
// a fixed point (collision, bounce-back, Zou–He), so it holds for g unchanged, while the
// stored numbers are O(δρ, u) instead of O(w_i): float storage then resolves velocities of
// 1e-3 to ~1e-7 instead of ~1e-5 (Skordos 1993; the "DDF shifting" of FluidX3D).
namespace lbdem::lbm::d2q9 {

inline constexpr int Q = 9;
inline constexpr int ex[Q] = {0, 1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr int ey[Q] = {0, 0, 1, 1, 1, 0, -1, -1, -1};
inline constexpr double w[Q] = {4.0 / 9.0,  1.0 / 9.0, 1.0 / 36.0, 1.0 / 9.0, 1.0 / 36.0,
                                1.0 / 9.0,  1.0 / 36.0, 1.0 / 9.0, 1.0 / 36.0};
inline constexpr int opposite[Q] = {0, 5, 6, 7, 8, 1, 2, 3, 4};
/// Lattice speed of sound squared, c_s² = c²/3 (eq. 8: p = c_s² ρ).
inline constexpr double cs2 = 1.0 / 3.0;

/// Equilibrium deviation g_eq = f_eq − w_i of eq. (4), written with δρ = ρ − 1 so that the
/// O(1) part cancels exactly: f_eq = w ρ (1 + 3 e·u + 9/2 (e·u)² − 3/2 u²).
template <class T>
inline T equilibrium_deviation(int i, T drho, T ux, T uy) {
  const T eu = T(ex[i]) * ux + T(ey[i]) * uy;
  const T rho = T(1) + drho;
  return T(w[i]) * (drho + rho * (T(3) * eu + T(4.5) * eu * eu - T(1.5) * (ux * ux + uy * uy)));
}

/// The full equilibrium f_eq of eq. (4) (for output and tests).
inline double equilibrium(int i, double rho, double ux, double uy) {
  return w[i] + equilibrium_deviation<double>(i, rho - 1.0, ux, uy);
}

}  // namespace lbdem::lbm::d2q9
