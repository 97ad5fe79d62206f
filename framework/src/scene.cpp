// Scene: accessors, the component helpers of the kernel (schedules, pair tables).
#include "scene_impl.hpp"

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
double Scene::memory_estimate_mb() const {
    return impl_->memory_estimate_mb();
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
    if (impl_->domain) return g < impl_->dist_loads.size() ? impl_->dist_loads[g] : WallLoads{};
    const auto& L = impl_->eng.loads(impl_->P, impl_->geoms);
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
    if (m.domain) return m.dist_energy; // summed over the processes before the observers sample
    return m.contact_energy_sum(nullptr).value();
}

ExactSum Scene::Impl::contact_energy_sum(const std::uint8_t* count_pp) {
    ExactSum acc;
    const bool rot = P.has_rotation();
    ContactBatch bpp = eng.pp_batch.view(false, dt, pp, rot);
    ContactBatch bpw = eng.pw_batch.view(true, dt, pw, rot);
    for (const auto& [cm, nm] : models) {
        cm->add_potential_energy(bpp, count_pp, acc);
        cm->add_potential_energy(bpw, nullptr, acc);
    }
    return acc;
}

#ifndef GMIX_MPI
int launched_rank() {
    return 0;
}
std::unique_ptr<Domain> make_domain(ParticleStore&, std::uint64_t, bool) {
    throw ConfigError("this gmix was built without MPI: a distributed run needs a build "
                      "configured with -DGMIX_MPI=ON");
}
namespace processes {
bool available() {
    return false;
}
void start() {}
void stop() {}
void abort(int code) {
    std::exit(code);
}
} // namespace processes
#endif

void Scene::distribute(std::uint64_t stress_seed) {
    Impl& m = *impl_;
    if (m.domain) throw ConfigError("the run is distributed already");
    const bool restarted = !m.restarted_from.empty();
    if (!restarted && (m.step != 0 || m.forces_valid || m.pp.size() + m.pw.size() > 0))
        throw ConfigError("a run is distributed after build (or a restart) and before its "
                          "first step");
    m.energy_observers.clear();
    for (const auto& o : m.observers) {
        if (o.obs->distribution() == Observer::Distribution::undeclared)
            throw ConfigError(fmt::format(
                "observer '{}' (model {}) does not say how it runs over several processes "
                "(Observer::distribution): remove it from the observers or run on one process",
                o.name, o.model));
        Requirements req;
        o.obs->declare(req);
        m.energy_observers.push_back(req.contact_energy);
        if (!req.contact_energy) continue;
        for (const auto& [cm, nm] : m.models)
            if (!cm->exact_energy())
                throw ConfigError(fmt::format(
                    "observer '{}' asks for the contact energy, which contact model '{}' cannot "
                    "sum exactly over several processes (ContactModel::add_potential_energy): "
                    "remove the observer or run on one process",
                    o.name, nm));
    }
    // a continued run: the first process keeps every particle and the checkpoint's contacts;
    // the first step's full rebuild (the store sizes differ) gives them their owners
    m.domain = make_domain(m.P, stress_seed, restarted);
    if (restarted && m.domain->rank() != 0) {
        m.pp.reset(0, false);
        m.pw.reset(0, true);
    }
    m.eng.owned = m.domain->owned();
}

int Scene::process() const {
    return impl_->domain ? impl_->domain->rank() : 0;
}

std::size_t Scene::owned_particles() const {
    return impl_->domain ? impl_->domain->owned() : impl_->P.size();
}

Real Scene::max_overlap_ratio() const {
    return impl_->max_overlap_seen;
}

const std::vector<PhaseOverlap>& Scene::overlap_phases() const {
    return impl_->phases;
}

Real Scene::overlap_deep_above() const {
    return impl_->eng.deep_ratio2;
}

Real Scene::overlap_count_above() const {
    return impl_->eng.deep_ratio;
}

// ---- offline analysis ------------------------------------------------------------------------

/// Frames of an offline analysis: those at t <= until (the frames are in time order).
std::size_t analyzed_frames(const TrajectoryReader& tr, Real until) {
    std::size_t n = 0;
    while (n < tr.frames() && tr.times()[n] <= until) ++n;
    return n;
}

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

std::string utc_now_text() {
    std::time_t now = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    return buf;
}

} // namespace gmix
