// Scene building (declare -> resolve -> bind) and the Stepper's fixed phase list.
#include <gmix/core/version.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/build_id.hpp>
#include <gmix/scene/scene.hpp>

#include "checkpoint.hpp"

#include "engine.hpp"
#include "insert.hpp"
#include "parallel.hpp"
#include <gmix/io/trajectory.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#ifndef GMIX_GIT_COMMIT
#define GMIX_GIT_COMMIT "unknown"
#endif

namespace fs = std::filesystem;

namespace gmix {

const char* phase_name(Phase p) {
    switch (p) {
    case Phase::integrate_pre:
        return "integrate_pre";
    case Phase::move_geometry:
        return "move_geometry";
    case Phase::neighbor:
        return "neighbor";
    case Phase::contact_kinematics:
        return "contact_kinematics";
    case Phase::contact_slots:
        return "contact_slots";
    case Phase::assemble:
        return "assemble";
    case Phase::body_forces:
        return "body_forces";
    case Phase::integrate_post:
        return "integrate_post";
    case Phase::observe:
        return "observe";
    case Phase::output:
        return "output";
    case Phase::count:
        break;
    }
    return "?";
}

int BindContext::history_id(const std::string& name) const {
    for (std::size_t h = 0; h < history->size(); ++h)
        if ((*history)[h].name == name) return static_cast<int>(h);
    throw Error(
        fmt::format("history column '{}' was not declared (declare it in declare())", name));
}

Schedule parse_schedule(Params& p, std::int64_t default_every) {
    Schedule s;
    const bool has_every = p.has("every");
    const auto interval = p.maybe<Real>(
        "interval", gt(0), "sample every this much simulated time (s), instead of every");
    if (has_every && interval) p.fail("give either 'every' (steps) or 'interval' (s), not both");
    if (interval) {
        p.consume("every");
        s.every_time = *interval;
    } else {
        s.every_steps = p.get<std::int64_t>("every", default_every, gt(0), "sample every N steps");
    }
    return s;
}

void BindContext::publish_pair_table(const std::string& name, std::vector<Real> table) const {
    if (table.size() != n_species() * n_species())
        throw Error(fmt::format("pair table '{}' has {} entries, expected {}", name, table.size(),
                                n_species() * n_species()));
    (*pair_tables)[name] = std::move(table);
}

const std::vector<Real>& BindContext::pair_table(const std::string& name) const {
    auto it = pair_tables->find(name);
    if (it == pair_tables->end())
        throw Error(fmt::format("pair table '{}' was not published (bind order?)", name));
    return it->second;
}

int BindContext::species_id(const std::string& name) const {
    for (std::size_t s = 0; s < species->size(); ++s)
        if ((*species)[s].name == name) return static_cast<int>(s);
    return -1;
}

struct ObserverEntry {
    Observer* obs = nullptr;
    std::string name, model;
    std::int64_t every = 1;
    Schedule sched;
    /// The one rule for every sampling path (run, offline analysis, timed advance): every
    /// `every` steps; the first sample (step 0 of a run, not of a restart) only if at_start;
    /// the last step of the run always if at_end.
    bool due(std::int64_t step, bool start, bool end) const {
        if (start) return sched.at_start || (end && sched.at_end);
        return step % every == 0 || (end && sched.at_end);
    }
};

struct Scene::Impl {
    Params root;
    PluginRegistry* reg = nullptr;
    BuildOptions opt;
    std::string name;
    std::vector<Species> species;
    ParticleStore P;
    ContactStore pp, pw;
    ContactEngine eng;
    std::vector<ComponentPtr> owned;
    std::vector<std::pair<ContactModel*, std::string>> models; // slot order
    std::vector<Geometry*> geoms;
    std::vector<std::string> geom_names, geom_models;
    std::vector<int> geom_species;
    Integrator* integ = nullptr;
    std::string integ_name;
    std::vector<ObserverEntry> observers;
    std::vector<HistorySpec> history;
    Real dt = 0, t_end = 0, t = 0;
    std::int64_t step = 0, total = 0;
    // t = t_origin + (step - origin_step) dt: (0, 0) unless a run continued with another dt
    Real t_origin = 0;
    std::int64_t origin_step = 0;
    Vec3 g{0, -9.81, 0};
    bool forces_valid = false;
    std::string dt_check = "error";
    Real min_steps = 8, warn_steps = 10, max_coupled_wdt = 1.0;
    Real rayleigh_fraction = 0; // > 0: dt from the Rayleigh time
    std::optional<Real> t_end_request;
    std::optional<std::int64_t> steps_request;
    Real v_check = 1.0, v_ref = 1.0;
    std::string dt_report;
    std::map<std::string, std::vector<Real>> pair_tables;
    // run-time checks
    std::int64_t check_every = 100;
    Real warn_overlap = 0.1, abort_overlap = 0.5, max_speed_factor = 20;
    Real max_overlap_seen = 0;
    std::int64_t overlap_warnings = 0;
    std::vector<PhaseOverlap> phases;
    std::size_t phase_now = 0;
    void record_overlaps();
    void run_checks();
    void dump_state(const std::string& why) const;
    std::string report;
    std::vector<std::string> warnings;
    RunSummary summary;
    std::uint64_t seed = 0;
    std::mt19937_64 rng;
    Inserter ins;
    std::vector<Real> planned_r, species_rmin;
    std::vector<int> planned_s;
    std::size_t inserted_total = 0;
    void maybe_insert();
    // checkpoints
    std::int64_t ck_every = 0;
    Real ck_minutes = 0;
    std::string ck_file = "checkpoint.h5";
    bool ck_at_signal = true, ck_at_end = false;
    std::int64_t first_step = 0; // step the run continued from (0: fresh)
    std::string restarted_from;
    /// Names of the composed components that do not save their state (empty: checkpointable).
    std::vector<std::string> not_checkpointable() const;
    StateMap state_map() const;
    /// What a restart must match: the resolved config without the keys a continuation may change.
    std::string restart_digest() const {
        return root.resolved_yaml_without({"time.end", "time.steps", "checkpoint"});
    }
    std::string checkpoint_path() const { return (fs::path(opt.out_dir) / ck_file).string(); }

