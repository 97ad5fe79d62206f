// Scene building (declare -> resolve -> bind) and the Stepper's fixed phase list.
#include <gmix/core/version.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/build_id.hpp>
#include <gmix/scene/scene.hpp>

#include "engine.hpp"
#include "insert.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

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
    Vec3 g{0, -9.81, 0};
    bool forces_valid = false;
    std::string dt_check = "error";
    Real min_steps = 10;
    std::string report;
    std::vector<std::string> warnings;
    RunSummary summary;
    std::uint64_t seed = 0;

    void compute_forces(bool allow_rebuild);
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
Vec3 Scene::gravity() const {
    return impl_->g;
}
std::int64_t Scene::rebuilds() const {
    return impl_->eng.rebuilds;
}
const std::string& Scene::name() const {
    return impl_->name;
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
    m->seed = static_cast<std::uint64_t>(
        R.get<std::int64_t>("seed", 1, ge(0), "random seed (placement and any sampling)"));
    std::mt19937_64 rng(m->seed);

    Params T = R.child("time", "time stepping");
    if (!R.has("time"))
        R.fail("missing required block 'time:' (give time.dt in s and time.end in s)");
    m->dt = T.get<Real>("dt", gt(0), "time step (s)");
    const auto end = T.maybe<Real>("end", gt(0), "simulated time to run (s)");
    const auto steps = T.maybe<std::int64_t>("steps", ge(0), "number of steps (instead of end)");
    if (end && steps) T.fail("give either time.end or time.steps, not both");
    if (!end && !steps) T.fail("missing time.end (s) or time.steps");
    m->total = steps ? *steps : static_cast<std::int64_t>(std::llround(*end / m->dt));
    if (end && m->total < 1) T.fail_key("end", "shorter than one time step");
    m->t_end = static_cast<Real>(m->total) * m->dt;
    m->dt_check = T.choice("dt_check", "error", {"error", "warn"},
                           "too few steps per collision: stop (error) or only warn");
    m->min_steps = T.get<Real>("min_steps_per_collision", 10.0, gt(0),
                               "fewest time steps that must resolve the shortest collision");

    m->g = R.get<Vec3>("gravity", Vec3(0, -9.81, 0), any(), "gravitational acceleration (m/s^2)");

    // species
    for (Params s : R.list("species", "materials")) {
        s.set_component("species");
        Species sp;
        sp.name = s.get<std::string>("name", any(), "species name");
        sp.density = s.get<Real>("density", gt(0), "particle density (kg/m^3)");
        for (const auto& o : m->species)
            if (o.name == sp.name)
                s.fail_key("name", fmt::format("species '{}' defined twice", sp.name));
        m->species.push_back(sp);
    }
    if (m->species.empty()) R.fail("missing 'species:' (a list of {name, density})");
    std::vector<std::string> species_names;
    for (const auto& s : m->species) species_names.push_back(s.name);

    Params N = R.child("neighbor", "neighbour search");
    const auto skin =
        N.maybe<Real>("skin", gt(0), "Verlet skin (m); default: 0.5 x smallest radius");

    // geometry
    for (Params gp : R.list("geometry", "walls and moving bodies")) {
        const std::string model = gp.get<std::string>("model", any(), "geometry plugin name");
        const std::string nm = gp.get<std::string>("name", model, any(), "name in results");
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
    {
        std::vector<Params> groups = R.list("particles", "particle groups to place");
        if (groups.empty()) R.fail("missing 'particles:' (a list of particle groups)");
        place_particles(groups, m->species, m->geoms, m->P, rng);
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
    Real rmin = kInf;
    for (Real r : m->P.radius) rmin = std::min(rmin, r);
    m->eng.skin = skin ? *skin : 0.5 * rmin;
    if (!skin) N.get<Real>("skin", m->eng.skin, gt(0), "");

    // ---- bind
    BindContext ctx;
    ctx.particles = &m->P;
    ctx.species = &m->species;
    ctx.geometries = &m->geoms;
    ctx.history = &m->history;
    ctx.dt = m->dt;
    ctx.t_end = m->t_end;
    ctx.gravity = m->g;
    ctx.out_dir = opt.out_dir;
    for (auto& c : m->owned) c->bind(ctx);
    for (std::size_t o = 0; o < m->observers.size(); ++o) {
        ObserverEntry& e = m->observers[o];
        e.sched = e.obs->schedule();
        if (e.sched.every_steps > 0)
            e.every = e.sched.every_steps;
        else if (e.sched.every_time > 0)
            e.every = std::max<std::int64_t>(1, std::llround(e.sched.every_time / m->dt));
        else
            e.every = 1;
    }

    // ---- time-step check against the contact models' collision times
    Real tc = kInf;
    for (const auto& [cm, nm] : m->models) tc = std::min(tc, cm->collision_time());
    if (std::isfinite(tc)) {
        const Real spc = tc / m->dt;
        if (spc < m->min_steps) {
            const std::string msg = fmt::format(
                "time.dt = {:.4g} s resolves the shortest collision (t_c = {:.4g} s) with only "
                "{:.2f} steps (need >= {}): use time.dt <= {:.4g} s, soften the contact, or set "
                "time.dt_check: warn",
                m->dt, tc, spc, m->min_steps, tc / m->min_steps);
            if (m->dt_check == "error") throw ConfigError(fmt::format("{}: {}", R.file(), msg));
            m->warnings.push_back(msg);
        }
    }
    m->build_report();
    return std::unique_ptr<Scene>(new Scene(std::move(m)));
}

void Scene::Impl::build_report() {
    std::string r;
    r += fmt::format("composition report for '{}'\n", name);
    std::vector<std::size_t> per(species.size(), 0);
    for (auto s : P.species) ++per[static_cast<std::size_t>(s)];
    r += fmt::format("  particles: {}", P.size());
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
    r += fmt::format("  rotation: {}\n", P.has_rotation() ? "yes (omega, torque, inertia)" : "no");
    std::string hs;
    for (const auto& h : history) hs += fmt::format(" {} {}", h.name, h.width * 8);
    r +=
        fmt::format("  contact history (bytes/contact):{} (store total {} incl. key and indices)\n",
                    hs.empty() ? " none" : hs, pp.bytes_per_contact());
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

void Scene::Impl::body_forces() {
    if (g.squaredNorm() == 0) return;
    const std::size_t n = P.size();
    for (std::size_t a = 0; a < n; ++a) P.f[a] += P.mass[a] * g;
}

void Scene::Impl::compute_forces(bool allow_rebuild) {
    for (auto& f : P.f) f.setZero();
    if (P.has_rotation())
        for (auto& tq : P.torque) tq.setZero();
    if (models.empty()) return;
    if (allow_rebuild && eng.needs_rebuild(P, geoms, t)) eng.rebuild(P, geoms, t, pp, pw);
    eng.kinematics(P, geoms, geom_species, static_cast<int>(species.size()), pp, pw);
    const bool rot = P.has_rotation();
    ContactBatch bpp = eng.pp_batch.view(false, dt, pp, rot);
    ContactBatch bpw = eng.pw_batch.view(true, dt, pw, rot);
    for (auto& [cm, nm] : models) {
        cm->compute(bpp);
        cm->compute(bpw);
    }
    eng.assemble(P, geoms);
}

void Scene::Impl::check_finite() const {
    for (std::size_t a = 0; a < P.size(); ++a) {
        if (!P.x[a].allFinite() || !P.v[a].allFinite())
            throw RuntimeError(fmt::format(
                "particle id {} has a non-finite {} at step {} (t = {:.6g} s): the simulation "
                "became unstable; reduce time.dt (now {:.4g} s) or check the contact stiffness",
                P.id[a], P.x[a].allFinite() ? "velocity" : "position", step, t, dt));
    }
}

void Scene::advance(std::int64_t n) {
    Impl& m = *impl_;
    if (!m.forces_valid) {
        m.compute_forces(true);
        m.body_forces();
        m.forces_valid = true;
    }
    for (std::int64_t k = 0; k < n; ++k) {
        m.integ->pre(m.P, m.dt);
        const Real t0 = m.t;
        for (Geometry* g : m.geoms) g->advance(t0, m.dt);
        ++m.step;
        m.t = static_cast<Real>(m.step) * m.dt;
        m.compute_forces(true);
        m.body_forces();
        m.integ->post(m.P, m.dt);
    }
    m.check_finite();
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
            bool due = (m.step % o.every) == 0;
            if (start) due = o.sched.at_start;
            if (end && o.sched.at_end) due = true;
            if (due) o.obs->sample(view, info);
        }
    };
    sample_due(true, false);
    const bool rot = m.P.has_rotation();
    const bool grav = m.g.squaredNorm() > 0;
    std::vector<Geometry*> moving;
    for (Geometry* g : m.geoms)
        if (g->max_surface_speed() > 0) moving.push_back(g);
    const std::int64_t rebuild0 = m.eng.rebuilds;
    std::size_t maxc = 0;
    for (std::int64_t s = 0; s < m.total; ++s) {
        auto c0 = clock::now();
        m.integ->pre(m.P, m.dt);
        auto c1 = clock::now();
        const Real t0 = m.t;
        for (Geometry* g : moving) g->advance(t0, m.dt);
        ++m.step;
        m.t = static_cast<Real>(m.step) * m.dt;
        auto c2 = clock::now();
        for (auto& f : m.P.f) f.setZero();
        if (rot)
            for (auto& tq : m.P.torque) tq.setZero();
        clock::time_point c3 = c2, c4 = c2, c5 = c2, c6 = c2;
        if (!m.models.empty()) {
            if (m.eng.needs_rebuild(m.P, m.geoms, m.t))
                m.eng.rebuild(m.P, m.geoms, m.t, m.pp, m.pw);
            c3 = clock::now();
            m.eng.kinematics(m.P, m.geoms, m.geom_species, static_cast<int>(m.species.size()), m.pp,
                             m.pw);
            c4 = clock::now();
            ContactBatch bpp = m.eng.pp_batch.view(false, m.dt, m.pp, rot);
            ContactBatch bpw = m.eng.pw_batch.view(true, m.dt, m.pw, rot);
            for (auto& [cm, nm] : m.models) {
                cm->compute(bpp);
                cm->compute(bpw);
            }
            c5 = clock::now();
            m.eng.assemble(m.P, m.geoms);
            c6 = clock::now();
            maxc = std::max(maxc, m.eng.pp_batch.n + m.eng.pw_batch.n);
        }
        if (grav) m.body_forces();
        auto c7 = clock::now();
        m.integ->post(m.P, m.dt);
        auto c8 = clock::now();
        const bool last = (s + 1 == m.total);
        sample_due(false, last);
        auto c9 = clock::now();
        if ((m.step & 127) == 0 || last) m.check_finite();
        ph[0] += secs(c0, c1);
        ph[1] += secs(c1, c2);
        ph[2] += secs(c2, c3);
        ph[3] += secs(c3, c4);
        ph[4] += secs(c4, c5);
        ph[5] += secs(c5, c6);
        ph[6] += secs(c6, c7);
        ph[7] += secs(c7, c8);
        ph[8] += secs(c8, c9);
    }
    S.steps = m.total;
    S.t_end = m.t;
    S.wall_seconds = secs(t_start, clock::now());
    S.particle_steps_per_second =
        S.wall_seconds > 0
            ? static_cast<double>(m.P.size()) * static_cast<double>(S.steps) / S.wall_seconds
            : 0;
    S.rebuilds = m.eng.rebuilds - rebuild0;
    S.max_contacts = maxc;
    auto o0 = clock::now();
    if (!m.opt.out_dir.empty()) m.write_results(S);
    ph[9] += secs(o0, clock::now());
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
    sink.attr("/run", "dt", dt);
    sink.attr("/run", "t_end", s.t_end);
    sink.attr("/run", "particles", static_cast<Real>(P.size()));
    sink.attr("/run", "wall_seconds", s.wall_seconds);
    sink.attr("/run", "particle_steps_per_second", s.particle_steps_per_second);
    sink.attr("/run", "neighbor_rebuilds", static_cast<Real>(s.rebuilds));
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
