// The rows of `/loading/<k>` (scene/fields.hpp; scenes/README.md, `loading`): a stage's end
// conditions — a duration, an axial strain, and the equilibrium condition (servo stresses within
// tolerance, the PFC static criteria kinetic/elastic energy and mean unbalanced / mean contact
// force, all held for settle_time), or a settled flux for the flow spin-up — and what runs during
// it (frozen fluid, held solids, Cundall local damping); `/loading/<k>/excavate`, the discs
// deleted when the stage begins. Cross-field rules in loader.cpp.
#include "lbdem/scene/fields.hpp"

namespace lbdem::fields {
namespace {

using P = Presence;
const Range kPositive = Range::positive();
const Range kNonNegative = Range::non_negative();
const Range kAny = Range::any();
constexpr const char* kFraction = "a strain or relative tolerance is a fraction in (0, 1]";

}  // namespace

const FieldTable<LoadingStage>& stage() {
  Field<LoadingStage> fluid_mode{
      FieldSpec{"fluid",
                FieldKind::Choice,
                P::Default,
                kAny,
                "",
                "",
                "coupled scenes: `frozen` holds the fluid and runs the DEM alone (buoyancy only)",
                {"coupled", "frozen"}},
      [](const LoadingStage& s) { return nlohmann::json(s.frozen_fluid ? "frozen" : "coupled"); },
      [](LoadingStage& s, const nlohmann::json& v) { s.frozen_fluid = v.get<std::string>() == "frozen"; }};
  Field<LoadingStage> solids_mode{
      FieldSpec{"solids",
                FieldKind::Choice,
                P::Default,
                kAny,
                "",
                "",
                "coupled scenes: `held` stops every disc and wall (v = ω = 0) and skips the DEM while "
                "the fluid runs coupled to the fixed bodies (the flow spin-up)",
                {"free", "held"}},
      [](const LoadingStage& s) { return nlohmann::json(s.held_solids ? "held" : "free"); },
      [](LoadingStage& s, const nlohmann::json& v) { s.held_solids = v.get<std::string>() == "held"; }};
  static const FieldTable<LoadingStage> t{
      "stage",
      "/loading/<k>",
      {field<&LoadingStage::name>("name", P::Required, kAny, "", "", "unique"),
       field<&LoadingStage::duration>("duration", P::Optional, kPositive, "s", "", "end after this long"),
       field<&LoadingStage::axial_strain>("axial_strain", P::Optional, Range{0.0, 1.0, true, false}, "",
                                          kFraction, "end when |ε_yy| >= value"),
       field<&LoadingStage::stress_tolerance>("stress_tolerance", P::Optional, Range{0.0, 1.0, true, false},
                                              "", kFraction,
                                              "end when every servo wall is within tol × target ..."),
       field<&LoadingStage::kinetic_ratio>(
           "kinetic_ratio", P::Optional, Range{0.0, 1.0, true, false}, "",
           "a ratio above 1 is a sample with more kinetic than elastic energy: not static",
           "... and (PFC static criterion) kinetic / elastic energy of the discs <= value ..."),
       field<&LoadingStage::unbalanced_ratio>(
           "unbalanced_ratio", P::Optional, Range{0.0, 1.0, true, false}, "",
           "a ratio above 1 is a mean unbalanced force above the mean contact force: not static",
           "... and mean |unbalanced force| of a free disc / mean |contact force| <= value ..."),
       field<&LoadingStage::settle_time>("settle_time", P::Default, kNonNegative, "s", "",
                                         "... every one given, for this long"),
       field<&LoadingStage::flux_tolerance>(
           "flux_tolerance", P::Optional, Range{0.0, 1.0, true, false}, "", kFraction,
           "end when the flux Σρu_x/(nx ny) has stayed within tol × its current value ..."),
       field<&LoadingStage::flux_window>("flux_window", P::Default, kNonNegative, "s", "",
                                         "... over the last flux_window (required with flux_tolerance)"),
       field<&LoadingStage::flux_sample_interval>(
           "flux_sample_interval", P::Default, kNonNegative, "s", "",
           "... sampled every flux_sample_interval of the stage (0 = flux_window / 200)"),
       field<&LoadingStage::max_duration>("max_duration", P::Default, kNonNegative, "s", "",
                                          "exit 3 if the stage has not ended by then; 0 = no limit"),
       field<&LoadingStage::local_damping>("local_damping", P::Default, Range{0.0, 1.0, false, true}, "",
                                           "α = 1 would cancel every force: α ∈ [0, 1)",
                                           "Cundall local damping α during the stage, F ← F − α|F| sign(v) "
                                           "per component (preparation); 0 = off"),
       fluid_mode, solids_mode}};
  return t;
}

const FieldTable<LoadingStage>& excavation() {
  static const FieldTable<LoadingStage> t{
      "excavate",
      "/loading/<k>/excavate",
      {field<&LoadingStage::excavate_center>("center", P::Required, kAny, "m", "",
                                             "centre of the circle excavated when the stage begins"),
       field<&LoadingStage::excavate_radius>(
           "radius", P::Required, kPositive, "m", "",
           "discs whose centre lies within it are deleted, with their contacts and bonds (not breaks)")}};
  return t;
}

}  // namespace lbdem::fields
