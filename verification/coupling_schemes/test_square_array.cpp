// Requirement (issue 9, Verification 4): the Stokes drag of the Sangani & Acrivos (1982) periodic
// square array of cylinders, K = F/(μU), for c = 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, per coupling
// scheme (bounce_back_non_shell, galilean_invariant, psm; LBDEM_COUPLING_SCHEME restricts it to
// one), at two resolutions at least: within 3 % of Table 1 at the finer for c ≤ 0.4, reported
// at c = 0.5. The set-up is square_array.hpp; the table, the resolutions and the tolerances are
// reference-data/coupling_schemes/meta.json.
//  - fast (SquareArraySweep): every scheme at the 32- and 64-node cells. psm's finer cell is 64
//    (asserted, with the order of its error); the bounce-back schemes' is 128 (meta.json
//    drag_cells_fine_bounce_back: at 64 the staircase alone moves K by up to 4 % at c = 0.4,
//    SquareArrayStaircase), so their 64-node rows are compared;
//  - fast (SquareArrayStaircase): why, measured, for the bounce-back schemes on the 64-node cell;
//  - slow (SquareArrayFineBounceBack): the bounce-back schemes at 128, asserted for c ≤ 0.4.
// A fixed disc has u_w = 0, where Wen et al.'s Galilean-invariant exchange is the plain one: the
// galilean_invariant rows repeat bounce_back_non_shell's bit for bit (they are run, not assumed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "reference.hpp"
#include "results.hpp"
#include "square_array.hpp"

namespace {

using lbdem::verify::Reference;
using lbdem::verify::Results;

Results& results() {
  return Results::of("coupling_schemes");
}
const Reference& ref() {
  return Reference::of("coupling_schemes");
}

/// One test per scheme (one ctest test each, coupling_schemes/CMakeLists.txt); a scheme other
/// than LBDEM_COUPLING_SCHEME's, when it is set, is skipped.
class SquareArray : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    const char* one = std::getenv("LBDEM_COUPLING_SCHEME");
    if (one && *one && GetParam() != one) GTEST_SKIP() << "LBDEM_COUPLING_SCHEME=" << one;
  }
};

struct Fraction {
  double c;
  std::string key;  // Table 1's K in meta.json
};
const std::vector<Fraction> kFractions = {{0.05, "k_c005"}, {0.1, "k_c010"}, {0.2, "k_c020"},
                                          {0.3, "k_c030"},  {0.4, "k_c040"}, {0.5, "k_c050"}};

std::string label(const std::string& scheme, double c, int n) {
  return scheme + ": K = F/(μU), c = " + std::to_string(c).substr(0, 4) + ", cell " + std::to_string(n) +
         " nodes";
}

/// Issue 9's acceptance is for c ≤ 0.4; beyond it the figure is reported (meta.json
/// drag_asserted_max_fraction).
bool asserted_fraction(double c) {
  return c <= ref().value("drag_asserted_max_fraction") + 1e-12;
}

}  // namespace

// The stored Table 1 values of the two cases that run the array must be the same numbers.
TEST(CouplingSchemes, SquareArrayTableAgreesWithCouplingMomentum) {
  const Reference& cm = Reference::of("coupling_momentum");
  for (const char* key : {"k_c010", "k_c020", "k_c030"}) EXPECT_EQ(ref().value(key), cm.value(key)) << key;
}

TEST_P(SquareArray, Sweep) {
  const int coarse = int(ref().value("drag_cells_coarse")), fine = int(ref().value("drag_cells_fine_psm"));
  const std::string scheme = GetParam();
  const bool psm = scheme == "psm";
  std::vector<double> cells, cs, ks, errors, steps;
  for (const Fraction& f : kFractions) {
    const double k_ref = ref().value(f.key);
    const std::string c_name = std::to_string(f.c).substr(0, 4);
    double coarse_error = NAN;
    for (const int n : {coarse, fine}) {
      const auto run = lbdem::verify::square_array(scheme, n, f.c, k_ref);
      const double error = std::abs(run.k - k_ref) / k_ref;
      cells.push_back(n), cs.push_back(f.c), ks.push_back(run.k), errors.push_back(error);
      steps.push_back(double(run.steps));
      if (n == coarse) {
        results().compare(label(scheme, f.c, n), run.k, k_ref, "drag_fine");
        coarse_error = error;
        continue;
      }
      const std::string order_label =
          scheme + ": order of the K error from the 32- to the 64-node cell, c = " + c_name;
      if (!psm) {
        results().compare(label(scheme, f.c, n), run.k, k_ref, "drag_fine");
        results().inform(order_label, std::log2(coarse_error / error));
        continue;
      }
      if (asserted_fraction(f.c))
        results().expect_against(label(scheme, f.c, n), run.k, k_ref, "drag_fine");
      else
        results().compare(label(scheme, f.c, n) + " (beyond c = 0.4: reported)", run.k, k_ref, "drag_fine");
      EXPECT_LT(error, coarse_error) << scheme << ": the error must fall with resolution, c = " << c_name;
      results().expect(order_label, std::log2(coarse_error / error), "drag_order_psm");
    }
  }
  results().series("square_array_" + scheme, {"cells", "solid_fraction", "k", "relative_error", "steps"},
                   {cells, cs, ks, errors, steps});
}

