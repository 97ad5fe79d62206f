// results.h5 at the end of a run.
#include "scene_impl.hpp"

#ifndef GMIX_GIT_COMMIT
#define GMIX_GIT_COMMIT "unknown"
#endif

namespace gmix {

namespace {
/// Version, build, time of writing, the config as given and resolved, the plugins.
void write_provenance(ResultSink& sink, const Scene::Impl& m) {
    sink.attr("/", "gmix_version", std::string(GMIX_VERSION_STRING));
    sink.attr("/", "git_commit", std::string(GMIX_GIT_COMMIT));
    sink.attr("/", "build_id", std::string(GMIX_BUILD_ID));
    sink.attr("/", "name", m.name);
    sink.attr("/", "created", utc_now_text());
    sink.write_string("/provenance/config", m.root.source_text());
    sink.write_string("/provenance/config_file", m.root.file());
    sink.write_string("/provenance/resolved_config", m.root.resolved_yaml());
    std::string plugins;
    for (const auto& p : m.reg->plugins()) plugins += fmt::format("{} {} {}\n", p[0], p[1], p[2]);
    sink.write_string("/provenance/plugins", plugins);
}

/// The overlap record of every phase of the run.
void write_overlaps(ResultSink& sink, const Scene::Impl& m) {
    sink.attr("/run/overlap", "count_above", m.eng.deep_ratio);
    sink.attr("/run/overlap", "deep_above", m.eng.deep_ratio2);
    sink.attr("/run/overlap", "warn_deep_fraction", m.checks.warn_deep_fraction);
    sink.attr("/run/overlap", "warning", m.depth_warning());
    sink.attr("/run/overlap", "units",
              std::string("max_*: overlap / R*; deep_*: contacts whose overlap ever exceeded "
                          "count_above R* (each counted once); contact_steps*: touching "
                          "contacts summed over the steps; fraction_above*, fraction_deep*: "
                          "share of those contact-steps deeper than count_above, deep_above R*; "
                          "mean_depth*: contact-time-weighted mean overlap / R*; suffix _pp "
                          "particle pairs, _pw walls, none both; t_from, t_to: s"));
    for (const auto& q : m.phases) {
        const std::string g = "/run/overlap/" + q.name;
        sink.attr(g, "t_from", q.t_from);
        sink.attr(g, "t_to", std::isfinite(q.t_to) ? q.t_to : m.t_end);
        sink.attr(g, "steps", static_cast<Real>(q.steps));
        sink.attr(g, "max_pp", q.max_pp);
        sink.attr(g, "max_pw", q.max_pw);
        sink.attr(g, "max", std::max(q.max_pp, q.max_pw));
        sink.attr(g, "deep_pp", static_cast<Real>(q.deep_pp));
        Real dw = 0;
        for (std::size_t k = 0; k < q.deep_pw.size(); ++k) {
            sink.attr(g, "deep_pw_" + m.geom_names[k], static_cast<Real>(q.deep_pw[k]));
            dw += static_cast<Real>(q.deep_pw[k]);
        }
        sink.attr(g, "deep_pw", dw);
        sink.attr(g, "deepest_pp", q.where_pp);
        sink.attr(g, "deepest_pw", q.where_pw);
        const char* fam[] = {"_pp", "_pw", ""};
        for (int f = -1; f < 2; ++f) {
            const std::string sfx = fam[f < 0 ? 2 : f];
            const std::int64_t n =
                f < 0 ? q.contact_steps[0] + q.contact_steps[1] : q.contact_steps[f];
            sink.attr(g, "contact_steps" + sfx, static_cast<Real>(n));
            sink.attr(g, "fraction_above" + sfx, q.fraction_above(false, f));
            sink.attr(g, "fraction_deep" + sfx, q.fraction_above(true, f));
            sink.attr(g, "mean_depth" + sfx, q.mean_depth(f));
        }
    }
}

/// The final particle state in id order (small; trajectories are the writer plugin's job).
void write_final_state(ResultSink& sink, const ParticleStore& P) {
    std::vector<std::size_t> order;
    P.id_order(order);
    std::vector<Real> xs;
    xs.reserve(3 * P.size());
    auto vec3 = [&](const char* name, const std::vector<Vec3>& c) {
        xs.clear();
        for (std::size_t a : order) xs.insert(xs.end(), {c[a].x(), c[a].y(), c[a].z()});
        sink.write(name, xs, 3);
    };
    vec3("/final/position", P.x);
    vec3("/final/velocity", P.v);
    if (P.has_rotation()) vec3("/final/angular_velocity", P.omega);
    xs.clear();
    for (std::size_t a : order) xs.push_back(P.radius[a]);
    sink.write("/final/radius", xs);
    std::vector<std::int64_t> ids;
    for (std::size_t a : order) ids.push_back(P.id[a]);
    sink.write_int("/final/id", ids);
}
} // namespace

void Scene::Impl::write_results(const RunSummary& s) {
    fs::create_directories(opt.out_dir);
    const std::string path = (fs::path(opt.out_dir) / "results.h5").string();
    ResultSink sink(path);
    write_provenance(sink, *this);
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
    sink.attr("/run", "spatial_sorts", static_cast<Real>(sorts)); // storage order only
    const ContactModel* fm = fused_pair_model();
    sink.attr("/run", "pairs_simd", fm ? fm->pairs_target() : std::string("batch"));
    sink.attr("/run", "max_overlap", max_overlap_seen);
    write_overlaps(sink, *this);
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
    write_final_state(sink, P);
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