    using PhaseTimes = std::array<double, static_cast<int>(Phase::count)>;
    std::vector<Geometry*> moving; // geometries with prescribed motion
    void compute_forces(bool allow_rebuild, PhaseTimes* ph = nullptr);
    /// One step of the fixed phase list (insertion, integrate_pre, move_geometry, forces,
    /// body_forces, integrate_post); adds the wall time of each phase to ph if given.
    void step_once(PhaseTimes* ph);
    /// Reorder the particles by neighbour cell (cache locality); contacts follow by renumbering.
    void sort_particles();
    std::vector<Index> order_, new_of_old_;
    std::vector<ContactModel*> model_ptrs_;
    bool fuse_slots = false; // kernel.fuse_slots
    std::int64_t sorts = 0;
    Real fastest_wall() const {
        Real v = 0;
        for (const Geometry* g : geoms) v = std::max(v, g->max_surface_speed());
        return v;
    }
    void body_forces();
    void check_finite() const;
    void build_report();
    void write_results(const RunSummary& s);
};

Scene::Scene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Scene::~Scene() = default;

ParticleStore& Scene::particles() {
    return impl_->P;
}
const ParticleStore& Scene::particles() const {
    return impl_->P;
}
const std::vector<Species>& Scene::species() const {
    return impl_->species;
}
const std::vector<Geometry*>& Scene::geometries() const {
    return impl_->geoms;
}
const ContactStore& Scene::pp_contacts() const {
    return impl_->pp;
}
const ContactStore& Scene::pw_contacts() const {
    return impl_->pw;
}
Real Scene::time() const {
    return impl_->t;
}
Real Scene::dt() const {
    return impl_->dt;
}
std::int64_t Scene::step() const {
    return impl_->step;
}
std::int64_t Scene::total_steps() const {
    return impl_->total;
}
std::size_t Scene::planned_particles() const {
    return std::max(impl_->planned_r.size(), particles().size());
}
Vec3 Scene::gravity() const {
    return impl_->g;
}
std::int64_t Scene::rebuilds() const {
    return impl_->eng.rebuilds;
}
const std::string& Scene::name() const {
    return impl_->name;
}
const std::vector<std::string>& Scene::geometry_names() const {
    return impl_->geom_names;
}
WallLoads Scene::geometry_loads(std::size_t g) const {
    const auto& L = impl_->eng.loads();
    return g < L.size() ? L[g] : WallLoads{};
}
std::string Scene::composition_report() const {
    return impl_->report;
}
std::string Scene::resolved_yaml() const {
    return impl_->root.resolved_yaml();
}
std::pair<std::size_t, std::size_t> Scene::active_contacts() const {
    return {impl_->eng.pp_batch.n, impl_->eng.pw_batch.n};
}

Real Scene::contact_potential_energy() const {
    Impl& m = *impl_;
    Real e = 0;
    const bool rot = m.P.has_rotation();
    ContactBatch bpp = m.eng.pp_batch.view(false, m.dt, m.pp, rot);
    ContactBatch bpw = m.eng.pw_batch.view(true, m.dt, m.pw, rot);
    for (const auto& [cm, nm] : m.models)
        e += cm->potential_energy(bpp) + cm->potential_energy(bpw);
    return e;
}

namespace {
/// Frames of an offline analysis: those at t <= until (the frames are in time order).
std::size_t analyzed_frames(const TrajectoryReader& tr, Real until) {
    std::size_t n = 0;
    while (n < tr.frames() && tr.times()[n] <= until) ++n;
    return n;
}
} // namespace

namespace {
std::string slots_text(unsigned s) {
    std::string out;
    const char* names[] = {"normal", "damping", "tangential", "rolling"};
    for (int k = 0; k < 4; ++k)
        if (s & (1u << k)) {
            if (!out.empty()) out += '+';
            out += names[k];
        }
    return out.empty() ? "none" : out;
}
int lowest_slot(unsigned s) {
    for (int k = 0; k < 32; ++k)
        if (s & (1u << k)) return k;
    return 32;
}
} // namespace

/// Signed distances (m) of the points x to element e of geometry g (negative: behind its
/// surface, inside its solid).
static std::vector<Real> distances_to(const Geometry& g, int e, const std::vector<Vec3>& x,
                                      const std::vector<Real>& r) {
    const std::vector<Index> el(x.size(), static_cast<Index>(e));
    std::vector<Real> d(x.size(), 0);
    std::vector<Vec3> n(x.size(), Vec3::Zero()), v(x.size(), Vec3::Zero());
    SphereBatch b;
    b.n = x.size();
    b.x = x.data();
    b.radius = r.data();
    b.element = el.data();
    SurfaceHits h{d.data(), n.data(), v.data()};
    if (b.n) g.query(b, h);
    return d;
}

/// No geometry may reach into another at the start (e.g. blades beyond the shell, a shaft
/// longer than the vessel): every vertex of a geometry's surface mesh must lie in front of
/// every element of the other geometries, within 1 um.
static void check_geometry_overlap(const std::vector<Geometry*>& geoms,
                                   const std::vector<std::string>& names,
                                   std::vector<Params>& params) {
    for (std::size_t a = 0; a < geoms.size(); ++a) {
        Mesh mesh;
        if (!geoms[a]->surface_mesh(mesh) || mesh.vertices.empty()) continue;
        const std::vector<Real> zero(mesh.vertices.size(), 0);
        for (std::size_t b = 0; b < geoms.size(); ++b) {
            if (b == a) continue;
            for (int e = 0; e < geoms[b]->elements(); ++e) {
                const std::vector<Real> d = distances_to(*geoms[b], e, mesh.vertices, zero);
                const auto worst = std::min_element(d.begin(), d.end());
                if (worst == d.end() || *worst > -1e-6) continue;
                const Vec3& x = mesh.vertices[static_cast<std::size_t>(worst - d.begin())];
                params[a].fail(fmt::format(
                    "geometry '{}' reaches {:.4g} m into geometry '{}' ({}) at ({:.4g}, {:.4g}, "
                    "{:.4g}) m at the start; the two must not overlap: check their sizes (radius, "
                    "length, vessel_radius, ...)",
                    names[a], -*worst, names[b], geoms[b]->element_name(e), x.x(), x.y(), x.z()));
            }
        }
    }
}

/// A checkpoint's particles and contacts must make sense before the run uses them as indices
/// or divides by them: a damaged or hand-edited file is refused with the record it breaks.
static void validate_loaded(const StateReader& r, const ParticleStore& P, std::size_t n_species,
                            const ContactStore& pp, const ContactStore& pw,
                            const std::vector<Geometry*>& geoms) {
    const std::size_t n = P.size();
    auto finite3 = [](const Vec3& a) { return std::isfinite(a.x() + a.y() + a.z()); };
    std::vector<std::int64_t> ids(P.id.begin(), P.id.end());
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
        r.fail("particles/id", "a particle id appears twice (file damaged?)");
    for (std::size_t k = 0; k < n; ++k) {
        if (!finite3(P.x[k]) || !finite3(P.v[k]) || !finite3(P.f[k]))
            r.fail("particles/x", fmt::format("particle id {} has a non-finite position, velocity "
                                              "or force (file damaged?)",
                                              P.id[k]));
        if (!(P.radius[k] > 0) || !std::isfinite(P.radius[k]) || !(P.mass[k] > 0) ||
            !std::isfinite(P.mass[k]) || !std::isfinite(P.inv_mass[k]))
            r.fail("particles/radius", fmt::format("particle id {} has radius {} m and mass {} kg "
                                                   "(must be positive; file damaged?)",
                                                   P.id[k], P.radius[k], P.mass[k]));
        if (P.species[k] < 0 || static_cast<std::size_t>(P.species[k]) >= n_species)
            r.fail("particles/species",
                   fmt::format("particle id {} has species {}, the config has {} species", P.id[k],
                               P.species[k], n_species));
        if (!P.omega.empty() && (!finite3(P.omega[k]) || !finite3(P.torque[k])))
            r.fail(
                "particles/omega",
                fmt::format("particle id {} has a non-finite angular velocity or torque", P.id[k]));
    }
    for (std::size_t c = 0; c < pp.size(); ++c)
        if (pp.i[c] < 0 || pp.j[c] < 0 || static_cast<std::size_t>(pp.i[c]) >= n ||
            static_cast<std::size_t>(pp.j[c]) >= n || pp.i[c] == pp.j[c])
            r.fail("contacts/pp/i", fmt::format("contact {} joins particles {} and {} of {} "
                                                "(file damaged?)",
                                                c, pp.i[c], pp.j[c], n));
    for (std::size_t c = 0; c < pw.size(); ++c) {
        const bool ok = pw.i[c] >= 0 && static_cast<std::size_t>(pw.i[c]) < n && pw.j[c] >= 0 &&
                        static_cast<std::size_t>(pw.j[c]) < geoms.size() && !pw.element.empty() &&
                        pw.element[c] >= 0 &&
                        pw.element[c] < geoms[static_cast<std::size_t>(pw.j[c])]->elements();
        if (!ok)
            r.fail("contacts/pw/i",
                   fmt::format("wall contact {} names particle {}, geometry {} "
                               "and element {}, which do not exist (file "
                               "damaged?)",
                               c, pw.i[c], pw.j[c], pw.element.empty() ? -1 : pw.element[c]));
    }
}

/// Memory the machine can give a new run (MemAvailable, bytes); 0 when unknown.
static double available_memory_bytes() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    double kb = 0;
    std::string unit;
    while (in >> key >> kb >> unit)
        if (key == "MemAvailable:") return kb * 1024.0;
    return 0;
}