TEST_P(SquareArray, FineBounceBack) {
  const int middle = int(ref().value("drag_cells_fine_psm")),
            fine = int(ref().value("drag_cells_fine_bounce_back"));
  const std::string scheme = GetParam();
  if (scheme == "psm") GTEST_SKIP() << "psm's finer cell is the fast tier's 64";
  std::vector<double> cells, cs, ks, errors, steps;
  for (const Fraction& f : kFractions) {
    const double k_ref = ref().value(f.key);
    const std::string c_name = std::to_string(f.c).substr(0, 4);
    const double middle_error =
        std::abs(lbdem::verify::square_array(scheme, middle, f.c, k_ref).k - k_ref) / k_ref;
    const auto run = lbdem::verify::square_array(scheme, fine, f.c, k_ref);
    const double error = std::abs(run.k - k_ref) / k_ref;
    cells.push_back(fine), cs.push_back(f.c), ks.push_back(run.k), errors.push_back(error);
    steps.push_back(double(run.steps));
    if (asserted_fraction(f.c))
      results().expect_against(label(scheme, f.c, fine), run.k, k_ref, "drag_fine");
    else
      results().compare(label(scheme, f.c, fine) + " (beyond c = 0.4: reported)", run.k, k_ref, "drag_fine");
    results().inform(scheme + ": order of the K error from the 64- to the 128-node cell, c = " + c_name,
                     std::log2(middle_error / error));
  }
  results().series("square_array_fine_" + scheme, {"cells", "solid_fraction", "k", "relative_error", "steps"},
                   {cells, cs, ks, errors, steps});
}

namespace {

/// Table 1 at a fraction between its entries: ln K quadratic in ln c through the three nearest
/// entries (the table is smooth in these variables: ln K changes by 3.5 over c = 0.05 … 0.5).
double table_k(double c) {
  std::size_t i = 1;
  while (i + 2 < kFractions.size() && kFractions[i + 1].c < c) ++i;
  double k = 0.0;
  for (std::size_t a = i - 1; a <= i + 1; ++a) {
    double w = 1.0;
    for (std::size_t b = i - 1; b <= i + 1; ++b)
      if (b != a)
        w *= (std::log(c) - std::log(kFractions[b].c)) /
             (std::log(kFractions[a].c) - std::log(kFractions[b].c));
    k += w * std::log(ref().value(kFractions[a].key));
  }
  return std::exp(k);
}

}  // namespace

// Why a bounce-back scheme misses 3 % where it does (meta.json drag_fine): the staircase
// circle's area is that of its solid nodes, not π r², and K is steep in c near dense packing
// (d ln K / d ln c ≈ 3 at c = 0.4). Per fraction on the 64-node cell: the solid fraction of the
// nodes, Table 1 at that fraction against the measured K, and K on two other staircases (the
// disc's centre moved by ¼ and ½ δx along both axes). Reported, not asserted.
TEST_P(SquareArray, Staircase) {
  const int n = 64;
  const std::string scheme = GetParam();
  // psm has no solid nodes (its boundary is B(ε) in the cut cells); galilean_invariant is the
  // non-shell scheme on a fixed disc (file comment).
  if (scheme != "bounce_back_non_shell") GTEST_SKIP() << "the non-shell staircase only";
  std::vector<double> cs, c_nodes, ks, k_at_nodes, k_quarter, k_half;
  for (const Fraction& f : kFractions) {
    const double k_ref = ref().value(f.key);
    const auto base = lbdem::verify::square_array(scheme, n, f.c, k_ref);
    const double cn = base.solid_nodes / double(n * n);
    const double quarter = lbdem::verify::square_array(scheme, n, f.c, k_ref, 0.25).k;
    const double half = lbdem::verify::square_array(scheme, n, f.c, k_ref, 0.5).k;
    const std::string tag = ", c = " + std::to_string(f.c).substr(0, 4) + ", cell 64 nodes";
    results().inform(scheme + ": solid fraction of the nodes" + tag, cn);
    results().inform(scheme + ": K / Table 1 at the nodes' solid fraction" + tag, base.k / table_k(cn));
    results().inform(scheme + ": K / Table 1, disc moved by (¼, ¼) δx" + tag, quarter / k_ref);
    results().inform(scheme + ": K / Table 1, disc moved by (½, ½) δx" + tag, half / k_ref);
    cs.push_back(f.c), c_nodes.push_back(cn), ks.push_back(base.k), k_at_nodes.push_back(table_k(cn));
    k_quarter.push_back(quarter), k_half.push_back(half);
  }
  results().series("square_array_staircase_" + scheme,
                   {"solid_fraction", "node_solid_fraction", "k", "k_table_at_node_fraction",
                    "k_quarter_shift", "k_half_shift"},
                   {cs, c_nodes, ks, k_at_nodes, k_quarter, k_half});
}

INSTANTIATE_TEST_SUITE_P(Schemes, SquareArray,
                         ::testing::Values("bounce_back_non_shell", "galilean_invariant", "psm", "ladd_shell"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });
