// Scene::build in phases: compose the components (reading the config in a fixed order),
// declare and resolve what they need, bind the contact models, advise the time step, bind the
// other components, schedule the observers, report.
#include "scene_impl.hpp"

namespace gmix {

namespace {

/// An upper bound printed with four significant digits, rounded down so that the printed value
/// itself satisfies the bound.
std::string bound_down(Real x) {
    if (!(x > 0) || !std::isfinite(x)) return fmt::format("{:.4g}", x);
    const Real scale = std::pow(10.0, std::floor(std::log10(x)) - 3);
    return fmt::format("{:.4g}", std::floor(x / scale * (1 - 1e-12)) * scale);
}

struct Builder {
    Scene::Impl& m;
    PluginRegistry& reg;
    const BuildOptions& opt;
    Params& R;
    const TrajectoryReader* off;
    std::vector<Params> geo_params;
    Requirements req;
    std::vector<Real> planned; // radius of every particle the run will have
    BindContext ctx;
    TimeScales ts;          // of all contact models together
    Real squeeze_v = 0;     // speed whose reference collision peaks at time.squeeze_overlap
    Real squeeze_omega = 0; // the coupled mode's frequency there (rad/s); 0: no squeeze check
    std::string details;    // their lines for the report
    std::vector<std::pair<std::string, std::string>> obs_names;
    std::vector<std::string> label_columns;

