// A distributed run's scene-side parts (the processes themselves are the Domain's): the overlap
// record summed over the processes every step, the observers on the first process over every
// particle gathered in id order, the loads on the geometries summed exactly, and results.h5
// written by the first process. Serial runs do not come here.
#include "scene_impl.hpp"

namespace gmix {

namespace {
/// Exchange the contents of every column of two stores with the same columns (the column
/// objects stay where they are, so that what a component holds of them stays valid).
void swap_contents(ParticleStore& a, ParticleStore& b) {
    a.id.swap(b.id);
    a.x.swap(b.x);
    a.v.swap(b.v);
    a.f.swap(b.f);
    a.radius.swap(b.radius);
    a.mass.swap(b.mass);
    a.inv_mass.swap(b.inv_mass);
    a.species.swap(b.species);
    a.omega.swap(b.omega);
    a.torque.swap(b.torque);
    a.inertia.swap(b.inertia);
    a.inv_inertia.swap(b.inv_inertia);
    for (const auto& [name, c] : a.columns()) {
        ExtraColumn& ca = *a.column(name);
        ExtraColumn& cb = *b.column(name);
        ca.real.swap(cb.real);
        ca.integer.swap(cb.integer);
        ca.vec3.swap(cb.vec3);
    }
}
} // namespace

void Scene::Impl::record_step_overlaps() {
    if (!domain) {
        record_overlaps(monitor_view());
        return;
    }
    // every process's counts summed, the largest depths over all; the deepest contact is
    // described by the first process that holds it
    ContactEngine::OverlapStats& o = eng.overlap_stats();
    std::vector<std::int64_t>& v = stats_buf; // kept: no allocation per step
    v.assign(1, o.deep_pp);
    for (std::size_t f = 0; f < 2; ++f)
        v.insert(v.end(), {o.touching[f], o.above1[f], o.above2[f], o.depth_sum[f]});
    v.insert(v.end(), o.deep_pw.begin(), o.deep_pw.end());
    domain->sum(v);
    o.deep_pp = v[0];
    for (std::size_t f = 0; f < 2; ++f) {
        o.touching[f] = v[1 + 4 * f];
        o.above1[f] = v[2 + 4 * f];
        o.above2[f] = v[3 + 4 * f];
        o.depth_sum[f] = v[4 + 4 * f];
    }
    std::copy(v.begin() + 9, v.end(), o.deep_pw.begin());
    const Real mpp = domain->max(o.max_pp), mpw = domain->max(o.max_pw);
    const int hold[2] = {domain->first(o.at_pp >= 0 && o.max_pp == mpp),
                         domain->first(o.at_pw >= 0 && o.max_pw == mpw)};
    if (hold[0] != domain->rank()) o.at_pp = -1;
    if (hold[1] != domain->rank()) o.at_pw = -1;
    o.max_pp = mpp;
    o.max_pw = mpw;
    record_overlaps(monitor_view());
    // who described each phase's deepest pair and wall contact (the text is theirs)
    where_from.resize(phases.size(), {-1, -1});
    seen_max.resize(phases.size(), {0, 0});
    for (std::size_t q = 0; q < phases.size(); ++q) {
        if (phases[q].max_pp > seen_max[q][0]) where_from[q][0] = hold[0];
        if (phases[q].max_pw > seen_max[q][1]) where_from[q][1] = hold[1];
        seen_max[q] = {phases[q].max_pp, phases[q].max_pw};
    }
}

void Scene::Impl::sample_distributed(const SceneView& view, const StepInfo& info, bool start,
                                     bool end) {
    bool any = false;
    for (std::size_t i : sample_order) any = any || observers[i].due(step, start, end);
    if (!any) return;
    // what observers read of the geometries: the loads, summed exactly over the processes
    std::vector<ExactSum> sums = eng.load_sums(P, geoms);
    domain->sum(sums);
    dist_loads.assign(geoms.size(), WallLoads{});
    for (std::size_t g = 0; g < geoms.size(); ++g)
        for (int d = 0; d < 3; ++d) {
            dist_loads[g].force[d] = sums[6 * g + static_cast<std::size_t>(d)].value();
            dist_loads[g].torque[d] = sums[6 * g + 3 + static_cast<std::size_t>(d)].value();
        }
    bool energy = false;
    for (std::size_t i : sample_order)
        energy = energy || (observers[i].due(step, start, end) && energy_observers[i]);
    if (energy) {
        // each pair counted on the process of its smaller-id particle (a pair across a cut is
        // in both batches), every wall contact where it is (walls of owned particles only)
        const BatchData& B = eng.pp_batch;
        const std::size_t own = domain->owned();
        energy_count_.assign(B.n, 0);
        for (std::size_t k = 0; k < B.n; ++k) {
            const auto i = static_cast<std::size_t>(B.i[k]), j = static_cast<std::size_t>(B.j[k]);
            energy_count_[k] = (P.id[i] < P.id[j] ? i : j) < own;
        }
        std::vector<ExactSum> e = {contact_energy_sum(energy_count_.data())};
        domain->sum(e);
        dist_energy = e[0].value();
    }
    domain->gather(P, gathered);
    std::vector<std::string> labels;
    for (std::size_t i : sample_order)
        if (observers[i].due(step, start, end))
            if (const auto* l = dynamic_cast<const Labeller*>(observers[i].obs)) {
                const auto c = l->label_columns();
                labels.insert(labels.end(), c.begin(), c.end());
            }
    if (domain->rank() == 0) {
        // the observers see every particle, in id order, as they would in a serial run
        swap_contents(P, gathered);
        try {
            for (std::size_t i : sample_order)
                if (auto& o = observers[i]; o.due(step, start, end)) o.obs->sample(view, info);
        } catch (...) {
            swap_contents(P, gathered);
            throw;
        }
        swap_contents(P, gathered);
    }
    // a labeller's columns, set on the gathered copy, go to the particles (owned and ghosts)
    if (!labels.empty()) domain->scatter_columns(P, gathered, labels);
}

std::string Scene::Impl::traffic_report(std::int64_t steps) {
    // at the end: ghosts, the pairs computed on two processes (one end a ghost), and what the
    // exchanges moved over the run
    const Domain::Traffic tr = domain->traffic();
    std::int64_t cross = 0;
    const BatchData& B = eng.pp_batch;
    for (std::size_t k = 0; k < B.n; ++k)
        cross += static_cast<std::size_t>(B.i[k]) >= domain->owned() ||
                 static_cast<std::size_t>(B.j[k]) >= domain->owned();
    std::vector<std::int64_t> v = {tr.ghosts,   static_cast<std::int64_t>(domain->owned()),
                                   cross,       static_cast<std::int64_t>(B.n),
                                   tr.migrated, tr.refresh_bytes};
    domain->sum(v);
    const std::int64_t most = domain->max(static_cast<std::int64_t>(domain->owned()));
    const Real mean = static_cast<Real>(v[1]) / domain->size();
    return fmt::format(
        "{} processes: {} ghosts ({:.3g} per owned particle), {} of {} touching pair "
        "evaluations on two processes ({:.3g} duplicated), {} particles migrated over {} "
        "redistributions ({} bisections), ghost refresh {:.4g} kB per step, owned particles "
        "max/mean {:.3f}",
        domain->size(), v[0],
        static_cast<Real>(v[0]) / static_cast<Real>(std::max<std::int64_t>(1, v[1])), v[2], v[3],
        v[3] > 0 ? 0.5 * static_cast<Real>(v[2]) / static_cast<Real>(v[3] - v[2] / 2) : 0.0, v[4],
        tr.redistributions, tr.partitions,
        steps > 0 ? static_cast<Real>(v[5]) / static_cast<Real>(steps) / 1e3 : 0.0,
        mean > 0 ? static_cast<Real>(most) / mean : 0.0);
}

void Scene::Impl::resolve_where() {
    for (std::size_t q = 0; q < phases.size() && q < where_from.size(); ++q) {
        if (where_from[q][0] >= 0)
            phases[q].where_pp = domain->broadcast(phases[q].where_pp, where_from[q][0]);
        if (where_from[q][1] >= 0)
            phases[q].where_pw = domain->broadcast(phases[q].where_pw, where_from[q][1]);
    }
    max_overlap_seen = domain->max(max_overlap_seen);
}

void Scene::Impl::save_checkpoint_distributed(const std::string& path) {
    // the serial format: every particle in id order, the touching contacts in those indices,
    // no build positions (the continuation rebuilds at its first step; results do not depend
    // on when the lists are rebuilt), the rest as every process holds it
    resolve_where();
    domain->gather(P, gathered);
    ContactStore gpp, gpw;
    if (domain->rank() == 0) {
        gpp = pp;
        gpw = pw;
    }
    domain->gather_contacts(P, pp, pw, gathered, gpp, gpw);
    if (domain->rank() != 0) return;
    std::error_code ec;
    const auto dir = fs::path(path).parent_path();
    if (!dir.empty()) fs::create_directories(dir, ec);
    // components that hold column pointers see every particle, as when they sample
    swap_contents(P, gathered);
    try {
        write_state_file(path, state_map(P, gpp, gpw, true));
    } catch (...) {
        swap_contents(P, gathered);
        throw;
    }
    swap_contents(P, gathered);
}

void Scene::Impl::write_results_distributed(RunSummary& s) {
    resolve_where();
    const auto n = static_cast<Real>(domain->sum(static_cast<std::int64_t>(domain->owned())));
    s.particle_steps_per_second =
        s.wall_seconds > 0 ? n * static_cast<Real>(s.steps) / s.wall_seconds : 0;
    s.processes = traffic_report(s.steps);
    domain->gather(P, gathered);
    if (domain->rank() != 0 || opt.out_dir.empty()) return;
    swap_contents(P, gathered);
    try {
        write_results(s);
    } catch (...) {
        swap_contents(P, gathered);
        throw;
    }
    swap_contents(P, gathered);
}

} // namespace gmix