std::unique_ptr<Scene> Scene::build(Params root, PluginRegistry& reg, const BuildOptions& opt) {
    auto m = std::make_unique<Impl>();
    m->root = root;
    m->reg = &reg;
    m->opt = opt;
    Params& R = m->root;
    const fs::path cfg_dir = fs::path(R.file()).parent_path();

    // plugins named by the config: a failure aborts before anything is built
    for (const auto& f : R.get<std::vector<std::string>>(
             "plugins", {}, any(), "extra plugin files (paths relative to the config file)")) {
        fs::path p(f);
        if (p.is_relative()) p = cfg_dir / p;
        try {
            reg.load(p.string());
        } catch (const PluginError& e) {
            throw PluginError(
                fmt::format("{} (listed under 'plugins:' in {})", e.what(), R.file()));
        }
    }
    m->name = R.get<std::string>("name", fs::path(R.file()).stem().string(), any(), "run name");
    if (m->name.empty() && !R.describing())
        R.fail_key("name", "the run name must not be empty (leave it out for the file's name)");
    m->seed = static_cast<std::uint64_t>(
        R.get<std::int64_t>("seed", 1, ge(0), "random seed (placement and any sampling)"));
    m->rng.seed(m->seed);

    const TrajectoryReader* off = opt.offline;
    if (off && R.has("time"))
        R.fail_key("time", "offline analysis takes the times of the trajectory's frames; remove "
                           "'time:'");
    Params T = R.child("time", "time stepping");
    if (!R.has("time") && !off)
        R.fail("missing required block 'time:' (give time.dt in s and time.end in s)");
    Params D = T.child("dt", "time step: a value (s) or {rayleigh_fraction: f}");
    if (off) {
        m->dt = off->dt();
        const std::size_t used = analyzed_frames(*off, opt.analyze_until);
        m->steps_request = used ? off->steps()[used - 1] : 0;
    } else if (D.is_map()) {
        m->rayleigh_fraction =
            D.get<Real>("rayleigh_fraction", 0.2, in_range_open_lo(0, 1),
                        "dt as a fraction of the Rayleigh time of the smallest particle");
    } else {
        m->dt = T.get<Real>("dt", gt(0), "time step (s), or {rayleigh_fraction: f}");
    }
    if (!off) {
        m->t_end_request = T.maybe<Real>("end", gt(0), "simulated time to run (s)");
        m->steps_request =
            T.maybe<std::int64_t>("steps", ge(0), "number of steps (instead of end)");
        if (m->t_end_request && m->steps_request)
            T.fail("give either time.end or time.steps, not both");
        if (!m->t_end_request && !m->steps_request) T.fail("missing time.end (s) or time.steps");
    }
    m->dt_check = T.choice("dt_check", "error", {"error", "warn"},
                           "too few steps per collision: stop (error) or only warn");
    m->min_steps = T.get<Real>("min_steps_per_collision", 8.0, gt(0),
                               "fewest time steps that must resolve the shortest collision");
    m->warn_steps = T.get<Real>("warn_steps_per_collision", 10.0, gt(0),
                                "warn when the shortest collision has fewer time steps");
    m->max_coupled_wdt = T.get<Real>(
        "max_coupled_omega_dt", 1.0, Bound{Bound::Kind::range, 1e-3, 2.0},
        "largest omega dt of the coupled tangential/rolling/rotation mode (stability limit 2)");
    m->v_check = T.get<Real>("v_check", 1.0, gt(0),
                             "reference impact speed for the collision check (m/s); the fastest "
                             "wall speed is used when larger");
    {
        Params K = R.child("checks", "run-time tripwires");
        m->check_every = K.get<std::int64_t>("every", 100, gt(0), "check the state every N steps");
        m->warn_overlap =
            K.get<Real>("warn_overlap", 0.1, gt(0), "warn when overlap / R* exceeds this");
        m->abort_overlap =
            K.get<Real>("abort_overlap", 0.5, gt(0), "stop when overlap / R* exceeds this");
        m->max_speed_factor = K.get<Real>("max_speed_factor", 20.0, gt(1),
                                          "stop when a particle is faster than this multiple of "
                                          "max(v_check, fastest wall speed)");
        m->ins.limits.memory_error =
            K.choice("memory", "error", {"error", "warn"},
                     "a run that would need more memory than the machine has available "
                     "(about 2.5 KiB per particle): stop at check (error) or only warn") == "error";
        m->ins.limits.available_bytes = available_memory_bytes();
        m->ins.limits.warnings = &m->warnings;
        m->ins.limits.abort_overlap = m->abort_overlap;
        m->eng.deep_ratio = K.get<Real>(
            "count_above", 0.3, gt(0),
            "count the contacts (once each) whose overlap / R* ever exceeds this, per phase");
        Real from = 0;
        for (Params q : K.list("phases", "named phases of the run for the overlap record, e.g. "
                                         "[{name: filling, until: 1.0}, {name: production}]")) {
            PhaseOverlap ph;
            ph.name = q.get<std::string>("name", any(), "phase name");
            const Real until = q.get<Real>("until", kInf, gt(0),
                                           "the phase ends at this time (s); the last: the end");
            if (q.describing()) continue;
            if (ph.name.empty()) q.fail_key("name", "a phase needs a non-empty name");
            for (const auto& o : m->phases)
                if (o.name == ph.name) q.fail_key("name", "phase '" + ph.name + "' is named twice");
            if (!m->phases.empty() && !std::isfinite(m->phases.back().t_to))
                q.fail_key("until", "only the last phase may leave out 'until'");
            if (until <= from)
                q.fail_key("until", fmt::format("phases must follow each other in time: {} s is "
                                                "not after the previous phase's end {} s",
                                                until, from));
            ph.t_from = from;
            ph.t_to = until;
            from = until;
            m->phases.push_back(ph);
        }
        if (m->phases.empty() || std::isfinite(m->phases.back().t_to)) {
            PhaseOverlap ph;
            ph.name = m->phases.empty() ? "run" : "after";
            ph.t_from = from;
            ph.t_to = kInf;
            m->phases.push_back(ph);
        }
    }

    {
        Params C = R.child("checkpoint", "checkpoint/restart (the file goes to the output folder)");
        m->ck_every =
            C.get<std::int64_t>("every", 0, ge(0), "write a checkpoint every N steps (0: never)");
        m->ck_minutes = C.get<Real>("wall_minutes", 0.0, ge(0),
                                    "write a checkpoint every M minutes of wall-clock time (0: "
                                    "never)");
        m->ck_file = C.get<std::string>("file", "checkpoint.h5", any(),
                                        "checkpoint file name in the output folder (replaced "
                                        "atomically each time)");
        m->ck_at_signal = C.get<bool>("at_signal", true, any(),
                                      "at SIGINT/SIGTERM write a checkpoint before stopping");
        m->ck_at_end = C.get<bool>("at_end", false, any(),
                                   "write a checkpoint after the last step (to extend the run "
                                   "later with a larger time.end)");
    }
    m->g = R.get<Vec3>("gravity", Vec3(0, -9.81, 0), any(), "gravitational acceleration (m/s^2)");

    // species
    for (Params s : R.list("species", "materials")) {
        s.set_component("species");
        Species sp;
        sp.name = s.get<std::string>("name", any(), "species name");
        if (sp.name.empty()) s.fail_key("name", "a species needs a non-empty name");
        sp.density = s.get<Real>("density", gt(0), "particle density (kg/m^3)");
        for (const auto& o : m->species)
            if (o.name == sp.name)
                s.fail_key("name", fmt::format("species '{}' defined twice", sp.name));
        m->species.push_back(sp);
    }
    if (m->species.empty() && off)
        for (std::size_t k = 0; k < off->species_names().size(); ++k)
            m->species.push_back({off->species_names()[k], k < off->species_density().size()
                                                               ? off->species_density()[k]
                                                               : 0.0});
    if (m->species.empty()) R.fail("missing 'species:' (a list of {name, density})");
    std::vector<std::string> species_names;
    for (const auto& s : m->species) species_names.push_back(s.name);

    Params N = R.child("neighbor", "neighbour search");
    const auto skin =
        N.maybe<Real>("skin", gt(0), "Verlet skin (m); default: half the mean radius");
    Params K = R.child("kernel", "kernel execution options");
    const bool fuse = K.get<bool>(
        "fuse_slots", false, any(),
        "run the contact models right after the kinematics of each thread's chunk (cache reuse; "
        "the kinematics phase time then includes the slots); false: separate, timed phases");
    const bool wall_bounds = N.get<bool>(
        "wall_bounds", true, any(),
        "query a geometry element only for particles near its bounding box (when the geometry "
        "gives one, e.g. the agitator blades)");
    const bool fine_grid =
        N.choice("grid", "plain", {"plain", "fine"},
                 "plain: cells of 2 R_max + skin, 27 per search; fine: cells of 2 R_min + skin, "
                 "each particle scans the cells its own reach R + R_max + skin needs") == "fine";
    const Real rebuild_fraction = N.get<Real>(
        "rebuild_fraction", 0.5, in_range_open_lo(0, 0.5),
        "rebuild when a particle (or a moving wall surface) moved more than this x skin since the "
        "last build; 0.5 is the largest safe value (two particles closing in)");
    const int sort_every = N.get<int>(
        "sort_every", 10, ge(0),
        "reorder the particles by neighbour cell every this many full rebuilds, for cache "
        "locality (0: never); results depend on it only through summation order");

    // geometry
    std::vector<Params> geo_params;
    for (Params gp : R.list("geometry", "walls and moving bodies")) {
        geo_params.push_back(gp);
        const std::string model = gp.get<std::string>("model", any(), "geometry plugin name");
        // unnamed geometries of one model: plane, plane_1, plane_2, ...
        std::string def = model;
        for (int k = 1;
             std::find(m->geom_names.begin(), m->geom_names.end(), def) != m->geom_names.end(); ++k)
            def = fmt::format("{}_{}", model, k);
        const bool named = gp.has("name");
        const std::string nm = gp.get<std::string>(
            "name", def, any(), "name in results (default: the model, then model_1, ...)");
        if (nm.empty()) gp.fail_key("name", "a geometry needs a non-empty name");
        if (named &&
            std::find(m->geom_names.begin(), m->geom_names.end(), nm) != m->geom_names.end())
            gp.fail_key("name", fmt::format("two geometries named '{}': give one a different "
                                            "name: (observers and the run summary refer to "
                                            "geometries by name)",
                                            nm));
        const std::string sp = gp.get<std::string>("species", m->species.front().name, any(),
                                                   "wall material (a species name)");
        int sid = -1;
        for (std::size_t s = 0; s < m->species.size(); ++s)
            if (m->species[s].name == sp) sid = static_cast<int>(s);
        if (sid < 0) gp.fail_key("species", fmt::format("unknown species '{}'", sp));
        ComponentPtr c = reg.create(Kind::geometry, model, gp);
        m->geoms.push_back(static_cast<Geometry*>(c.get()));
        m->geom_names.push_back(nm);
        m->geom_models.push_back(model);
        m->geom_species.push_back(sid);
        m->owned.push_back(std::move(c));
    }
    if (m->geoms.size() > 255) R.fail("more than 255 geometries");
    check_geometry_overlap(m->geoms, m->geom_names, geo_params);

    if (off && R.has("contact"))
        R.fail_key("contact", "offline analysis has no contacts (the trajectory holds only "
                              "particles); remove 'contact:'");
    // contact models (a map, or a list of maps, one per slot)
    if (R.has("contact")) {
        Params C = R.child("contact", "contact model(s)");
        std::vector<Params> items = C.is_sequence() ? C.elements() : std::vector<Params>{C};
        unsigned used = 0;
        std::vector<std::pair<int, std::pair<ContactModel*, std::string>>> tmp;
        for (Params cp : items) {
            const std::string model = cp.get<std::string>("model", any(), "contact plugin name");
            ComponentPtr c = reg.create(Kind::contact, model, cp);
            auto* cm = static_cast<ContactModel*>(c.get());
            const unsigned s = cm->slots();
            if (const ComponentInfo* info = reg.find(Kind::contact, model);
                info && (s & ~info->slots))
                cp.fail(fmt::format("contact model '{}' fills slot(s) {} beyond the slots it "
                                    "registered ({}): a plugin error, report it to its author",
                                    model, slots_text(s & ~info->slots), slots_text(info->slots)));
            if (s & used)
                cp.fail(fmt::format("contact model '{}' fills slot(s) {} already filled by another "
                                    "model; compose one model per slot",
                                    model, slots_text(s & used)));
            used |= s;
            tmp.push_back({lowest_slot(s), {cm, model}});
            m->owned.push_back(std::move(c));
        }
        std::stable_sort(tmp.begin(), tmp.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        for (auto& e : tmp) m->models.push_back(e.second);
        if (!m->models.empty() && !(used & slot_normal))
            C.fail("no contact model fills the 'normal' slot");
    }

    // integrator
    {
        Params ip = R.child("integrator", "time integrator");
        m->integ_name = ip.get<std::string>("model", "velocity_verlet", any(), "integrator plugin");
        ComponentPtr c = reg.create(Kind::integrator, m->integ_name, ip);
        m->integ = static_cast<Integrator*>(c.get());
        m->owned.push_back(std::move(c));
    }

    // observers
    for (Params op : R.list("observers", "observer plugins")) {
        ObserverEntry e;
        e.model = op.get<std::string>("model", any(), "observer plugin name");
        e.name = op.get<std::string>("name", e.model, any(), "group name in results.h5");
        if (e.name.empty() || e.name.find('/') != std::string::npos)
            op.fail_key("name", "an observer needs a non-empty name without '/' (its group in "
                                "results.h5)");
        for (const auto& o : m->observers)
            if (o.name == e.name)
                op.fail_key("name", fmt::format("two observers named '{}': give one a different "
                                                "'name:'",
                                                e.name));
        ComponentPtr c = reg.create(Kind::observer, e.model, op);
        e.obs = static_cast<Observer*>(c.get());
        m->observers.push_back(e);
        m->owned.push_back(std::move(c));
    }

    // particles
    if (off) {
        if (R.has("particles"))
            R.fail_key("particles", "offline analysis reads the particles from the trajectory; "
                                    "remove 'particles:'");
    } else {
        std::vector<Params> groups = R.list("particles", "particle groups to place or insert");
        if (groups.empty()) R.fail("missing 'particles:' (a list of particle groups)");
        m->ins.parse(groups, m->species, m->rng);
        m->ins.place_initial(m->geoms, m->P, m->species, m->rng);
    }
    R.get<std::string>("description", "", any(), "free text");
    R.finish();

    // ---- declare
    Requirements req;
    std::vector<std::string> owners;
    for (auto& c : m->owned) {
        const std::size_t h0 = req.history.size(), c0 = req.columns.size();
        c->declare(req);
        (void)c0;
        for (std::size_t h = h0; h < req.history.size(); ++h) {
            for (std::size_t q = 0; q < h0; ++q)
                if (req.history[q].name == req.history[h].name)
                    throw ConfigError(
                        fmt::format("history column '{}' declared twice", req.history[h].name));
        }
    }
    // ---- resolve
    if (req.rotation) m->P.enable_rotation();
    for (const auto& col : req.columns) m->P.add_column(col.name, col.type, "component");
    m->history = req.history;
    m->pp.set_specs(m->history);
    m->pw.set_specs(m->history);
    if (m->P.has_rotation()) {
        for (std::size_t k = 0; k < m->P.size(); ++k) {
            m->P.inertia[k] = 0.4 * m->P.mass[k] * m->P.radius[k] * m->P.radius[k];
            m->P.inv_inertia[k] = 1.0 / m->P.inertia[k];
        }
    }
    Real rsum = 0;
    std::vector<Real> planned = m->ins.planned_radius();
    if (off && off->frames()) {
        TrajectoryFrame last;
        off->read(off->frames() - 1, last);
        planned = last.radius;
        m->planned_s.assign(last.species.begin(), last.species.end());
    }
    for (Real r : planned) rsum += r;
    const Real rmean = planned.empty() ? 1e-3 : rsum / static_cast<Real>(planned.size());
    m->eng.skin = skin ? *skin : 0.5 * rmean;
    m->eng.sort_every = sort_every;
    m->eng.use_bounds = wall_bounds;
    m->eng.fine_grid = fine_grid;
    m->eng.rebuild_fraction = rebuild_fraction;
    m->fuse_slots = fuse;
    if (!skin) N.get<Real>("skin", m->eng.skin, gt(0), "");

    // ---- every needed pair table has a provider
    for (const auto& need : req.needs)
        if (std::find(req.provides.begin(), req.provides.end(), need) == req.provides.end())
            throw ConfigError(fmt::format(
                "{}: a composed contact model needs the per-pair table '{}' that no composed "
                "model provides; compose a normal model that provides it (e.g. hertz)",
                R.file(), need));

    // ---- bind: contact models first, in slot order (providers before users of pair tables)
    BindContext ctx;
    ctx.particles = &m->P;
    ctx.species = &m->species;
    ctx.geometries = &m->geoms;
    ctx.geometry_species = &m->geom_species;
    ctx.history = &m->history;
    ctx.gravity = m->g;
    ctx.out_dir = opt.out_dir;
    ctx.pair_tables = &m->pair_tables;
    m->planned_r = planned;
    if (!off) m->planned_s = m->ins.planned_species();
    m->species_rmin = m->ins.species_r_min(m->species.size());
    if (off) {
        m->species_rmin.assign(m->species.size(), kInf);
        for (std::size_t k = 0; k < planned.size(); ++k) {
            const auto sp = static_cast<std::size_t>(m->planned_s[k]);
            if (sp < m->species_rmin.size())
                m->species_rmin[sp] = std::min(m->species_rmin[sp], planned[k]);
        }
    }
    ctx.planned_radius = &m->planned_r;
    ctx.planned_species = &m->planned_s;
    ctx.species_r_min = &m->species_rmin;
    for (auto& [cm, nm] : m->models) cm->bind(ctx);

    // ---- time step: explicit, or a fraction of the Rayleigh time; then the resolution check
    m->v_ref = std::max(m->v_check, m->fastest_wall());
    TimeScales ts;
    std::string details;
    for (const auto& [cm, nm] : m->models) {
        const TimeScales t = cm->time_scales(m->v_ref);
        if (!t.defined() && t.none_because.empty() && !planned.empty())
            throw ConfigError(fmt::format(
                "{}: contact model '{}' reports no time scale (Rayleigh or collision time) to "
                "the time-step check and gives no reason; its time_scales() must return them or "
                "TimeScales::none(\"why\")",
                R.file(), nm));
        if (!t.defined() && !t.none_because.empty()) details += "  " + t.none_because + "\n";
        ts.rayleigh = std::min(ts.rayleigh, t.rayleigh);
        ts.coupled_omega = std::max(ts.coupled_omega, t.coupled_omega);
        if (t.collision < ts.collision) {
            ts.collision = t.collision;
            ts.overlap_ratio = t.overlap_ratio;
        }
        if (!t.detail.empty()) details += "  " + t.detail + "\n";
    }
    if (m->rayleigh_fraction > 0) {
        if (!std::isfinite(ts.rayleigh))
            T.fail("time.dt: {rayleigh_fraction} needs a contact model with a Rayleigh time (e.g. "
                   "hertz); give time.dt in s instead");
        m->dt = m->rayleigh_fraction * ts.rayleigh;
    }
    m->total = m->steps_request
                   ? *m->steps_request
                   : static_cast<std::int64_t>(std::llround(*m->t_end_request / m->dt));
    if (m->t_end_request && m->total < 1) T.fail_key("end", "shorter than one time step");
    m->t_end = static_cast<Real>(m->total) * m->dt;
    {
        std::string r = "  time step: dt = " + fmt::format("{:.4g} s", m->dt);
        if (m->rayleigh_fraction > 0)
            r += fmt::format(" = {} x Rayleigh time {:.4g} s", m->rayleigh_fraction, ts.rayleigh);
        else if (std::isfinite(ts.rayleigh))
            r +=
                fmt::format(" ({:.3g} x Rayleigh time {:.4g} s)", m->dt / ts.rayleigh, ts.rayleigh);
        r += fmt::format(", {} steps, t_end = {:.6g} s\n", m->total, m->t_end);
        if (std::isfinite(ts.collision))
            r +=
                fmt::format("  collision check at v_ref = {:.3g} m/s (v_check {:.3g}, fastest wall "
                            "{:.3g}): shortest collision {:.4g} s = {:.1f} steps (min {}), peak "
                            "overlap {:.3g} R*\n",
                            m->v_ref, m->v_check, m->fastest_wall(), ts.collision,
                            ts.collision / m->dt, m->min_steps, ts.overlap_ratio);
        if (ts.coupled_omega > 0)
            r += fmt::format("  coupled tangential/rolling/rotation mode at v_ref: omega dt = "
                             "{:.3g} (stable below 2; error above time.max_coupled_omega_dt = "
                             "{}, warning above 0.8 x that)\n",
                             ts.coupled_omega * m->dt, m->max_coupled_wdt);
        const Real step_disp = m->v_ref * m->dt;
        if (!m->models.empty())
            r += fmt::format("  skin check: skin {:.4g} m, v_ref dt = {:.4g} m per step: a rebuild "
                             "at most every {:.0f} steps at v_ref (max displacement skin/2)\n",
                             m->eng.skin, step_disp, std::floor(0.5 * m->eng.skin / step_disp));
        m->dt_report = r + details;
    }
    if (std::isfinite(ts.collision)) {
        const Real spc = ts.collision / m->dt;
        if (spc < m->min_steps) {
            const std::string msg = fmt::format(
                "time.dt = {:.4g} s resolves the shortest collision (t_c = {:.4g} s at {:.3g} m/s) "
                "with only {:.2f} steps (need >= {}): use time.dt <= {:.4g} s, soften the "
                "contact, or set time.dt_check: warn",
                m->dt, ts.collision, m->v_ref, spc, m->min_steps, ts.collision / m->min_steps);
            if (m->dt_check == "error") throw ConfigError(fmt::format("{}: {}", R.file(), msg));
            m->warnings.push_back(msg);
        } else if (spc < m->warn_steps) {
            m->warnings.push_back(fmt::format(
                "the shortest collision (t_c = {:.4g} s at {:.3g} m/s) is resolved with {:.2f} "
                "steps (< time.warn_steps_per_collision = {}): restitution and overlaps are a few "
                "per cent off",
                ts.collision, m->v_ref, spc, m->warn_steps));
        }
    }
    if (ts.coupled_omega > 0) {
        const Real wdt = ts.coupled_omega * m->dt;
        if (wdt > m->max_coupled_wdt) {
            const std::string msg = fmt::format(
                "time.dt = {:.4g} s is too long for the coupled tangential/rolling/rotation mode "
                "of the contacts (omega = {:.4g} rad/s at the peak overlap at {:.3g} m/s, faster "
                "than the normal mode): omega dt = {:.3g} > time.max_coupled_omega_dt = {} "
                "(velocity Verlet is unstable at 2): use time.dt <= {:.4g} s or set "
                "time.dt_check: warn",
                m->dt, ts.coupled_omega, m->v_ref, wdt, m->max_coupled_wdt,
                m->max_coupled_wdt / ts.coupled_omega);
            if (m->dt_check == "error") throw ConfigError(fmt::format("{}: {}", R.file(), msg));
            m->warnings.push_back(msg);
        } else if (wdt > 0.8 * m->max_coupled_wdt) {
            m->warnings.push_back(fmt::format(
                "the coupled tangential/rolling/rotation mode has omega dt = {:.3g} (> 0.8 x "
                "time.max_coupled_omega_dt = {}): tangential forces are resolved coarsely",
                wdt, m->max_coupled_wdt));
        }
    }
    if (ts.overlap_ratio > m->warn_overlap)
        m->warnings.push_back(
            fmt::format("the peak overlap of the reference collision at {:.3g} m/s "
                        "is {:.3g} R* (> {}): stiffer contacts or lower speeds "
                        "keep overlaps small",
                        m->v_ref, ts.overlap_ratio, m->warn_overlap));

    ctx.dt = m->dt;
    ctx.t_end = m->t_end;
    std::vector<std::pair<std::string, std::string>> obs_names;
    for (const auto& e : m->observers) obs_names.push_back({e.name, e.model});
    ctx.geometry_names = &m->geom_names;
    ctx.observers = &obs_names;
    for (auto& c : m->owned) {
        bool is_model = false;
        for (auto& [cm, nm] : m->models) is_model |= (static_cast<Component*>(cm) == c.get());
        if (is_model) continue;
        ctx.self_observer = -1;
        for (std::size_t k = 0; k < m->observers.size(); ++k)
            if (static_cast<Component*>(m->observers[k].obs) == c.get())
                ctx.self_observer = static_cast<int>(k);
        c->bind(ctx);
    }
    ctx.observers = nullptr;
    ctx.self_observer = -1;
    for (std::size_t o = 0; o < m->observers.size(); ++o) {
        ObserverEntry& e = m->observers[o];
        e.sched = e.obs->schedule();
        if (e.sched.every_steps > 0)
            e.every = e.sched.every_steps;
        else if (e.sched.every_time > 0)
            e.every = std::max<std::int64_t>(1, std::llround(e.sched.every_time / m->dt));
        else
            e.every = 1;
        if (e.sched.every_time > 0 && e.sched.every_time < 0.5 * m->dt)
            throw ConfigError(fmt::format(
                "{}: observer '{}' has interval {} s, shorter than the time step dt = {:.4g} s: "
                "give an interval of at least dt (or every: 1 for every step)",
                R.file(), e.name, e.sched.every_time, m->dt));
        if (e.sched.from > 0 && e.sched.from >= m->t_end)
            throw ConfigError(fmt::format(
                "{}: observer '{}' has {} = {} s, at or after the end of the run (t_end = {:.6g} "
                "s): it would measure nothing; lower {} or raise time.end",
                R.file(), e.name, e.sched.from_key, e.sched.from, m->t_end, e.sched.from_key));
    }
    for (Geometry* g : m->geoms)
        if (g->max_surface_speed() > 0) m->moving.push_back(g);
    if (m->ck_every > 0 || m->ck_minutes > 0 || m->ck_at_end || opt.stop_at >= 0) {
        const auto bad = m->not_checkpointable();
        if (!bad.empty())
            throw ConfigError(fmt::format(
                "{}: checkpoint: asks for checkpoints, but {} cannot save its state; remove it or "
                "the checkpoint: block",
                R.file(), fmt::join(bad, ", ")));
        if (opt.out_dir.empty() && !opt.check_only)
            throw ConfigError(fmt::format("{}: checkpoint: needs an output folder", R.file()));
    }
    m->build_report();
    for (const auto& w : m->warnings) std::fprintf(stderr, "gmix: warning: %s\n", w.c_str());
    return std::unique_ptr<Scene>(new Scene(std::move(m)));
}

void Scene::Impl::build_report() {
    std::string r;
    r += fmt::format("composition report for '{}'\n", name);
    std::vector<std::size_t> per(species.size(), 0);
    for (auto s : P.species) ++per[static_cast<std::size_t>(s)];
    r += ins.report(species);
    r += fmt::format("  particles now: {}", P.size());
    for (std::size_t s = 0; s < species.size(); ++s)
        r += fmt::format("{}{} {}", s ? ", " : " (", species[s].name, per[s]);
    r += ")\n";
    std::size_t tot = 0;
    std::string cols;
    for (const auto& [nm, b] : P.column_bytes()) {
        cols += fmt::format(" {} {}", nm, b);
        tot += b;
    }
    r += fmt::format("  fields (bytes/particle):{} = {}\n", cols, tot);
    {
        const std::size_t np = std::max(P.size(), planned_r.size());
        const std::size_t bc = pp.bytes_per_contact() + 15 * 8; // store row + batch columns
        r += fmt::format(
            "  memory estimate: {} particles x {} B + ~{} contact candidates x {} B = {:.1f} MB "
            "(assumes ~12 candidates per particle)\n",
            np, tot, 12 * np, bc, (np * tot + 12.0 * np * bc) / 1e6);
    }
    r += fmt::format("  rotation: {}\n", P.has_rotation() ? "yes (omega, torque, inertia)" : "no");
    std::string hs;
    for (const auto& h : history) hs += fmt::format(" {} {}", h.name, h.width * 8);
    r +=
        fmt::format("  contact history (bytes/contact):{} (store total {} incl. key and indices)\n",
                    hs.empty() ? " none" : hs, pp.bytes_per_contact());
    r += dt_report;
    r += fmt::format("  checks every {} steps: warn above {} R* overlap, stop above {} R*, stop "
                     "above {:.3g} m/s\n",
                     check_every, warn_overlap, abort_overlap, max_speed_factor * v_ref);
    auto line = [&](Phase p, const std::string& what) {
        r += fmt::format("  phase {:<19} {}\n", phase_name(p), what);
    };
    line(Phase::integrate_pre, integ_name);
    std::string mg;
    for (std::size_t k = 0; k < geoms.size(); ++k)
        if (geoms[k]->max_surface_speed() > 0) mg += (mg.empty() ? "" : ", ") + geom_names[k];
    line(Phase::move_geometry, mg.empty() ? "(none)" : mg);
    if (models.empty()) {
        line(Phase::neighbor, "(none: no contact model)");
        line(Phase::contact_kinematics, "(none)");
        line(Phase::contact_slots, "(none)");
        line(Phase::assemble, "(none)");
    } else {
        line(Phase::neighbor, fmt::format("kernel cell grid, skin {:.4g} m", eng.skin));
        std::string gs;
        for (std::size_t k = 0; k < geoms.size(); ++k)
            gs += fmt::format("{}{} ({}, {} elements)", k ? ", " : "", geom_names[k],
                              geom_models[k], geoms[k]->elements());
        line(Phase::contact_kinematics,
             fmt::format("kernel: particle-particle{}",
                         gs.empty() ? "" : "; particle-geometry: " + gs));
        std::string ms;
        for (const auto& [cm, nm] : models)
            ms += fmt::format("{}{} [{}]", ms.empty() ? "" : " -> ", nm, slots_text(cm->slots()));
        line(Phase::contact_slots, ms);
        line(Phase::assemble, "kernel (fixed order)");
    }
    line(Phase::body_forces, g.squaredNorm() > 0
                                 ? fmt::format("gravity ({}, {}, {}) m/s^2", g.x(), g.y(), g.z())
                                 : "(none)");
    line(Phase::integrate_post, integ_name);
    std::string os;
    for (const auto& o : observers)
        os += fmt::format("{}{} ({}, every {} steps)", os.empty() ? "" : ", ", o.name, o.model,
                          o.every);
    line(Phase::observe, os.empty() ? "(none)" : os);
    line(Phase::output, opt.out_dir.empty() ? "(none)" : "results.h5 and resolved.yaml at the end");
    for (const auto& c : owned) {
        const std::string s = c->report();
        if (!s.empty()) r += s + (s.back() == '\n' ? "" : "\n");
    }
    report = r;
}

void Scene::Impl::maybe_insert() {
    if (!ins.due(t)) return;
    inserted_total += ins.insert_due(t, geoms, P, species, rng, g);
}

void Scene::Impl::body_forces() {
    if (g.squaredNorm() == 0) return;
    const auto n = static_cast<std::ptrdiff_t>(P.size());
#pragma omp parallel for schedule(static) if (P.size() > par::kMinWork)
    for (std::ptrdiff_t a = 0; a < n; ++a)
        P.f[static_cast<std::size_t>(a)] += P.mass[static_cast<std::size_t>(a)] * g;
}

void Scene::Impl::compute_forces(bool allow_rebuild, PhaseTimes* ph) {
    using clock = std::chrono::steady_clock;
    auto lap = [&, last = ph ? clock::now() : clock::time_point{}](Phase p) mutable {
        if (!ph) return;
        const auto now = clock::now();
        (*ph)[static_cast<std::size_t>(p)] += std::chrono::duration<double>(now - last).count();
        last = now;
    };
    for (auto& f : P.f) f.setZero();
    if (P.has_rotation())
        for (auto& tq : P.torque) tq.setZero();
    if (models.empty()) return;
    if (allow_rebuild) {
        const int r = eng.needs_rebuild(P, geoms, t);
        if (r == 2 && eng.sort_every > 0 && eng.rebuilds % eng.sort_every == 0) sort_particles();
        if (r == 2) eng.rebuild(P, geoms, t, pp, pw);
        if (r == 1) eng.rebuild_walls(P, geoms, t, pw);
    }
    lap(Phase::neighbor);
    model_ptrs_.clear();
    for (auto& [cm, nm] : models) model_ptrs_.push_back(cm);
    eng.kinematics(P, geoms, geom_species, static_cast<int>(species.size()), pp, pw,
                   fuse_slots ? &model_ptrs_ : nullptr, dt);
    lap(Phase::contact_kinematics);
    if (!fuse_slots) {
        const bool rot = P.has_rotation();
        ContactBatch bpp = eng.pp_batch.view(false, dt, pp, rot);
        ContactBatch bpw = eng.pw_batch.view(true, dt, pw, rot);
        eng.compute_slots(model_ptrs_, bpp);
        eng.compute_slots(model_ptrs_, bpw);
    }
    lap(Phase::contact_slots);
    eng.assemble(P, geoms);
    lap(Phase::assemble);
}

void Scene::Impl::sort_particles() {
    eng.spatial_order(P, order_);
    new_of_old_.resize(order_.size());
    bool same = true;
    for (std::size_t k = 0; k < order_.size(); ++k) {
        new_of_old_[static_cast<std::size_t>(order_[k])] = static_cast<Index>(k);
        same = same && order_[k] == static_cast<Index>(k);
    }
    if (same) return;
    P.permute(order_);
    pp.renumber(new_of_old_, false);
    pw.renumber(new_of_old_, true);
    ++sorts;
}

void Scene::Impl::step_once(PhaseTimes* ph) {
    using clock = std::chrono::steady_clock;
    clock::time_point last = ph ? clock::now() : clock::time_point{};
    auto lap = [&](Phase p) {
        if (!ph) return;
        const auto now = clock::now();
        (*ph)[static_cast<std::size_t>(p)] += std::chrono::duration<double>(now - last).count();
        last = now;
    };
    maybe_insert();
    integ->pre(P, dt);
    lap(Phase::integrate_pre); // insertion counts with the first phase
    const Real t0 = t;
    for (Geometry* g : moving) g->advance(t0, dt);
    ++step;
    t = t_origin + static_cast<Real>(step - origin_step) * dt;
    lap(Phase::move_geometry);
    compute_forces(true, ph); // times neighbor .. assemble itself
    if (!models.empty()) record_overlaps();
    if (ph) last = clock::now();
    body_forces();
    lap(Phase::body_forces);
    integ->post(P, dt);
    lap(Phase::integrate_post);
}

void Scene::Impl::check_finite() const {
    const bool rot = P.has_rotation();
    for (std::size_t a = 0; a < P.size(); ++a) {
        const char* what = !P.x[a].allFinite()                ? "position"
                           : !P.v[a].allFinite()              ? "velocity"
                           : !P.f[a].allFinite()              ? "force"
                           : (rot && !P.omega[a].allFinite()) ? "angular velocity"
                                                              : nullptr;
        if (what) {
            dump_state("non-finite state");
            throw RuntimeError(fmt::format(
                "particle id {} has a non-finite {} at step {} (t = {:.6g} s): the simulation "
                "became unstable; reduce time.dt (now {:.4g} s) or check the contact stiffness",
                P.id[a], what, step, t, dt));
        }
    }
}

void Scene::Impl::record_overlaps() {
    const auto& o = eng.overlap_stats();
    while (phase_now + 1 < phases.size() && t > phases[phase_now].t_to + 1e-12 * dt) ++phase_now;
    PhaseOverlap& ph = phases[phase_now];
    ++ph.steps;
    auto pos = [&](std::size_t a) {
        return fmt::format("({:.4g}, {:.4g}, {:.4g}) m", P.x[a].x(), P.x[a].y(), P.x[a].z());
    };
    if (o.max_pp > ph.max_pp && o.at_pp >= 0) {
        const BatchData& B = eng.pp_batch;
        const auto k = static_cast<std::size_t>(o.at_pp);
        const auto a = static_cast<std::size_t>(B.i[k]), b = static_cast<std::size_t>(B.j[k]);
        ph.where_pp = fmt::format("{:.3g} R*: particle id {} (r = {:.4g} m) at {} and id {} (r = "
                                  "{:.4g} m), t = {:.6g} s",
                                  o.max_pp, P.id[a], P.radius[a], pos(a), P.id[b], P.radius[b], t);
    }
    if (o.max_pw > ph.max_pw && o.at_pw >= 0) {
        const BatchData& B = eng.pw_batch;
        const auto k = static_cast<std::size_t>(o.at_pw);
        const auto a = static_cast<std::size_t>(B.i[k]);
        const auto g = static_cast<std::size_t>(B.j[k]);
        ph.where_pw = fmt::format(
            "{:.3g} R*: particle id {} (r = {:.4g} m) at {} on geometry '{}' {}, t = {:.6g} s",
            o.max_pw, P.id[a], P.radius[a], pos(a), geom_names[g],
            geoms[g]->element_name(pw.element[static_cast<std::size_t>(B.row[k])]), t);
    }
    ph.max_pp = std::max(ph.max_pp, o.max_pp);
    ph.max_pw = std::max(ph.max_pw, o.max_pw);
    ph.deep_pp += o.deep_pp;
    ph.deep_pw.resize(o.deep_pw.size(), 0);
    for (std::size_t g = 0; g < o.deep_pw.size(); ++g) ph.deep_pw[g] += o.deep_pw[g];
    const Real mx = std::max(o.max_pp, o.max_pw);
    max_overlap_seen = std::max(max_overlap_seen, mx);
    if (mx > abort_overlap) run_checks(); // names the contact and stops
}

void Scene::Impl::run_checks() {
    check_finite();
    const Real vmax = max_speed_factor * v_ref;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const Real sp = P.v[a].norm();
        if (sp > vmax) {
            dump_state("speed tripwire");
            throw RuntimeError(fmt::format(
                "particle id {} moves at {:.4g} m/s at step {} (t = {:.6g} s), more than "
                "checks.max_speed_factor = {} x {:.3g} m/s: the run is unstable (reduce time.dt, "
                "now {:.4g} s) or the limit is too low",
                P.id[a], sp, step, t, max_speed_factor, v_ref, dt));
        }
    }
    auto scan = [&](const BatchData& B, bool wall) {
        for (std::size_t k = 0; k < B.n; ++k) {
            const Real r = B.overlap[k] / B.rstar[k];
            if (r <= warn_overlap) {
                max_overlap_seen = std::max(max_overlap_seen, r);
                continue;
            }
            max_overlap_seen = std::max(max_overlap_seen, r);
            const std::size_t a = static_cast<std::size_t>(B.i[k]);
            const std::string other =
                wall ? fmt::format("geometry '{}' element {}",
                                   geom_names[static_cast<std::size_t>(B.j[k])],
                                   geoms[static_cast<std::size_t>(B.j[k])]->element_name(
                                       pw.element[static_cast<std::size_t>(B.row[k])]))
                     : fmt::format("particle id {}", P.id[static_cast<std::size_t>(B.j[k])]);
            if (r > abort_overlap) {
                dump_state("overlap tripwire");
                throw RuntimeError(fmt::format(
                    "overlap {:.3g} R* between particle id {} and {} at step {} (t = {:.6g} s) "
                    "exceeds checks.abort_overlap = {} (speed {:.3g} m/s): a pinched particle or "
                    "too soft/too fast a contact",
                    r, P.id[a], other, step, t, abort_overlap, P.v[a].norm()));
            }
            if (overlap_warnings++ < 5)
                std::fprintf(stderr,
                             "gmix: warning: overlap %.3g R* between particle id %lld and %s at "
                             "step %lld (speed %.3g m/s) exceeds checks.warn_overlap = %g\n",
                             r, static_cast<long long>(P.id[a]), other.c_str(),
                             static_cast<long long>(step), P.v[a].norm(), warn_overlap);
        }
    };
    scan(eng.pp_batch, false);
    scan(eng.pw_batch, true);
}

