// Checkpoints: the state map, save and load with validation.
#include "scene_impl.hpp"

namespace gmix {

/// or divides by them: a damaged or hand-edited file is refused with the record it breaks.
void validate_loaded(const StateReader& r, const ParticleStore& P, std::size_t n_species,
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

StateMap Scene::Impl::state_map(const ParticleStore& ps, const ContactStore& cpp,
                                const ContactStore& cpw, bool force_rebuild) const {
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
    w.put("meta/created", utc_now_text());
    save_counters(w);
    save_components(w, ps, cpp, cpw, force_rebuild);
    return M;
}

void Scene::Impl::save_counters(StateWriter& w) const {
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
        std::vector<Real> depth;
        for (const auto& q : phases)
            for (std::size_t f = 0; f < 2; ++f)
                depth.insert(depth.end(), {static_cast<Real>(q.contact_steps[f]),
                                           static_cast<Real>(q.steps_above[f]),
                                           static_cast<Real>(q.steps_deep[f]), q.depth_sum[f]});
        w.put("scene/phase_depth", depth);
        for (std::size_t k = 0; k < phases.size(); ++k) {
            w.put(fmt::format("scene/phase_where_pp/{}", k), phases[k].where_pp);
            w.put(fmt::format("scene/phase_where_pw/{}", k), phases[k].where_pw);
        }
    }
}

void Scene::Impl::save_components(StateWriter& w, const ParticleStore& ps, const ContactStore& cpp,
                                  const ContactStore& cpw, bool force_rebuild) const {
    w.put_int("scene/sorts", sorts);
    {
        StateWriter s = w.sub("particles");
        ps.save(s);
    }
    {
        StateWriter s = w.sub("contacts/pp");
        cpp.save(s);
    }
    {
        StateWriter s = w.sub("contacts/pw");
        cpw.save(s);
    }
    {
        StateWriter s = w.sub("engine");
        eng.save(s, force_rebuild);
    }
    {
        StateWriter s = w.sub("inserter");
        s.put_int("groups", static_cast<std::int64_t>(sources.size()));
        for (std::size_t k = 0; k < sources.size(); ++k) {
            StateWriter g = s.sub(fmt::format("group{}", k));
            sources[k]->save_state(g);
        }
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
}

void Scene::save_checkpoint(const std::string& path) const {
    Impl& m = *impl_;
    const auto bad = m.not_checkpointable();
    if (!bad.empty())
        throw Error(fmt::format("cannot checkpoint '{}': {} cannot save its state", m.name,
                                fmt::join(bad, ", ")));
    if (m.domain) {
        m.save_checkpoint_distributed(path);
        return;
    }
    std::error_code ec;
    const auto dir = fs::path(path).parent_path();
    if (!dir.empty()) fs::create_directories(dir, ec);
    write_state_file(path, m.state_map());
}

namespace {
/// The checkpoint was written by this build with this configuration (or force); a continuation
/// with another dt moves the time origin. Returns the checkpoint's step.
std::int64_t check_compatible(Scene::Impl& m, const StateReader& r, const std::string& path,
                              bool force) {
    if (!r.has("meta/format") || r.string("meta/format") != kCheckpointFormat)
        throw ConfigError(fmt::format("'{}' is not a gmix checkpoint (no meta/format '{}')", path,
                                      kCheckpointFormat));
    const std::string ver = r.string("meta/gmix_version"), bid = r.string("meta/build_id");
    if ((ver != GMIX_VERSION_STRING || bid != GMIX_BUILD_ID) && !force)
        throw ConfigError(fmt::format(
            "checkpoint '{}' was written by gmix {} ({}), this is gmix {} ({}): another build "
            "does not continue bitwise exactly; use the same gmix, or add --restart-force to "
            "continue anyway",
            path, ver, bid, GMIX_VERSION_STRING, GMIX_BUILD_ID));
    const std::string diff = first_difference(r.string("meta/restart_digest"), m.restart_digest());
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
        m.total = m.origin_step + std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(
                                                                (target - m.t_origin) / m.dt)));
        m.t_end = m.t_origin + static_cast<Real>(m.total - m.origin_step) * m.dt;
    }
    if (step >= m.total)
        throw ConfigError(fmt::format(
            "checkpoint '{}' is at step {} (t = {:.6g} s), at or past the end of this run "
            "({} steps, t_end = {:.6g} s): raise time.end (or time.steps) to continue",
            path, step, r.real("scene/t"), m.total, m.t_end));
    return step;
}

/// The scene's own run state: step, time, random engine, insertion and overlap records.
void load_counters(Scene::Impl& m, const StateReader& r, std::int64_t step) {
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
    if (r.has("scene/phase_depth")) { // absent in checkpoints written before the depth record
        const std::vector<Real> d = r.reals("scene/phase_depth");
        if (d.size() != 8 * m.phases.size())
            r.fail("scene/phase_depth", "does not match the configuration's phases");
        for (std::size_t k = 0; k < m.phases.size(); ++k)
            for (std::size_t f = 0; f < 2; ++f) {
                const Real* v = d.data() + 8 * k + 4 * f;
                m.phases[k].contact_steps[f] = static_cast<std::int64_t>(v[0]);
                m.phases[k].steps_above[f] = static_cast<std::int64_t>(v[1]);
                m.phases[k].steps_deep[f] = static_cast<std::int64_t>(v[2]);
                m.phases[k].depth_sum[f] = v[3];
            }
    }
}

/// Particles, contacts, the engine's and the sources' state, then every component's.
void load_components(Scene::Impl& m, const StateReader& r, const std::string& path) {
    m.sorts = r.integer("scene/sorts");
    m.P.load(r.sub("particles"));
    m.pp.load(r.sub("contacts/pp"));
    m.pw.load(r.sub("contacts/pw"));
    validate_loaded(r, m.P, m.species.size(), m.pp, m.pw, m.geoms);
    m.eng.load(r.sub("engine"), m.P, m.geoms.size(), m.pp, m.pw);
    {
        const StateReader s = r.sub("inserter");
        if (s.integer("groups") != static_cast<std::int64_t>(m.sources.size()))
            s.fail("groups", "another number of particle groups than the config");
        for (std::size_t k = 0; k < m.sources.size(); ++k)
            m.sources[k]->load_state(s.sub(fmt::format("group{}", k)));
    }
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
    // in a distributed run the first process samples the observers (and writes their files)
    if (launched_rank() != 0) return;
    for (std::size_t k = 0; k < m.observers.size(); ++k)
        comp(m.observers[k].obs, fmt::format("observers/{}_{}", k, m.observers[k].name),
             fmt::format("observer '{}'", m.observers[k].name));
}
} // namespace

void Scene::load_checkpoint(const std::string& path, bool force) {
    Impl& m = *impl_;
    const StateMap M = read_state_file(path);
    const StateReader r(M, "", path);
    try {
        const std::int64_t step = check_compatible(m, r, path, force);
        load_counters(m, r, step);
        load_components(m, r, path);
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

} // namespace gmix
