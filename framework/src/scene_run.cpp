// The stepper: the fixed phase list of a step, advance, run, and the offline analysis.
#include "scene_impl.hpp"

namespace gmix {

void Scene::Impl::maybe_insert() {
    bool due = false;
    for (const Source* src : sources) due = due || t + 1e-12 >= src->next_time();
    if (!due) return;
    if (!domain) {
        for (std::size_t k = 0; k < sources.size(); ++k)
            if (t + 1e-12 >= sources[k]->next_time())
                inserted_total += sources[k]->insert(t, P, source_ctx[k]);
        return;
    }
    // distributed: every process inserts into the same copy of all particles (ids, positions,
    // radii) with the same random engine, so every process draws what the serial run draws;
    // the first process keeps the new particles and the forced rebuild sends them to their
    // owners
    domain->gather_positions(P, insert_view_);
    const std::size_t n0 = insert_view_.size();
    for (std::size_t k = 0; k < sources.size(); ++k)
        if (t + 1e-12 >= sources[k]->next_time())
            inserted_total += sources[k]->insert(t, insert_view_, source_ctx[k]);
    domain->take_inserted(P, insert_view_, n0);
    // without a contact model no step rebuilds: the new particles get their owners here
    if (models.empty()) {
        domain->redistribute(P, pp, pw, eng.skin);
        eng.owned = domain->owned();
    }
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
        int r = eng.needs_rebuild(P, geoms, t);
        if (domain) r = domain->agree(r);
        if (r == 2 && !domain && eng.sort_every > 0 && eng.rebuilds % eng.sort_every == 0)
            sort_particles();
        if (r == 2 && domain) {
            domain->redistribute(P, pp, pw, eng.skin);
            eng.owned = domain->owned();
        }
        if (r == 2) eng.rebuild(P, geoms, t, pp, pw);
        if (r == 1) eng.rebuild_walls(P, geoms, t, pw);
    }
    lap(Phase::neighbor);
    model_ptrs_.clear();
    for (auto& [cm, nm] : models) model_ptrs_.push_back(cm);
    const ContactModel* fused = fused_pair_model();
    eng.kinematics(P, geoms, geom_species, static_cast<int>(species.size()), pp, pw,
                   nb.fuse_slots ? &model_ptrs_ : nullptr, dt, fused);
    lap(Phase::contact_kinematics);
    if (!nb.fuse_slots) {
        const bool rot = P.has_rotation();
        ContactBatch bpp = eng.pp_batch.view(false, dt, pp, rot);
        ContactBatch bpw = eng.pw_batch.view(true, dt, pw, rot);
        if (!fused) eng.compute_slots(model_ptrs_, bpp);
        eng.compute_slots(model_ptrs_, bpw);
    }
    lap(Phase::contact_slots);
    eng.assemble(P, geoms);
    lap(Phase::assemble);
}

const ContactModel* Scene::Impl::fused_pair_model() const {
    if (!nb.fused_pairs || models.size() != 1 || !P.has_rotation()) return nullptr;
    return models.front().first->fuses_pairs() ? models.front().first : nullptr;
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
    if (domain) domain->refresh_ghosts(P);
    lap(Phase::integrate_pre); // insertion counts with the first phase
    const Real t0 = t;
    for (Geometry* g : moving) g->advance(t0, dt);
    ++step;
    t = t_origin + static_cast<Real>(step - origin_step) * dt;
    lap(Phase::move_geometry);
    compute_forces(true, ph); // times neighbor .. assemble itself
    if (!models.empty()) record_step_overlaps();
    if (ph) last = clock::now();
    body_forces();
    lap(Phase::body_forces);
    integ->post(P, dt);
    lap(Phase::integrate_post);
}

void Scene::compute_forces() {
    impl_->compute_forces(true);
    impl_->body_forces();
    impl_->forces_valid = true;
}

namespace {
/// Steps, end time, wall time, throughput and rebuilds of a stretch of steps.
void fill_rates(RunSummary& s, const Scene::Impl& m, std::int64_t steps, double wall,
                std::int64_t rebuilds_before) {
    s.steps = steps;
    s.t_end = m.t;
    s.wall_seconds = wall;
    s.particle_steps_per_second =
        wall > 0 ? static_cast<double>(m.P.size()) * static_cast<double>(steps) / wall : 0;
    s.rebuilds = m.eng.rebuilds - rebuilds_before;
}
} // namespace