void Scene::Impl::dump_state(const std::string& why) const {
    if (opt.out_dir.empty()) return;
    try {
        fs::create_directories(opt.out_dir);
        ResultSink sink((fs::path(opt.out_dir) / "abort_state.h5").string());
        sink.attr("/", "reason", why);
        sink.attr("/", "step", static_cast<Real>(step));
        sink.attr("/", "t", t);
        std::vector<Real> xs;
        for (const auto& x : P.x) xs.insert(xs.end(), {x.x(), x.y(), x.z()});
        sink.write("/particles/position", xs, 3);
        xs.clear();
        for (const auto& v : P.v) xs.insert(xs.end(), {v.x(), v.y(), v.z()});
        sink.write("/particles/velocity", xs, 3);
        sink.write("/particles/radius", P.radius);
        sink.write_int("/particles/id", P.id);
        sink.commit();
        std::fprintf(stderr, "gmix: state at the stop written to %s/abort_state.h5\n",
                     opt.out_dir.c_str());
    } catch (const std::exception&) {
        // the dump is a courtesy; the original error is what matters
    }
}

Real Scene::max_overlap_ratio() const {
    return impl_->max_overlap_seen;
}

const std::vector<PhaseOverlap>& Scene::overlap_phases() const {
    return impl_->phases;
}