    /// The plugins the config names (a failure aborts before anything is built), name, seed.
    void plugins_and_name() {
        const fs::path cfg_dir = fs::path(R.file()).parent_path();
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
        m.name = R.get<std::string>("name", fs::path(R.file()).stem().string(), any(), "run name");
        if (m.name.empty() && !R.describing())
            R.fail_key("name", "the run name must not be empty (leave it out for the file's name)");
        m.seed = static_cast<std::uint64_t>(
            R.get<std::int64_t>("seed", 1, ge(0), "random seed (placement and any sampling)"));
        m.rng.seed(m.seed);
    }
    /// The kernel's blocks, in the order the reference documents them.
    void kernel_blocks() {
        m.time = TimeConfig::parse(R, off, opt.analyze_until);
        m.dt = m.time.dt;
        m.checks = ChecksConfig::parse(R);
        m.limits.memory_error = m.checks.memory_error;
        m.limits.available_bytes = available_memory_bytes();
        m.limits.warnings = &m.warnings;
        m.eng.deep_ratio = m.checks.count_above;
        m.eng.deep_ratio2 = m.checks.deep_above;
        m.phases = m.checks.phases;
        m.ck = CheckpointConfig::parse(R);
        m.g =
            R.get<Vec3>("gravity", Vec3(0, -9.81, 0), any(), "gravitational acceleration (m/s^2)");
    }
    void species() {
        for (Params s : R.list("species", "materials")) {
            s.set_component("species");
            Species sp;
            sp.name = s.get<std::string>("name", any(), "species name");
            if (sp.name.empty()) s.fail_key("name", "a species needs a non-empty name");
            sp.density = s.get<Real>("density", gt(0), "particle density (kg/m^3)");
            for (const auto& o : m.species)
                if (o.name == sp.name)
                    s.fail_key("name", fmt::format("species '{}' defined twice", sp.name));
            m.species.push_back(sp);
        }
        if (m.species.empty() && off)
            for (std::size_t k = 0; k < off->species_names().size(); ++k)
                m.species.push_back({off->species_names()[k], k < off->species_density().size()
                                                                  ? off->species_density()[k]
                                                                  : 0.0});
        if (m.species.empty()) R.fail("missing 'species:' (a list of {name, density})");
        std::vector<std::string> species_names;
        for (const auto& s : m.species) species_names.push_back(s.name);
    }
    void geometry() {
        for (Params gp : R.list("geometry", "walls and moving bodies")) {
            geo_params.push_back(gp);
            const std::string model = gp.get<std::string>("model", any(), "geometry plugin name");
            // unnamed geometries of one model: plane, plane_1, plane_2, ...
            std::string def = model;
            for (int k = 1;
                 std::find(m.geom_names.begin(), m.geom_names.end(), def) != m.geom_names.end();
                 ++k)
                def = fmt::format("{}_{}", model, k);
            const bool named = gp.has("name");
            const std::string nm = gp.get<std::string>(
                "name", def, any(), "name in results (default: the model, then model_1, ...)");
            if (nm.empty()) gp.fail_key("name", "a geometry needs a non-empty name");
            if (named &&
                std::find(m.geom_names.begin(), m.geom_names.end(), nm) != m.geom_names.end())
                gp.fail_key("name", fmt::format("two geometries named '{}': give one a different "
                                                "name: (observers and the run summary refer to "
                                                "geometries by name)",
                                                nm));
            const std::string sp = gp.get<std::string>("species", m.species.front().name, any(),
                                                       "wall material (a species name)");
            int sid = -1;
            for (std::size_t s = 0; s < m.species.size(); ++s)
                if (m.species[s].name == sp) sid = static_cast<int>(s);
            if (sid < 0) gp.fail_key("species", fmt::format("unknown species '{}'", sp));
            ComponentPtr c = reg.create(Kind::geometry, model, gp);
            m.geoms.push_back(static_cast<Geometry*>(c.get()));
            m.geom_names.push_back(nm);
            m.geom_models.push_back(model);
            m.geom_species.push_back(sid);
            m.owned.push_back(std::move(c));
        }
        if (m.geoms.size() > 255) R.fail("more than 255 geometries");
        check_geometry_overlap(m.geoms, m.geom_names, geo_params);
    }
    /// Contact models: a map, or a list of maps, one per slot; kept in slot order.
    void contacts() {
        if (off && R.has("contact"))
            R.fail_key("contact", "offline analysis has no contacts (the trajectory holds only "
                                  "particles); remove 'contact:'");
        // contact models (a map, or a list of maps, one per slot)
        if (R.has("contact")) {
            Params C = R.child("contact", "contact model(s)");
            std::vector<Params> items = C.is_sequence() ? C.elements() : std::vector<Params>{C};
            if (items.empty())
                R.fail_key("contact", "the list composes no contact law, so particles would pass "
                                      "through each other and the walls; give at least a normal "
                                      "model, e.g. contact: [{model: hertz}]");
            unsigned used = 0;
            std::vector<std::pair<int, std::pair<ContactModel*, std::string>>> tmp;
            for (Params cp : items) {
                const std::string model =
                    cp.get<std::string>("model", any(), "contact plugin name");
                ComponentPtr c = reg.create(Kind::contact, model, cp);
                auto* cm = static_cast<ContactModel*>(c.get());
                const unsigned s = cm->slots();
                if (const ComponentInfo* info = reg.find(Kind::contact, model);
                    info && (s & ~info->slots))
                    cp.fail(fmt::format("contact model '{}' fills slot(s) {} beyond the slots it "
                                        "registered ({}): a plugin error, report it to its author",
                                        model, slots_text(s & ~info->slots),
                                        slots_text(info->slots)));
                if (s & used)
                    cp.fail(
                        fmt::format("contact model '{}' fills slot(s) {} already filled by another "
                                    "model; compose one model per slot",
                                    model, slots_text(s & used)));
                used |= s;
                tmp.push_back({lowest_slot(s), {cm, model}});
                m.owned.push_back(std::move(c));
            }
            std::stable_sort(tmp.begin(), tmp.end(),
                             [](const auto& a, const auto& b) { return a.first < b.first; });
            for (auto& e : tmp) m.models.push_back(e.second);
            if (!m.models.empty() && !(used & slot_normal))
                C.fail("no contact model fills the 'normal' slot");
        } else if (!off) {
            m.warnings.push_back("no contact: block, so no contact law is composed: particles "
                                 "pass through each other and the walls");
        }
    }
    void integrator() {
        {
            Params ip = R.child("integrator", "time integrator");
            m.integ_name =
                ip.get<std::string>("model", "velocity_verlet", any(), "integrator plugin");
            ComponentPtr c = reg.create(Kind::integrator, m.integ_name, ip);
            m.integ = static_cast<Integrator*>(c.get());
            m.owned.push_back(std::move(c));
        }
    }
    void observers() {
        for (Params op : R.list("observers", "observer plugins")) {
            ObserverEntry e;
            e.model = op.get<std::string>("model", any(), "observer plugin name");
            e.name = op.get<std::string>("name", e.model, any(), "group name in results.h5");
            if (e.name.empty() || e.name.find('/') != std::string::npos)
                op.fail_key("name", "an observer needs a non-empty name without '/' (its group in "
                                    "results.h5)");
            for (const auto& o : m.observers)
                if (o.name == e.name)
                    op.fail_key("name",
                                fmt::format("two observers named '{}': give one a different "
                                            "'name:'",
                                            e.name));
            ComponentPtr c = reg.create(Kind::observer, e.model, op);
            e.obs = static_cast<Observer*>(c.get());
            m.observers.push_back(e);
            m.owned.push_back(std::move(c));
        }
    }
    void particles() {
        if (off) {
            if (R.has("particles"))
                R.fail_key("particles", "offline analysis reads the particles from the trajectory; "
                                        "remove 'particles:'");
        } else {
            std::vector<Params> groups = R.list("particles", "particle groups to place or insert");
            if (groups.empty()) R.fail("missing 'particles:' (a list of particle groups)");
            for (Params& p : groups) add_source(p);
            for (std::size_t k = 0; k < m.sources.size(); ++k)
                m.sources[k]->place_initial(m.P, m.source_ctx[k]);
        }
        R.get<std::string>("description", "", any(), "free text");
        R.finish();
    }
    /// One particles: entry: its species, then the source its placement: names, which plans
    /// (reads files, draws sizes) before any source places a particle.
    void add_source(Params& p) {
        p.set_component("particles");
        const std::string sp = p.get<std::string>("species", any(), "species name (from species:)");
        SourceContext c;
        std::vector<std::string> names;
        for (std::size_t s = 0; s < m.species.size(); ++s) {
            names.push_back(m.species[s].name);
            if (m.species[s].name == sp) c.species = static_cast<int>(s);
        }
        if (c.species < 0) {
            const std::string n = nearest(sp, names);
            p.fail_key("species",
                       fmt::format("unknown species '{}'{}; defined: {}", sp,
                                   n.empty() ? "" : fmt::format(" (did you mean '{}'?)", n),
                                   fmt::join(names, ", ")));
        }
        c.species_name = sp;
        c.density = m.species[static_cast<std::size_t>(c.species)].density;
        c.geometries = &m.geoms;
        c.rng = &m.rng;
        c.gravity = m.g;
        c.abort_overlap = m.checks.abort_overlap;
        ParticleLimits* lim = &m.limits;
        c.reserve = [lim](const Params& q, double n, const std::string& how) {
            lim->reserve(q, n, how);
        };
        const std::string placement = p.get<std::string>(
            "placement", "random", any(), "the particle source ('gmix plugins' lists them)");
        ComponentPtr src = reg.create(Kind::source, placement, p);
        m.sources.push_back(static_cast<Source*>(src.get()));
        m.source_owned.push_back(std::move(src));
        m.sources.back()->plan(c);
        m.source_ctx.push_back(std::move(c));
    }
    void declare() {
        for (auto& c : m.owned) {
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
    }
    /// Allocate what was declared; the neighbour search from the planned radii.
    void resolve() {
        if (req.rotation) m.P.enable_rotation();
        for (const auto& col : req.columns)
            m.P.add_column(col.name, col.type, "component", col.fill);
        m.history = req.history;
        m.pp.set_specs(m.history);
        m.pw.set_specs(m.history);
        if (m.P.has_rotation()) {
            for (std::size_t k = 0; k < m.P.size(); ++k) {
                m.P.inertia[k] = 0.4 * m.P.mass[k] * m.P.radius[k] * m.P.radius[k];
                m.P.inv_inertia[k] = 1.0 / m.P.inertia[k];
            }
        }
        Real rsum = 0;
        for (const Source* s : m.sources)
            planned.insert(planned.end(), s->planned_radius().begin(), s->planned_radius().end());
        if (off && off->frames()) {
            TrajectoryFrame last;
            off->read(off->frames() - 1, last);
            planned = last.radius;
            m.planned_s.assign(last.species.begin(), last.species.end());
        }
        for (Real r : planned) rsum += r;
        const Real rmean = planned.empty() ? 1e-3 : rsum / static_cast<Real>(planned.size());
        m.eng.skin = m.nb.skin ? *m.nb.skin : 0.5 * rmean;
        m.eng.sort_every = m.nb.sort_every;
        m.eng.use_bounds = m.nb.wall_bounds;
        m.eng.fine_grid = m.nb.fine_grid;
        m.eng.rebuild_fraction = m.nb.rebuild_fraction;
        if (!m.nb.skin) m.nb.node.get<Real>("skin", m.eng.skin, gt(0), "");
        for (const auto& need : req.needs)
            if (std::find(req.provides.begin(), req.provides.end(), need) == req.provides.end())
                throw ConfigError(fmt::format(
                    "{}: a composed contact model needs the per-pair table '{}' that no composed "
                    "model provides; compose a normal model that provides it (e.g. hertz)",
                    R.file(), need));
    }
    /// Contact models first, in slot order (providers before users of pair tables).
    void bind_contacts() {
        ctx.particles = &m.P;
        ctx.species = &m.species;
        ctx.geometries = &m.geoms;
        ctx.geometry_species = &m.geom_species;
        ctx.history = &m.history;
        ctx.gravity = m.g;
        ctx.out_dir = opt.out_dir;
        ctx.pair_tables = &m.pair_tables;
        m.planned_r = planned;
        m.species_rmin.assign(m.species.size(), kInf);
        for (std::size_t k = 0; k < m.sources.size(); ++k) {
            const int sp = m.source_ctx[k].species;
            m.planned_s.insert(m.planned_s.end(), m.sources[k]->planned_radius().size(), sp);
            Real& lo = m.species_rmin[static_cast<std::size_t>(sp)];
            lo = std::min(lo, m.sources[k]->min_radius());
        }
        if (off) {
            m.species_rmin.assign(m.species.size(), kInf);
            for (std::size_t k = 0; k < planned.size(); ++k) {
                const auto sp = static_cast<std::size_t>(m.planned_s[k]);
                if (sp < m.species_rmin.size())
                    m.species_rmin[sp] = std::min(m.species_rmin[sp], planned[k]);
            }
        }
        ctx.planned_radius = &m.planned_r;
        ctx.planned_species = &m.planned_s;
        ctx.species_r_min = &m.species_rmin;
        for (auto& [cm, nm] : m.models) cm->bind(ctx);
    }
    /// dt explicit or a fraction of the Rayleigh time, the run length.
    void time_step() {
        m.v_ref = std::max(m.time.v_check, m.fastest_wall());
        for (const auto& [cm, nm] : m.models) {
            const TimeScales t = cm->time_scales(m.v_ref);
            if (!t.defined() && t.none_because.empty() && !planned.empty())
                throw ConfigError(fmt::format(
                    "{}: contact model '{}' reports no time scale (Rayleigh or collision time) to "
                    "the time-step check and gives no reason; its time_scales() must return them "
                    "or "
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
        squeeze_scales();
        if (m.time.rayleigh_fraction > 0) {
            if (!std::isfinite(ts.rayleigh))
                m.time.node.fail(
                    "time.dt: {rayleigh_fraction} needs a contact model with a Rayleigh time (e.g. "
                    "hertz); give time.dt in s instead");
            m.dt = m.time.rayleigh_fraction * ts.rayleigh;
        }
        // a count no run could finish (10^12 steps of one particle take days at 10^7
        // particle-steps/s) is a typo in time.end, time.steps or time.dt, not a plan
        constexpr double kMaxSteps = 1e12;
        const double want = m.time.steps ? static_cast<double>(*m.time.steps)
                                         : static_cast<double>(*m.time.t_end / m.dt);
        if (!(want <= kMaxSteps))
            m.time.node.fail_key(m.time.steps ? "steps" : "end",
                                 fmt::format("{:.3g} steps of {:.3g} s is more than 1e12, which "
                                             "no run finishes (days per particle at 1e7 "
                                             "particle-steps/s): check time.end, time.steps and "
                                             "time.dt",
                                             want, m.dt));
        m.total = m.time.steps ? *m.time.steps
                               : static_cast<std::int64_t>(std::llround(*m.time.t_end / m.dt));
        if (m.time.t_end && m.total < 1) m.time.node.fail_key("end", "shorter than one time step");
        m.t_end = static_cast<Real>(m.total) * m.dt;
    }
    /// The models' shortest collision and fastest coupled mode at the speed v.
    std::pair<Real, Real> overlap_and_omega(Real v) const {
        Real coll = kInf, ov = 0, w = 0;
        for (const auto& [cm, nm] : m.models) {
            const TimeScales t = cm->time_scales(v);
            w = std::max(w, t.coupled_omega);
            if (t.collision < coll) {
                coll = t.collision;
                ov = t.overlap_ratio;
            }
        }
        return {ov, w};
    }
    /// A moving wall drives force chains to overlaps that do not depend on the stiffness, much
    /// deeper than a collision at v_ref: the coupled mode is checked again at the speed whose
    /// reference collision reaches time.squeeze_overlap (found by bisection in log v, so the
    /// kernel needs no law's scaling).
    void squeeze_scales() {
        const Real target = m.time.squeeze_overlap;
        if (!(target > 0) || !(m.fastest_wall() > 0) || !(ts.coupled_omega > 0) ||
            !(ts.overlap_ratio > 0) || ts.overlap_ratio >= target)
            return;
        Real lo = m.v_ref, hi = m.v_ref;
        for (int k = 0; k < 40 && overlap_and_omega(hi).first < target; ++k) hi *= 4;
        if (!(overlap_and_omega(hi).first >= target)) return;
        for (int k = 0; k < 60 && hi > lo * (1 + 1e-9); ++k) {
            const Real mid = std::sqrt(lo * hi);
            (overlap_and_omega(mid).first < target ? lo : hi) = mid;
        }
        squeeze_v = hi;
        squeeze_omega = overlap_and_omega(hi).second;
    }
    void time_step_report() {
        std::string r = "  time step: dt = " + fmt::format("{:.4g} s", m.dt);
        if (m.time.rayleigh_fraction > 0)
            r += fmt::format(" = {} x Rayleigh time {:.4g} s", m.time.rayleigh_fraction,
                             ts.rayleigh);
        else if (std::isfinite(ts.rayleigh))
            r += fmt::format(" ({:.3g} x Rayleigh time {:.4g} s)", m.dt / ts.rayleigh, ts.rayleigh);
        r += fmt::format(", {} steps, t_end = {:.6g} s\n", m.total, m.t_end);
        if (std::isfinite(ts.collision))
            r +=
                fmt::format("  collision check at v_ref = {:.3g} m/s (v_check {:.3g}, fastest wall "
                            "{:.3g}): shortest collision {:.4g} s = {:.1f} steps (min {}), peak "
                            "overlap {:.3g} R*\n",
                            m.v_ref, m.time.v_check, m.fastest_wall(), ts.collision,
                            ts.collision / m.dt, m.time.min_steps, ts.overlap_ratio);
        if (ts.coupled_omega > 0)
            r += fmt::format("  coupled tangential/rolling/rotation mode at v_ref: omega dt = "
                             "{:.3g} (stable below 2; error above time.max_coupled_omega_dt = "
                             "{}, warning above 0.8 x that)\n",
                             ts.coupled_omega * m.dt, m.time.max_coupled_wdt);
        if (squeeze_omega > 0)
            r += fmt::format("  squeeze check (moving walls): at time.squeeze_overlap = {} R* (the "
                             "reference collision at {:.3g} m/s) the coupled mode has omega dt = "
                             "{:.3g} (error above time.max_coupled_omega_dt = {})\n",
                             m.time.squeeze_overlap, squeeze_v, squeeze_omega * m.dt,
                             m.time.max_coupled_wdt);
        const Real step_disp = m.v_ref * m.dt;
        if (!m.models.empty())
            r += fmt::format("  skin check: skin {:.4g} m, v_ref dt = {:.4g} m per step: a rebuild "
                             "at most every {:.0f} steps at v_ref (max displacement skin/2)\n",
                             m.eng.skin, step_disp, std::floor(0.5 * m.eng.skin / step_disp));
        m.dt_report = r + details;
    }
    /// Steps per collision, the coupled mode, the reference overlap: errors or warnings.
    void time_step_checks() {
        if (std::isfinite(ts.collision)) {
            const Real spc = ts.collision / m.dt;
            if (spc < m.time.min_steps) {
                const std::string msg = fmt::format(
                    "time.dt = {:.4g} s resolves the shortest collision (t_c = {:.4g} s at {:.3g} "
                    "m/s) "
                    "with only {:.2f} steps (need >= {}): use time.dt <= {} s, soften the "
                    "contact, or set time.dt_check: warn",
                    m.dt, ts.collision, m.v_ref, spc, m.time.min_steps,
                    bound_down(ts.collision / m.time.min_steps));
                if (m.time.dt_check == "error")
                    throw ConfigError(fmt::format("{}: {}", R.file(), msg));
                m.warnings.push_back(msg);
            } else if (spc < m.time.warn_steps) {
                m.warnings.push_back(fmt::format(
                    "the shortest collision (t_c = {:.4g} s at {:.3g} m/s) is resolved with {:.2f} "
                    "steps (< time.warn_steps_per_collision = {}): restitution and overlaps are a "
                    "few "
                    "per cent off",
                    ts.collision, m.v_ref, spc, m.time.warn_steps));
            }
        }
        if (ts.coupled_omega > 0) {
            const Real wdt = ts.coupled_omega * m.dt;
            if (wdt > m.time.max_coupled_wdt) {
                const std::string msg = fmt::format(
                    "time.dt = {:.4g} s is too long for the coupled tangential/rolling/rotation "
                    "mode "
                    "of the contacts (omega = {:.4g} rad/s at the peak overlap at {:.3g} m/s, "
                    "faster "
                    "than the normal mode): omega dt = {:.3g} > time.max_coupled_omega_dt = {} "
                    "(velocity Verlet is unstable at 2): use time.dt <= {} s or set "
                    "time.dt_check: warn",
                    m.dt, ts.coupled_omega, m.v_ref, wdt, m.time.max_coupled_wdt,
                    bound_down(m.time.max_coupled_wdt / ts.coupled_omega));
                if (m.time.dt_check == "error")
                    throw ConfigError(fmt::format("{}: {}", R.file(), msg));
                m.warnings.push_back(msg);
            } else if (wdt > 0.8 * m.time.max_coupled_wdt) {
                m.warnings.push_back(fmt::format(
                    "the coupled tangential/rolling/rotation mode has omega dt = {:.3g} (> 0.8 x "
                    "time.max_coupled_omega_dt = {}): tangential forces are resolved coarsely",
                    wdt, m.time.max_coupled_wdt));
            }
        }
        if (squeeze_omega > 0 && squeeze_omega * m.dt > m.time.max_coupled_wdt) {
            const std::string msg = fmt::format(
                "time.dt = {:.4g} s is too long for a force chain squeezed by a moving wall: at "
                "time.squeeze_overlap = {} R* the coupled tangential/rolling/rotation mode has "
                "omega dt = {:.3g} > time.max_coupled_omega_dt = {} (a squeezed stack gains "
                "energy there): use time.dt <= {} s, or set time.squeeze_overlap (0: off) or "
                "time.dt_check: warn",
                m.dt, m.time.squeeze_overlap, squeeze_omega * m.dt, m.time.max_coupled_wdt,
                bound_down(m.time.max_coupled_wdt / squeeze_omega));
            if (m.time.dt_check == "error") throw ConfigError(fmt::format("{}: {}", R.file(), msg));
            m.warnings.push_back(msg);
        }
        if (ts.overlap_ratio > m.checks.warn_overlap)
            m.warnings.push_back(
                fmt::format("the peak overlap of the reference collision at {:.3g} m/s "
                            "is {:.3g} R* (> {}): stiffer contacts or lower speeds "
                            "keep overlaps small",
                            m.v_ref, ts.overlap_ratio, m.checks.warn_overlap));
    }
    /// The observers observer k reads must exist, be of a model it accepts and finish before it.
    void check_inputs(std::size_t k) {
        const ObserverEntry& self = m.observers[k];
        const auto* pp = dynamic_cast<const PostProcessor*>(self.obs);
        const std::string where = pp ? pp->where() + ": " : "observers." + self.name + ": ";
        auto listed = [&](const std::vector<std::string>& models) {
            std::vector<std::string> parts;
            for (const auto& model : models) {
                std::vector<std::string> v;
                for (const auto& e : m.observers)
                    if (e.model == model) v.push_back(e.name);
                parts.push_back(fmt::format("{} observers: {}", model,
                                            v.empty() ? std::string("none")
                                                      : fmt::format("{}", fmt::join(v, ", "))));
            }
            return fmt::format("{}", fmt::join(parts, "; "));
        };
        for (const ObserverInput& in : self.obs->inputs()) {
            std::size_t at = m.observers.size();
            for (std::size_t o = 0; o < m.observers.size(); ++o)
                if (m.observers[o].name == in.name) at = o;
            const bool ok = at < m.observers.size() &&
                            std::find(in.models.begin(), in.models.end(), m.observers[at].model) !=
                                in.models.end();
            const std::string kinds = fmt::format("{}", fmt::join(in.models, " or "));
            if (!ok && in.in_list)
                throw ConfigError(fmt::format("{}'{}' names '{}', which is no {} observer ({})",
                                              where, in.key, in.name, kinds, listed(in.models)));
            if (!ok)
                throw ConfigError(fmt::format("{}'{}: {}' names no {} observer ({})", where, in.key,
                                              in.name, kinds, listed(in.models)));
            if (at > k)
                throw ConfigError(fmt::format("{}the {} observer '{}' is listed after {}; list {} "
                                              "after it",
                                              where, m.observers[at].model, in.name, self.model,
                                              self.model));
        }
    }
    void bind_others() {
        ctx.dt = m.dt;
        ctx.t_end = m.t_end;
        for (const auto& e : m.observers) obs_names.push_back({e.name, e.model});
        ctx.geometry_names = &m.geom_names;
        ctx.observers = &obs_names;
        ctx.label_time = NAN;
        m.sample_order.clear();
        for (std::size_t k = 0; k < m.observers.size(); ++k)
            if (const auto* l = dynamic_cast<const Labeller*>(m.observers[k].obs)) {
                if (std::isnan(ctx.label_time)) ctx.label_time = l->label_time();
                for (const auto& c : l->label_columns()) label_columns.push_back(c);
                m.sample_order.push_back(k);
            }
        for (std::size_t k = 0; k < m.observers.size(); ++k)
            if (!dynamic_cast<const Labeller*>(m.observers[k].obs)) m.sample_order.push_back(k);
        ctx.label_columns = &label_columns;
        for (auto& c : m.owned) {
            bool is_model = false;
            for (auto& [cm, nm] : m.models) is_model |= (static_cast<Component*>(cm) == c.get());
            if (is_model) continue;
            ctx.self_observer = -1;
            for (std::size_t k = 0; k < m.observers.size(); ++k)
                if (static_cast<Component*>(m.observers[k].obs) == c.get()) {
                    ctx.self_observer = static_cast<int>(k);
                    check_inputs(k);
                }
            c->bind(ctx);
        }
        ctx.observers = nullptr;
        ctx.self_observer = -1;
        ctx.label_columns = nullptr;
    }
    void schedules() {
        for (std::size_t o = 0; o < m.observers.size(); ++o) {
            ObserverEntry& e = m.observers[o];
            e.sched = e.obs->schedule();
            if (e.sched.every_steps > 0)
                e.every = e.sched.every_steps;
            else if (e.sched.every_time > 0)
                e.every = std::max<std::int64_t>(1, std::llround(e.sched.every_time / m.dt));
            else
                e.every = 1;
            if (e.sched.every_time > 0 && e.sched.every_time < 0.5 * m.dt)
                throw ConfigError(
                    fmt::format("{}: observer '{}' has interval {} s, shorter than the time step "
                                "dt = {:.4g} s: "
                                "give an interval of at least dt (or every: 1 for every step)",
                                R.file(), e.name, e.sched.every_time, m.dt));
            if (e.sched.from > 0 && e.sched.from >= m.t_end)
                throw ConfigError(fmt::format(
                    "{}: observer '{}' has {} = {} s, at or after the end of the run (t_end = "
                    "{:.6g} "
                    "s): it would measure nothing; lower {} or raise time.end",
                    R.file(), e.name, e.sched.from_key, e.sched.from, m.t_end, e.sched.from_key));
        }
    }
    void finish() {
        for (Geometry* g : m.geoms)
            if (g->max_surface_speed() > 0) m.moving.push_back(g);
        if (m.ck.periodic_or_end() || opt.stop_at >= 0) {
            const auto bad = m.not_checkpointable();
            if (!bad.empty())
                throw ConfigError(fmt::format("{}: checkpoint: asks for checkpoints, but {} cannot "
                                              "save its state; remove it or "
                                              "the checkpoint: block",
                                              R.file(), fmt::join(bad, ", ")));
            if (opt.out_dir.empty() && !opt.check_only)
                throw ConfigError(fmt::format("{}: checkpoint: needs an output folder", R.file()));
        }
    }
};

} // namespace

void ParticleLimits::reserve(const Params& p, double n, const std::string& how) {
    if (!(n <= max_particles))
        p.fail(fmt::format("{} gives about {:.3g} particles, more than the {:.3g} a run can hold; "
                           "lower it",
                           how, n, max_particles));
    planned_total += n;
    const double need = planned_total * bytes_per_particle;
    if (available_bytes > 0 && need > available_bytes) {
        const std::string msg = fmt::format(
            "{} gives about {:.3g} particles ({:.3g} in all), which need about {:.3g} GiB, more "
            "than the {:.3g} GiB of memory available here; lower it{}",
            how, n, planned_total, need / 1073741824.0, available_bytes / 1073741824.0,
            memory_error ? " or set checks.memory: warn" : "");
        if (memory_error) p.fail(msg);
        if (warnings) warnings->push_back(msg);
    }
}

std::unique_ptr<Scene> Scene::build(Params root, PluginRegistry& reg, const BuildOptions& opt) {
    auto m = std::make_unique<Impl>();
    m->root = root;
    m->reg = &reg;
    m->opt = opt;
    Builder b{*m, reg, m->opt, m->root, opt.offline, {}, {}, {}, {}, {}, 0, 0, {}, {}, {}};
    b.plugins_and_name();
    b.kernel_blocks();
    b.species();
    m->nb = NeighbourConfig::parse(m->root);
    b.geometry();
    b.contacts();
    b.integrator();
    b.observers();
    b.particles();
    b.declare();
    b.resolve();
    b.bind_contacts();
    b.time_step();
    b.time_step_report();
    b.time_step_checks();
    b.bind_others();
    b.schedules();
    b.finish();
    m->build_report();
    for (const auto& w : m->warnings) std::fprintf(stderr, "gmix: warning: %s\n", w.c_str());
    return std::unique_ptr<Scene>(new Scene(std::move(m)));
}

std::size_t Scene::Impl::candidate_bytes() const {
    return pp.bytes_per_contact() + 15 * 8; // store row + batch columns
}

double Scene::Impl::memory_estimate_mb() const {
    const std::size_t np = std::max(P.size(), planned_r.size());
    std::size_t per_particle = 0;
    for (const auto& [nm, b] : P.column_bytes()) per_particle += b;
    return (static_cast<double>(np * per_particle) +
            12.0 * static_cast<double>(np) * static_cast<double>(candidate_bytes())) /
           1e6;
}

void Scene::Impl::build_report() {
    std::string r;
    r += fmt::format("composition report for '{}'\n", name);
    std::vector<std::size_t> per(species.size(), 0);
    for (auto s : P.species) ++per[static_cast<std::size_t>(s)];
    for (std::size_t k = 0; k < sources.size(); ++k)
        r += fmt::format("  particles[{}]: {}\n", k, sources[k]->report());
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
        r += fmt::format(
            "  memory estimate: {} particles x {} B + ~{} contact candidates x {} B = {:.1f} MB "
            "(assumes ~12 candidates per particle)\n",
            np, tot, 12 * np, candidate_bytes(), memory_estimate_mb());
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
                     checks.every, checks.warn_overlap, checks.abort_overlap,
                     checks.max_speed_factor * v_ref);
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
        const ContactModel* fm = fused_pair_model();
        line(
            Phase::contact_kinematics,
            fmt::format("kernel: particle-particle{}{}",
                        fm ? fmt::format(" fused with the law ({} lanes)", fm->pairs_target()) : "",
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

} // namespace gmix
