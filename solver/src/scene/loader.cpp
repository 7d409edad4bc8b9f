// Scene format v1 loader: JSON (SI) → Scene, strictly validated. `lbdem run`, `lbdem check`
// and the verification cases all come through here. Each field is validated from its row of
// the field table (fields.cpp: type, range, presence); this file holds the section structure
// and the rules that join several fields. Reference: scenes/README.md.
#include <array>
#include <cmath>
#include <sstream>

#include "lbdem/core/error.hpp"
#include "lbdem/scene/fields.hpp"
#include "lbdem/scene/load_steps.hpp"
#include "lbdem/scene/periodicity.hpp"
#include "lbdem/scene/perturbation.hpp"

namespace lbdem {
namespace {

using json = nlohmann::json;

template <class S>
S read_object(JsonObject o, const FieldTable<S>& t, S s = {}) {
  read_fields(o, s, t);
  o.finish();
  return s;
}

FluidScene read_fluid(JsonObject o) {
  FluidScene f;
  read_fields(o, f, fields::fluid());
  // Resolution: exactly two of {dx or cells_x, tau, dt}; eq. (2) gives the third.
  if (f.dx && f.cells_x) o.fail("dx", "give at most one of \"dx\" and \"cells_x\"");
  const int given = int(f.dx || f.cells_x) + int(f.tau.has_value()) + int(f.dt.has_value());
  if (given != 2)
    o.fail("tau",
           "give exactly two of the resolution (\"dx\" or \"cells_x\"), \"tau\" and \"dt\"; eq. (2) "
           "gives the third");
  if (auto c = o.optional_object("collision")) f = read_object(*c, fields::collision(), f);
  auto b = o.object("boundaries");
  for (int s = 0; s < 4; ++s) f.boundaries[s] = read_object(b.object(side_name(s)), fields::boundary());
  b.finish();
  // Periodicity must pair up: a periodic side needs a periodic opposite side.
  for (int axis = 0; axis < 2; ++axis) {
    bool lo = f.boundaries[2 * axis].type == FluidBoundary::Type::Periodic;
    bool hi = f.boundaries[2 * axis + 1].type == FluidBoundary::Type::Periodic;
    if (lo != hi)
      throw SceneError(
          b.child_path(side_name(2 * axis + (lo ? 1 : 0))),
          std::string("must be periodic because ") + side_name(2 * axis + (lo ? 0 : 1)) + " is periodic");
  }
  o.finish();
  return f;
}

Material read_material(JsonObject o, const std::string& name) {
  Material m;
  m.name = name;
  read_fields(o, m, fields::material());
  if (m.cn && m.damping_ratio) o.fail("cn", "give at most one of \"cn\" and \"damping_ratio\"");
  if (m.cs && m.shear_damping_ratio) o.fail("cs", "give at most one of \"cs\" and \"shear_damping_ratio\"");
  o.finish();
  return m;
}

void check_material(const SolidsScene& s, JsonObject& o, const std::string& name) {
  if (!s.materials.count(name))
    o.fail("material", "unknown material " + quoted_cut(name) + " (not in /solids/materials)");
}

Generator read_generator(JsonObject g, const SolidsScene& s) {
  Generator gen;
  read_fields(g, gen, fields::generator());
  check_material(s, g, gen.material);
  if (gen.type == Generator::Type::Hexagonal) {
    if (gen.spacing > 0 && gen.spacing < 2 * gen.radius * (1 - 1e-12))
      g.fail("spacing", "must be >= 2 * radius (discs would overlap)");
    if (auto c = g.optional_object("cavity")) gen = read_object(*c, fields::cavity(), gen);
  }
  g.finish();
  return gen;
}

Wall read_wall(JsonObject w, const SolidsScene& s) {
  Wall wall;
  read_fields(w, wall, fields::wall());
  for (const auto& other : s.walls)
    if (other.name == wall.name) w.fail("name", "duplicate wall name " + quoted_cut(wall.name));
  double n = std::hypot(wall.normal[0], wall.normal[1]);
  if (!(n > 0)) w.fail("normal", "must be a non-zero vector");
  wall.normal = {wall.normal[0] / n, wall.normal[1] / n};
  check_material(s, w, wall.material);
  if (auto m = w.optional_object("motion")) wall.motion = read_object(*m, fields::motion());
  w.finish();
  return wall;
}

SolidsScene read_solids(JsonObject o, std::uint64_t seed) {
  SolidsScene s;
  auto mats = o.object("materials");
  for (const auto& name : mats.keys()) s.materials[name] = read_material(mats.object(name), name);
  mats.finish();
  if (s.materials.empty()) mats.fail("", "at least one material is required");
  for (auto p : o.object_array("particles")) {
    Particle q;
    read_fields(p, q, fields::particle());
    check_material(s, p, q.material);
    p.finish();
    s.particles.push_back(q);
  }
  // At most this many discs in a scene, checked before a generator is expanded (issue 12: a
  // 100 000-entry generator array, or columns = rows = 1e5, would build 1e10 discs before any
  // later check): 1e7 discs hold about 4 GiB of DEM state (derived.cpp's 420 B a disc), and at
  // the ~1e7 disc steps per second of one core (benchmarks/dem_packing.cpp) one step of them
  // takes a second.
  constexpr double kMaxDiscs = 1e7;
  for (auto g : o.object_array("generators")) {
    s.generators.push_back(read_generator(g, s));
    const Generator& gen = s.generators.back();
    const double planned = gen.type == Generator::Type::Hexagonal ? double(gen.columns) * gen.rows
                           : gen.type == Generator::Type::Pair    ? 2.0
                                                                  : 1.0;
    if (double(s.particles.size()) + planned > kMaxDiscs)
      g.fail("", "more than 1e7 discs in the scene (about 4 GiB of DEM state, a second per step)");
    expand_generator(s.generators.back(), s);
    jitter_radii(s.particles, s.generators.back().first_particle, s.generators.back().radius_jitter, seed,
                 s.generators.size() - 1);
  }
  for (auto w : o.object_array("walls")) s.walls.push_back(read_wall(w, s));
  read_fields(o, s, fields::solids());
  if (s.dt && s.substeps) o.fail("dt", "give at most one of \"dt\" and \"substeps\"");
  if (auto r = o.optional_object("repulsion")) s = read_object(*r, fields::repulsion(), s);
  if (auto l = o.optional_object("lubrication")) {
    s = read_object(*l, fields::lubrication(), s);
    if (s.lubrication_min_gap >= s.lubrication_cutoff)
      o.fail("lubrication",
             "min_gap must be below cutoff (the correction F(h) − F(h_c) acts only for h < h_c)");
  }
  o.finish();
  return s;
}

LoadingStage read_stage(JsonObject o, const SolidsScene* solids, bool has_fluid) {
  LoadingStage st;
  read_fields(o, st, fields::stage());
  if (auto w = o.optional_object("walls")) {
    for (const auto& name : w->keys()) {
      bool known = false;
      if (solids)
        for (const auto& wall : solids->walls) known |= wall.name == name;
      if (!known) w->fail(name, "no wall named " + quoted_cut(name) + " in /solids/walls");
      st.walls[name] = read_object(w->object(name), fields::motion());
    }
    w->finish();
  }
  if (auto e = o.optional_object("excavate")) {
    st = read_object(*e, fields::excavation(), st);
    if (!solids) o.fail("excavate", "an excavation deletes discs: needs \"solids\"");
  }
  if (!st.duration && !st.axial_strain && !st.stress_tolerance && !st.kinetic_ratio && !st.unbalanced_ratio &&
      !st.flux_tolerance)
    o.fail("duration",
           "a stage needs an end: one of \"duration\", \"axial_strain\", \"stress_tolerance\", "
           "\"kinetic_ratio\", \"unbalanced_ratio\", \"flux_tolerance\"");
  if (st.frozen_fluid && (!has_fluid || !solids))
    o.fail("fluid", "\"frozen\" needs a scene with both \"fluid\" and \"solids\"");
  if (st.held_solids && (!has_fluid || !solids))
    o.fail("solids", "\"held\" needs a scene with both \"fluid\" and \"solids\"");
  if (st.held_solids && st.frozen_fluid)
    o.fail("solids", "\"held\" with \"fluid\": \"frozen\" would step nothing: the stage could never end");
  if (st.held_solids && st.axial_strain)
    o.fail("axial_strain",
           "the walls do not move while the solids are held: the strain could never be reached");
  if ((st.kinetic_ratio || st.unbalanced_ratio) && !solids)
    o.fail(st.kinetic_ratio ? "kinetic_ratio" : "unbalanced_ratio", "a static criterion needs \"solids\"");
  if ((st.kinetic_ratio || st.unbalanced_ratio) && st.held_solids)
    o.fail(st.kinetic_ratio ? "kinetic_ratio" : "unbalanced_ratio",
           "the solids are held: their static criteria do not change during the stage");
  if (st.flux_tolerance && !has_fluid) o.fail("flux_tolerance", "the flux is the fluid's: needs \"fluid\"");
  if (st.flux_tolerance && st.frozen_fluid)
    o.fail("flux_tolerance", "the fluid is frozen: its flux does not change during the stage");
  if (st.flux_tolerance && !(st.flux_window > 0.0))
    o.fail("flux_window", "flux_tolerance needs a window: flux_window > 0");
  if (!st.flux_tolerance && st.flux_window > 0.0)
    o.fail("flux_window", "flux_window without flux_tolerance has no meaning");
  if (!st.flux_tolerance && st.flux_sample_interval > 0.0)
    o.fail("flux_sample_interval", "flux_sample_interval without flux_tolerance has no meaning");
  if (st.flux_tolerance && st.flux_sample_interval > st.flux_window)
    o.fail("flux_sample_interval", "a sample interval longer than flux_window leaves the window without a sample");
  if (st.flux_tolerance && st.flux_sample_interval == 0.0) st.flux_sample_interval = st.flux_window / 200.0;
  o.finish();
  return st;
}

StopScene read_stop(JsonObject s, bool has_loading) {
  StopScene stop;
  read_fields(s, stop, fields::stop());
  if (!stop.time && !stop.steps && !stop.axial_strain && !stop.end_of_loading &&
      !stop.steady_velocity_tolerance)
    s.fail("",
           "a stop condition is required: time, steps, axial_strain, end_of_loading or "
           "steady_velocity_tolerance");
  if (stop.end_of_loading && !has_loading) s.fail("end_of_loading", "the scene has no loading stages");
  s.finish();
  return stop;
}

/// Every disc and wall point inside the box; generated discs named by their generator. On a
/// periodic DEM axis (scene/periodicity.hpp) the centre must lie in [0, L): the disc itself may
/// straddle the side.
void check_geometry(const Scene& sc) {
  const double lx = sc.domain.size[0], ly = sc.domain.size[1];
  if (!sc.solids) return;
  const auto& s = *sc.solids;
  const std::array<bool, 2> periodic = dem_periodicity(sc);
  auto outside = [&](int a, double centre, double radius) {
    const double length = sc.domain.size[a];
    if (periodic[a]) return !(centre >= 0 && centre < length);
    return centre - radius < 0 || centre + radius > length;
  };
  for (size_t i = 0; i < s.particles.size(); ++i) {
    const auto& p = s.particles[i];
    if (outside(0, p.position[0], p.radius) || outside(1, p.position[1], p.radius)) {
      std::ostringstream m;
      m.precision(6);
      m << "particle " << i << " at (" << p.position[0] << ", " << p.position[1] << ") with radius "
        << p.radius << " lies outside the domain [0, " << lx << "] x [0, " << ly << "]";
      throw SceneError(particle_path(s, i), m.str());
    }
  }
  for (size_t w = 0; w < s.walls.size(); ++w) {
    const auto& p = s.walls[w].point;
    if (p[0] < 0 || p[0] > lx || p[1] < 0 || p[1] > ly)
      throw SceneError("/solids/walls/" + std::to_string(w) + "/point",
                       "wall " + quoted_cut(s.walls[w].name) + ": point lies outside the domain");
  }
}

}  // namespace

Scene load_scene_json(const json& input, const std::vector<std::string>& overrides) {
  check_nesting(input);  // before the copy below, which recurses
  json j = input;
  apply_overrides(j, overrides);
  Scene sc;
  JsonObject root(j, "");
  read_fields(root, sc, fields::top());
  if (sc.schema_version != kSchemaVersion)
    root.fail("schema_version",
              "unsupported schema version (this lbdem reads version " + std::to_string(kSchemaVersion) + ")");
  sc.domain = read_object(root.object("domain"), fields::domain());
  if (auto f = root.optional_object("fluid")) sc.fluid = read_fluid(*f);
  if (auto s = root.optional_object("solids")) sc.solids = read_solids(*s, sc.seed);
  if (auto b = root.optional_object("bonds")) {
    if (!sc.solids) b->fail("", "bonds need a \"solids\" section");
    BondScene bonds;
    read_fields(*b, bonds, fields::bonds());
    if (!b->has("shear_strength")) bonds.shear_strength = bonds.normal_strength;
    b->finish();
    sc.bonds = bonds;
  }
  if (auto c = root.optional_object("coupling")) {
    if (!sc.fluid || !sc.solids) c->fail("", "coupling needs both \"fluid\" and \"solids\"");
    sc.coupling = read_object(*c, fields::coupling());
  } else if (sc.fluid && sc.solids && !sc.solids->particles.empty()) {
    sc.coupling = CouplingScene{};
  }
  for (auto st : root.object_array("loading")) {
    sc.loading.push_back(read_stage(st, sc.solids ? &*sc.solids : nullptr, sc.fluid.has_value()));
    for (size_t k = 0; k + 1 < sc.loading.size(); ++k)
      if (sc.loading[k].name == sc.loading.back().name) st.fail("name", "duplicate stage name");
    if (const auto& c = sc.loading.back().excavate_center;
        c && !((*c)[0] >= 0 && (*c)[0] <= sc.domain.size[0] && (*c)[1] >= 0 && (*c)[1] <= sc.domain.size[1]))
      throw SceneError("/loading/" + std::to_string(sc.loading.size() - 1) + "/excavate/center",
                       "the excavated circle's centre lies outside the domain");
  }
  if (sc.bonds && sc.bonds->install == BondScene::Install::AfterStage) {
    bool found = false;
    for (const auto& st : sc.loading) found |= st.name == sc.bonds->after_stage;
    if (!found)
      throw SceneError("/bonds/after_stage", "no loading stage named " + quoted_cut(sc.bonds->after_stage));
  }
  if (auto o = root.optional_object("output")) {
    read_fields(*o, sc.output, fields::output());
    if (auto fc = o->optional_object("force_coefficients")) {
      if (!sc.fluid || !sc.solids) fc->fail("", "force coefficients need a coupled scene (fluid and solids)");
      for (const auto& st : sc.loading)
        if (st.excavate_center)
          fc->fail("", "force coefficients follow the first discs by index, which an excavation (stage " +
                           quoted_cut(st.name) + ") renumbers");
      sc.output = read_object(*fc, fields::force_coefficients(), sc.output);
    }
    o->finish();
  }
  sc.stop = read_stop(root.object("stop"), !sc.loading.empty());
  root.finish();
  if (!sc.fluid && !sc.solids) throw SceneError("/", "a scene needs a \"fluid\" or a \"solids\" section");
  if (sc.solids && !sc.fluid && !sc.solids->dt)
    throw SceneError("/solids/dt", "a DEM-only scene needs the DEM time step \"dt\"");
  if (sc.solids && sc.fluid && sc.solids->dt && sc.fluid->dt) {
    double ratio = *sc.fluid->dt / *sc.solids->dt;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
      throw SceneError("/solids/dt", "the LBM step must be an integer multiple of the DEM step");
  }
  check_geometry(sc);
  sc.input = std::move(j);
  return sc;
}

Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  return load_scene_json(parse_scene_text(read_scene_text(path)), overrides);
}

}  // namespace lbdem