Real Scene::overlap_count_above() const {
    return impl_->eng.deep_ratio;
}

// ---- offline analysis ------------------------------------------------------------------------

RunSummary Scene::analyze() {
    using clock = std::chrono::steady_clock;
    Impl& m = *impl_;
    const TrajectoryReader* tr = m.opt.offline;
    if (!tr) throw Error("Scene::analyze needs BuildOptions::offline");
    const auto t0 = clock::now();
    const std::size_t F = analyzed_frames(*tr, m.opt.analyze_until);
    if (F == 0)
        throw ConfigError(
            tr->frames() == 0
                ? fmt::format("trajectory '{}' has no frames", tr->path())
                : fmt::format("trajectory '{}' has no frame at or before --until {} s (the first "
                              "is at {} s)",
                              tr->path(), m.opt.analyze_until, tr->times().front()));
    // every observer must find a frame at each of its sample steps
    std::int64_t cadence = 0;
    for (std::size_t k = 1; k < F; ++k)
        cadence = std::gcd(cadence, tr->steps()[k] - tr->steps()[k - 1]);
    const std::int64_t first = tr->steps().front();
    for (const auto& o : m.observers) {
        // an observer that samples only at the start or the end (diffusion_model) fits any frames
        if (F > 1 && o.every <= m.total && (o.every % cadence != 0 || first % cadence != 0))
            throw ConfigError(fmt::format(
                "{}: observer '{}' samples every {} steps ({:.6g} s) but the trajectory '{}' has "
                "frames every {} steps ({:.6g} s): give it an interval that is a multiple of the "
                "frame interval",
                m.root.file(), o.name, o.every, static_cast<Real>(o.every) * m.dt, tr->path(),
                cadence, static_cast<Real>(cadence) * m.dt));
    }
    const bool rot = m.P.has_rotation();
    if (rot && !tr->has("angular_velocity"))
        throw ConfigError(fmt::format("{}: an observer needs angular velocities, and '{}' has no "
                                      "angular_velocity field",
                                      m.root.file(), tr->path()));
    StepInfo info;
    info.total_steps = m.total;
    info.dt = m.dt;
    info.t_end = m.t_end;
    const SceneView view(*this);
    TrajectoryFrame fr;
    for (std::size_t k = 0; k < F; ++k) {
        tr->read(k, fr);
        const std::size_t n = fr.id.size();
        m.P.resize(n);
        for (std::size_t a = 0; a < n; ++a) {
            m.P.id[a] = fr.id[a];
            m.P.x[a] = fr.x[a];
            m.P.v[a] = fr.v.empty() ? Vec3(NAN, NAN, NAN) : fr.v[a];
            m.P.f[a].setZero();
            m.P.radius[a] = fr.radius[a];
            m.P.species[a] = fr.species[a];
            const auto sp = static_cast<std::size_t>(fr.species[a]);
            if (sp >= m.species.size())
                throw ConfigError(fmt::format("'{}' frame {}: species index {} but the analysis "
                                              "has {} species",
                                              tr->path(), k, sp, m.species.size()));
            const Real r = fr.radius[a];
            m.P.mass[a] = std::isfinite(fr.mass[a])
                              ? fr.mass[a]
                              : 4.0 / 3.0 * std::numbers::pi * m.species[sp].density * r * r * r;
            m.P.inv_mass[a] = 1.0 / m.P.mass[a];
            if (rot) {
                m.P.omega[a] = fr.omega[a];
                m.P.inertia[a] = 0.4 * m.P.mass[a] * r * r;
                m.P.inv_inertia[a] = 1.0 / m.P.inertia[a];
            }
        }
        // geometries to the frame's time (their motion is prescribed)
        m.step = fr.step;
        m.t = fr.t;
        for (Geometry* g : m.moving)
            if (fr.step > 0) g->advance(static_cast<Real>(fr.step - 1) * m.dt, m.dt);
        info.step = m.step;
        info.t = m.t;
        info.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
        for (auto& o : m.observers) {
            if (o.due(m.step, m.step == 0, k + 1 == F)) o.obs->sample(view, info);
        }
    }
    RunSummary S;
    S.steps = static_cast<std::int64_t>(F);
    S.t_end = m.t;
    S.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    m.restarted_from = tr->path();
    if (!m.opt.out_dir.empty()) m.write_results(S);
    return S;
}