void Scene::advance(std::int64_t n) {
    Impl& m = *impl_;
    if (!m.forces_valid) {
        m.compute_forces(true);
        m.body_forces();
        m.forces_valid = true;
    }
    for (std::int64_t k = 0; k < n; ++k) {
        m.step_once(nullptr);
        if (m.step % m.checks.every == 0) m.run_checks(m.monitor_view());
    }
    m.run_checks(m.monitor_view());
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
        for (std::size_t i : m.sample_order)
            if (auto& o = m.observers[i]; o.due(m.step, false, m.step == m.total))
                o.obs->sample(view, info);
        ph[static_cast<std::size_t>(Phase::observe)] +=
            std::chrono::duration<double>(clock::now() - c8).count();
        if (m.step % m.checks.every == 0) m.run_checks(m.monitor_view());
    }
    fill_rates(s, m, n, std::chrono::duration<double>(clock::now() - t0).count(), r0);
    s.phase_seconds = ph;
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
        if (m.domain) return m.sample_distributed(view, info, start, end);
        for (std::size_t i : m.sample_order)
            if (auto& o = m.observers[i]; o.due(m.step, start, end)) o.obs->sample(view, info);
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
        if (m.step % m.checks.every == 0 || last) m.run_checks(m.monitor_view());
        int sig = m.opt.stop_flag ? static_cast<int>(*m.opt.stop_flag) : 0;
        bool ck_due = m.ck.due(m.step, last, secs(last_ck, clock::now()));
        if (m.domain) { // all stop; all checkpoint when the first process's clock says so
            const std::int64_t v =
                m.domain->max(std::int64_t{2 * sig + (m.domain->rank() == 0 && ck_due)});
            sig = static_cast<int>(v / 2);
            ck_due = v % 2 != 0;
        }
        const bool stop_here = m.opt.stop_at >= 0 && m.step >= m.opt.stop_at && !last;
        if ((sig != 0 && !last) || stop_here) {
            if (sig == 0 || m.ck.at_signal) {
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
        if (ck_due) checkpoint();
    }
    S.first_step = step0;
    fill_rates(S, m, m.step - step0, secs(t_start, clock::now()), rebuild0);
    S.max_contacts = maxc;
    m.summary = S;
    if (S.stopped) return S;
    if (const std::string w = m.depth_warning(); !w.empty())
        std::fprintf(stderr, "gmix: warning: %s\n", w.c_str());
    auto o0 = clock::now();
    if (m.domain)
        m.write_results_distributed(S);
    else if (!m.opt.out_dir.empty())
        m.write_results(S);
    ph[static_cast<std::size_t>(Phase::output)] += secs(o0, clock::now());
    m.summary = S;
    return S;
}

namespace {
/// Every observer must find a frame at each of its sample steps.
void check_offline_cadence(const Scene::Impl& m, const TrajectoryReader* tr, std::size_t F) {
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
}

/// The particles of frame k into the store (masses from the species where the file has none).
void load_frame(Scene::Impl& m, const TrajectoryReader* tr, const TrajectoryFrame& fr,
                std::size_t k, bool rot) {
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
}
} // namespace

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
    check_offline_cadence(m, tr, F);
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
        load_frame(m, tr, fr, k, rot);
        // geometries to the frame's time (their motion is prescribed)
        m.step = fr.step;
        m.t = fr.t;
        for (Geometry* g : m.moving)
            if (fr.step > 0) g->advance(static_cast<Real>(fr.step - 1) * m.dt, m.dt);
        info.step = m.step;
        info.t = m.t;
        info.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
        for (std::size_t i : m.sample_order)
            if (auto& o = m.observers[i]; o.due(m.step, m.step == 0, k + 1 == F))
                o.obs->sample(view, info);
    }
    RunSummary S;
    S.steps = static_cast<std::int64_t>(F);
    S.t_end = m.t;
    S.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    m.restarted_from = tr->path();
    if (m.domain)
        m.write_results_distributed(S);
    else if (!m.opt.out_dir.empty())
        m.write_results(S);
    return S;
}

// ---- checkpoints ------------------------------------------------------------------------------

} // namespace gmix
