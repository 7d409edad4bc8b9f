#pragma once
// The registry of coupling schemes (coupling/README.md): each scheme is a struct in
// coupling/<scheme>/scheme.hpp; the coupler picks one once, at construction, by
// CouplingParams::scheme, and runs its loops instantiated for it (no per-link branch on the
// scheme, no virtual call), as the fluid picks its collision operator.
#include <string>
#include <string_view>

#include "lbdem/coupling/bounce_back_non_shell/scheme.hpp"
#include "lbdem/coupling/galilean_invariant/scheme.hpp"
#include "lbdem/coupling/ladd_shell/scheme.hpp"
#include "lbdem/coupling/params.hpp"
#include "lbdem/coupling/psm/scheme.hpp"

namespace lbdem::coupling {

template <class... S>
struct SchemeList {
  /// Calls f(S{}) for the registered scheme of that kind; false when none is registered.
  template <class F>
  static bool with(Scheme kind, F&& f) {
    return ((S::kind == kind ? (f(S{}), true) : false) || ...);
  }
  /// "a, b, …": the names of the registered schemes, for messages.
  static std::string names() {
    std::string out;
    ((out += (out.empty() ? "" : ", ") + std::string(S::name)), ...);
    return out;
  }
};

// One entry per scheme (and its include above).
using Schemes = SchemeList<BounceBackNonShell, GalileanInvariant, Psm, LaddShell>;

}  // namespace lbdem::coupling