// ---- checkpoints ------------------------------------------------------------------------------

namespace {
constexpr const char* kCheckpointFormat = "gmix-checkpoint 1";

std::string first_difference(const std::string& a, const std::string& b) {
    std::istringstream sa(a), sb(b);
    std::string la, lb;
    for (int line = 1;; ++line) {
        const bool ga = static_cast<bool>(std::getline(sa, la));
        const bool gb = static_cast<bool>(std::getline(sb, lb));
        if (!ga && !gb) return "";
        if (!ga) la = "(end)";
        if (!gb) lb = "(end)";
        if (la != lb)
            return fmt::format("line {} of the resolved config: checkpoint '{}', config '{}'", line,
                               la, lb);
    }
}
} // namespace

std::vector<std::string> Scene::Impl::not_checkpointable() const {
    std::vector<std::string> bad;
    for (std::size_t k = 0; k < geoms.size(); ++k)
        if (!geoms[k]->checkpointable())
            bad.push_back(fmt::format("geometry '{}' ({})", geom_names[k], geom_models[k]));
    for (const auto& [cm, nm] : models)
        if (!cm->checkpointable()) bad.push_back(fmt::format("contact model '{}'", nm));
    if (!integ->checkpointable()) bad.push_back(fmt::format("integrator '{}'", integ_name));
    for (const auto& o : observers)
        if (!o.obs->checkpointable())
            bad.push_back(fmt::format("observer '{}' ({})", o.name, o.model));
    return bad;
}

StateMap Scene::Impl::state_map() const {
    StateMap M;
    StateWriter w(M, "");
    w.put("meta/format", std::string(kCheckpointFormat));
    w.put("meta/gmix_version", std::string(GMIX_VERSION_STRING));
    w.put("meta/build_id", std::string(GMIX_BUILD_ID));
    w.put("meta/git_commit", std::string(GMIX_GIT_COMMIT));
    w.put("meta/config_file", root.file());
    w.put("meta/resolved_config", root.resolved_yaml());
    w.put("meta/restart_digest", restart_digest());
    w.put("meta/name", name);
    {
        std::time_t now = std::time(nullptr);
        char buf[64];
        std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
        w.put("meta/created", std::string(buf));
    }
    w.put_int("scene/step", step);
    w.put_int("scene/total_steps", total);
    w.put_real("scene/t", t);
    if (origin_step != 0 || t_origin != 0) {
        w.put_real("scene/t_origin", t_origin);
        w.put_int("scene/origin_step", origin_step);
    }
    w.put_real("scene/dt", dt);
    {
        std::ostringstream os;
        os << rng;
        w.put("scene/rng", os.str());
    }
    w.put_int("scene/inserted_total", static_cast<std::int64_t>(inserted_total));
    w.put_real("scene/max_overlap_seen", max_overlap_seen);
    w.put_int("scene/overlap_warnings", overlap_warnings);
    {
        std::vector<Real> ph;
        for (const auto& q : phases) {
            ph.insert(ph.end(), {static_cast<Real>(q.steps), q.max_pp, q.max_pw,
                                 static_cast<Real>(q.deep_pp)});
            for (std::size_t g = 0; g < geoms.size(); ++g)
                ph.push_back(g < q.deep_pw.size() ? static_cast<Real>(q.deep_pw[g]) : 0);
        }
        w.put("scene/phase_overlaps", ph);
        for (std::size_t k = 0; k < phases.size(); ++k) {
            w.put(fmt::format("scene/phase_where_pp/{}", k), phases[k].where_pp);
            w.put(fmt::format("scene/phase_where_pw/{}", k), phases[k].where_pw);
        }
    }
    w.put_int("scene/sorts", sorts);
    {
        StateWriter s = w.sub("particles");
        P.save(s);
    }
    {
        StateWriter s = w.sub("contacts/pp");
        pp.save(s);
    }
    {
        StateWriter s = w.sub("contacts/pw");
        pw.save(s);
    }
    {
        StateWriter s = w.sub("engine");
        eng.save(s);
    }
    {
        StateWriter s = w.sub("inserter");
        ins.save(s);
    }
    for (std::size_t k = 0; k < geoms.size(); ++k) {
        StateWriter s = w.sub(fmt::format("geometry/{}_{}", k, geom_names[k]));
        geoms[k]->save_state(s);
    }
    for (std::size_t k = 0; k < models.size(); ++k) {
        StateWriter s = w.sub(fmt::format("contact/{}_{}", k, models[k].second));
        models[k].first->save_state(s);
    }
    {
        StateWriter s = w.sub("integrator/" + integ_name);
        integ->save_state(s);
    }
    for (std::size_t k = 0; k < observers.size(); ++k) {
        StateWriter s = w.sub(fmt::format("observers/{}_{}", k, observers[k].name));
        observers[k].obs->save_state(s);
    }
    return M;
}

void Scene::save_checkpoint(const std::string& path) const {
    const Impl& m = *impl_;
    const auto bad = m.not_checkpointable();
    if (!bad.empty())
        throw Error(fmt::format("cannot checkpoint '{}': {} cannot save its state", m.name,
                                fmt::join(bad, ", ")));
    std::error_code ec;
    const auto dir = fs::path(path).parent_path();
    if (!dir.empty()) fs::create_directories(dir, ec);
    write_state_file(path, m.state_map());
}

void Scene::load_checkpoint(const std::string& path, bool force) {
    Impl& m = *impl_;
    const StateMap M = read_state_file(path);
    const StateReader r(M, "", path);
    try {
        if (!r.has("meta/format") || r.string("meta/format") != kCheckpointFormat)
            throw ConfigError(fmt::format("'{}' is not a gmix checkpoint (no meta/format '{}')",
                                          path, kCheckpointFormat));
        const std::string ver = r.string("meta/gmix_version"), bid = r.string("meta/build_id");
        if ((ver != GMIX_VERSION_STRING || bid != GMIX_BUILD_ID) && !force)
            throw ConfigError(fmt::format(
                "checkpoint '{}' was written by gmix {} ({}), this is gmix {} ({}): another build "
                "does not continue bitwise exactly; use the same gmix, or add --restart-force to "
                "continue anyway",
                path, ver, bid, GMIX_VERSION_STRING, GMIX_BUILD_ID));
        const std::string diff =
            first_difference(r.string("meta/restart_digest"), m.restart_digest());
        if (!diff.empty() && !force)
            throw ConfigError(fmt::format(
                "checkpoint '{}' was written with another configuration ({}; only time.end, "
                "time.steps and checkpoint: may change): give the config of that run, or add "
                "--restart-force to continue anyway",
                path, diff));
        const Real dt = r.real("scene/dt");
        if (dt != m.dt && !force)
            throw ConfigError(fmt::format("checkpoint '{}' has dt = {:.17g} s, the config gives "
                                          "{:.17g} s; add --restart-force to continue anyway",
                                          path, dt, m.dt));
        const std::int64_t step = r.integer("scene/step");
        if (dt != m.dt || r.has("scene/origin_step")) {
            // a forced continuation with another time step: time goes on from the checkpoint's
            // t (or from the origin of an earlier such continuation), the run ends at t_end
            m.t_origin = dt != m.dt ? r.real("scene/t") : r.real("scene/t_origin");
            m.origin_step = dt != m.dt ? step : r.integer("scene/origin_step");
            const Real target = m.t_end;
            m.total = m.origin_step +
                      std::max<std::int64_t>(
                          1, static_cast<std::int64_t>(std::llround((target - m.t_origin) / m.dt)));
            m.t_end = m.t_origin + static_cast<Real>(m.total - m.origin_step) * m.dt;
        }
        if (step >= m.total)
            throw ConfigError(fmt::format(
                "checkpoint '{}' is at step {} (t = {:.6g} s), at or past the end of this run "
                "({} steps, t_end = {:.6g} s): raise time.end (or time.steps) to continue",
                path, step, r.real("scene/t"), m.total, m.t_end));
        m.step = step;
        m.t = r.real("scene/t");
        {
            std::istringstream is(r.string("scene/rng"));
            is >> m.rng;
            if (!is) r.fail("scene/rng", "not a random engine state");
        }
        m.inserted_total = static_cast<std::size_t>(r.integer("scene/inserted_total"));
        m.max_overlap_seen = r.real("scene/max_overlap_seen");
        m.overlap_warnings = r.integer("scene/overlap_warnings");
        {
            const std::vector<Real> ph = r.reals("scene/phase_overlaps");
            const std::size_t w = 4 + m.geoms.size();
            if (ph.size() != w * m.phases.size())
                r.fail("scene/phase_overlaps", "does not match the configuration's phases");
            for (std::size_t k = 0; k < m.phases.size(); ++k) {
                auto& q = m.phases[k];
                const Real* v = ph.data() + k * w;
                q.steps = static_cast<std::int64_t>(v[0]);
                q.max_pp = v[1];
                q.max_pw = v[2];
                q.deep_pp = static_cast<std::int64_t>(v[3]);
                q.deep_pw.assign(m.geoms.size(), 0);
                for (std::size_t g = 0; g < m.geoms.size(); ++g)
                    q.deep_pw[g] = static_cast<std::int64_t>(v[4 + g]);
                q.where_pp = r.string(fmt::format("scene/phase_where_pp/{}", k));
                q.where_pw = r.string(fmt::format("scene/phase_where_pw/{}", k));
                if (q.steps > 0) m.phase_now = k;
            }
        }
        m.sorts = r.integer("scene/sorts");
        m.P.load(r.sub("particles"));
        m.pp.load(r.sub("contacts/pp"));
        m.pw.load(r.sub("contacts/pw"));
        validate_loaded(r, m.P, m.species.size(), m.pp, m.pw, m.geoms);
        m.eng.load(r.sub("engine"), m.P, m.geoms.size(), m.pp, m.pw);
        m.ins.load(r.sub("inserter"));
        auto comp = [&](Component* c, const std::string& group, const std::string& what) {
            try {
                c->load_state(r.sub(group));
            } catch (const ConfigError&) {
                throw;
            } catch (const std::exception& e) {
                throw ConfigError(fmt::format("restoring {} from '{}': {}", what, path, e.what()));
            }
        };
        for (std::size_t k = 0; k < m.geoms.size(); ++k)
            comp(m.geoms[k], fmt::format("geometry/{}_{}", k, m.geom_names[k]),
                 fmt::format("geometry '{}'", m.geom_names[k]));
        for (std::size_t k = 0; k < m.models.size(); ++k)
            comp(m.models[k].first, fmt::format("contact/{}_{}", k, m.models[k].second),
                 fmt::format("contact model '{}'", m.models[k].second));
        comp(m.integ, "integrator/" + m.integ_name, fmt::format("integrator '{}'", m.integ_name));
        for (std::size_t k = 0; k < m.observers.size(); ++k)
            comp(m.observers[k].obs, fmt::format("observers/{}_{}", k, m.observers[k].name),
                 fmt::format("observer '{}'", m.observers[k].name));
    } catch (const ConfigError&) {
        throw;
    } catch (const std::exception& e) {
        throw ConfigError(e.what());
    }
    m.forces_valid = true;
    m.first_step = m.step;
    m.restarted_from = path;
    m.build_report();
    m.report += fmt::format("  restart: continues from '{}' at step {} (t = {:.6g} s)\n", path,
                            m.step, m.t);
}

void Scene::compute_forces() {
    impl_->compute_forces(true);
    impl_->body_forces();
    impl_->forces_valid = true;
}

void Scene::advance(std::int64_t n) {
    Impl& m = *impl_;
    if (!m.forces_valid) {
        m.compute_forces(true);
        m.body_forces();
        m.forces_valid = true;
    }
    for (std::int64_t k = 0; k < n; ++k) {
        m.step_once(nullptr);
        if (m.step % m.check_every == 0) m.run_checks();
    }
    m.run_checks();
}

RunSummary Scene::advance_timed(std::int64_t n) {
    using clock = std::chrono::steady_clock;
    Impl& m = *impl_;
    if (!m.forces_valid) {
        m.compute_forces(true);
        m.body_forces();
        m.forces_valid = true;
    }
    RunSummary s;
    Impl::PhaseTimes ph{};
    const std::int64_t r0 = m.eng.rebuilds;
    const auto t0 = clock::now();
    StepInfo info;
    info.total_steps = m.total;
    info.dt = m.dt;
    info.t_end = m.t_end;
    const SceneView view(*this);
    for (std::int64_t k = 0; k < n; ++k) {
        m.step_once(&ph);
        const auto c8 = clock::now();
        info.step = m.step;
        info.t = m.t;
        for (auto& o : m.observers)
            if (o.due(m.step, false, m.step == m.total)) o.obs->sample(view, info);
        ph[static_cast<std::size_t>(Phase::observe)] +=
            std::chrono::duration<double>(clock::now() - c8).count();
        if (m.step % m.check_every == 0) m.run_checks();
    }
    s.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    s.steps = n;
    s.t_end = m.t;
    s.rebuilds = m.eng.rebuilds - r0;
    s.phase_seconds = ph;
    s.particle_steps_per_second = s.wall_seconds > 0 ? static_cast<double>(m.P.size()) *
                                                           static_cast<double>(n) / s.wall_seconds
                                                     : 0;
    return s;
}

RunSummary Scene::run() {
    using clock = std::chrono::steady_clock;
    Impl& m = *impl_;
    RunSummary S;
    auto& ph = S.phase_seconds;
    auto secs = [](clock::time_point a, clock::time_point b) {
        return std::chrono::duration<double>(b - a).count();
    };
    const auto t_start = clock::now();
    if (!m.forces_valid) {
        m.compute_forces(true);
        m.body_forces();
        m.forces_valid = true;
    }
    StepInfo info;
    info.total_steps = m.total;
    info.dt = m.dt;
    info.t_end = m.t_end;
    const SceneView view(*this);
    auto sample_due = [&](bool start, bool end) {
        info.step = m.step;
        info.t = m.t;
        info.wall_seconds = secs(t_start, clock::now());
        for (auto& o : m.observers) {
            if (o.due(m.step, start, end)) o.obs->sample(view, info);
        }
    };
    const bool restarted = m.first_step > 0 || !m.restarted_from.empty();
    info.first_step = m.step;
    if (!restarted) sample_due(true, false);
    const std::int64_t rebuild0 = m.eng.rebuilds, step0 = m.step;
    std::size_t maxc = 0;
    auto last_ck = clock::now();
    auto checkpoint = [&]() {
        const auto c0 = clock::now();
        const std::string path = m.checkpoint_path();
        save_checkpoint(path);
        S.checkpoint = path;
        last_ck = clock::now();
        ph[static_cast<std::size_t>(Phase::output)] += secs(c0, last_ck);
    };
    while (m.step < m.total) {
        m.step_once(&ph);
        maxc = std::max(maxc, m.eng.pp_batch.n + m.eng.pw_batch.n);
        const auto c8 = clock::now();
        const bool last = (m.step == m.total);
        sample_due(false, last);
        ph[static_cast<std::size_t>(Phase::observe)] += secs(c8, clock::now());
        if (m.step % m.check_every == 0 || last) m.run_checks();
        const int sig = m.opt.stop_flag ? static_cast<int>(*m.opt.stop_flag) : 0;
        const bool stop_here = m.opt.stop_at >= 0 && m.step >= m.opt.stop_at && !last;
        if ((sig != 0 && !last) || stop_here) {
            if (sig == 0 || m.ck_at_signal) {
                if (m.not_checkpointable().empty() && !m.opt.out_dir.empty())
                    checkpoint();
                else
                    std::fprintf(stderr, "gmix: no checkpoint written (%s)\n",
                                 m.opt.out_dir.empty() ? "no output folder"
                                                       : "a component cannot save its state");
            }
            S.stopped = true;
            S.stop_signal = sig;
            break;
        }
        if ((m.ck_every > 0 && m.step % m.ck_every == 0 && !last) ||
            (m.ck_minutes > 0 && secs(last_ck, clock::now()) >= 60.0 * m.ck_minutes && !last) ||
            (last && m.ck_at_end))
            checkpoint();
    }
    S.first_step = step0;
    S.steps = m.step - step0;
    S.t_end = m.t;
    S.wall_seconds = secs(t_start, clock::now());
    S.particle_steps_per_second =
        S.wall_seconds > 0
            ? static_cast<double>(m.P.size()) * static_cast<double>(S.steps) / S.wall_seconds
            : 0;
    S.rebuilds = m.eng.rebuilds - rebuild0;
    S.max_contacts = maxc;
    m.summary = S;
    if (S.stopped) return S;
    auto o0 = clock::now();
    if (!m.opt.out_dir.empty()) m.write_results(S);
    ph[static_cast<std::size_t>(Phase::output)] += secs(o0, clock::now());
    m.summary = S;
    return S;
}

void Scene::Impl::write_results(const RunSummary& s) {
    fs::create_directories(opt.out_dir);
    const std::string path = (fs::path(opt.out_dir) / "results.h5").string();
    ResultSink sink(path);
    sink.attr("/", "gmix_version", std::string(GMIX_VERSION_STRING));
    sink.attr("/", "git_commit", std::string(GMIX_GIT_COMMIT));
    sink.attr("/", "build_id", std::string(GMIX_BUILD_ID));
    sink.attr("/", "name", name);
    {
        std::time_t now = std::time(nullptr);
        char buf[64];
        std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
        sink.attr("/", "created", std::string(buf));
    }
    sink.write_string("/provenance/config", root.source_text());
    sink.write_string("/provenance/config_file", root.file());
    sink.write_string("/provenance/resolved_config", root.resolved_yaml());
    std::string plugins;
    for (const auto& p : reg->plugins()) plugins += fmt::format("{} {} {}\n", p[0], p[1], p[2]);
    sink.write_string("/provenance/plugins", plugins);
    sink.write_string("/composition", report);
    sink.attr("/run", "steps", static_cast<Real>(s.steps));
    sink.attr("/run", "first_step", static_cast<Real>(s.first_step));
    if (!restarted_from.empty())
        sink.attr("/run", opt.offline ? "analysed_trajectory" : "restarted_from", restarted_from);
    sink.attr("/run", "dt", dt);
    sink.attr("/run", "t_end", s.t_end);
    sink.attr("/run", "particles", static_cast<Real>(P.size()));
    sink.attr("/run", "wall_seconds", s.wall_seconds);
    sink.attr("/run", "particle_steps_per_second", s.particle_steps_per_second);
    sink.attr("/run", "neighbor_rebuilds", static_cast<Real>(s.rebuilds));
    sink.attr("/run", "max_overlap", max_overlap_seen);
    sink.attr("/run/overlap", "count_above", eng.deep_ratio);
    sink.attr("/run/overlap", "units",
              std::string("max_*: overlap / R*; deep_*: contacts whose overlap ever exceeded "
                          "count_above R* (each counted once); t_from, t_to: s"));
    for (const auto& q : phases) {
        const std::string g = "/run/overlap/" + q.name;
        sink.attr(g, "t_from", q.t_from);
        sink.attr(g, "t_to", std::isfinite(q.t_to) ? q.t_to : t_end);
        sink.attr(g, "steps", static_cast<Real>(q.steps));
        sink.attr(g, "max_pp", q.max_pp);
        sink.attr(g, "max_pw", q.max_pw);
        sink.attr(g, "max", std::max(q.max_pp, q.max_pw));
        sink.attr(g, "deep_pp", static_cast<Real>(q.deep_pp));
        Real dw = 0;
        for (std::size_t k = 0; k < q.deep_pw.size(); ++k) {
            sink.attr(g, "deep_pw_" + geom_names[k], static_cast<Real>(q.deep_pw[k]));
            dw += static_cast<Real>(q.deep_pw[k]);
        }
        sink.attr(g, "deep_pw", dw);
        sink.attr(g, "deepest_pp", q.where_pp);
        sink.attr(g, "deepest_pw", q.where_pw);
    }
    for (int p = 0; p < static_cast<int>(Phase::count); ++p)
        sink.attr("/run/phase_seconds", phase_name(static_cast<Phase>(p)),
                  s.phase_seconds[static_cast<std::size_t>(p)]);
    for (auto& o : observers) {
        sink.set_group("/observers/" + o.name);
        sink.attr("", "model", o.model);
        sink.attr("", "every_steps", static_cast<Real>(o.every));
        o.obs->finish(sink);
    }
    sink.set_group("");
    // final particle state (small; trajectories are the writer plugin's job)
    {
        std::vector<Real> xs;
        xs.reserve(3 * P.size());
        for (const auto& x : P.x) xs.insert(xs.end(), {x.x(), x.y(), x.z()});
        sink.write("/final/position", xs, 3);
        xs.clear();
        for (const auto& v : P.v) xs.insert(xs.end(), {v.x(), v.y(), v.z()});
        sink.write("/final/velocity", xs, 3);
        if (P.has_rotation()) {
            xs.clear();
            for (const auto& w : P.omega) xs.insert(xs.end(), {w.x(), w.y(), w.z()});
            sink.write("/final/angular_velocity", xs, 3);
        }
        sink.write("/final/radius", P.radius);
        sink.write_int("/final/id", P.id);
    }
    sink.commit();
    // resolved.yaml, written atomically
    const std::string ry = (fs::path(opt.out_dir) / "resolved.yaml").string();
    {
        std::ofstream out(ry + ".tmp");
        out << "# gmix " << GMIX_VERSION_STRING << " resolved configuration of " << root.file()
            << "\n"
            << root.resolved_yaml();
        if (!out) throw Error(fmt::format("cannot write '{}'", ry));
    }
    fs::rename(ry + ".tmp", ry);
}

} // namespace gmix
