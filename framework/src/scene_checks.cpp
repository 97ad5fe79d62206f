// Checks: geometry overlap at build, and the run-time tripwires (finite state, speed, overlap).
#include "scene_monitor.hpp"

#include <gmix/core/mesh.hpp>
#include <gmix/io/result_sink.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace gmix {
namespace fs = std::filesystem;

/// Signed distances (m) of the points x to element e of geometry g (negative: behind its
/// surface, inside its solid).
std::vector<Real> distances_to(const Geometry& g, int e, const std::vector<Vec3>& x,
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
void check_geometry_overlap(const std::vector<Geometry*>& geoms,
                            const std::vector<std::string>& names, std::vector<Params>& params) {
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

void RunMonitor::check_finite(const MonitorView& v) const {
    const ParticleStore& P = v.P;
    const bool rot = P.has_rotation();
    for (std::size_t a = 0; a < P.size(); ++a) {
        const char* what = !P.x[a].allFinite()                ? "position"
                           : !P.v[a].allFinite()              ? "velocity"
                           : !P.f[a].allFinite()              ? "force"
                           : (rot && !P.omega[a].allFinite()) ? "angular velocity"
                                                              : nullptr;
        if (what) {
            dump_state(v, "non-finite state");
            throw RuntimeError(fmt::format(
                "particle id {} has a non-finite {} at step {} (t = {:.6g} s): the simulation "
                "became unstable; reduce time.dt (now {:.4g} s) or check the contact stiffness",
                P.id[a], what, v.step, v.t, v.dt));
        }
    }
}

void RunMonitor::record_overlaps(const MonitorView& v) {
    const ParticleStore& P = v.P;
    const ContactEngine& eng = v.eng;
    const Real t = v.t, dt = v.dt;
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
            o.max_pw, P.id[a], P.radius[a], pos(a), v.geom_names[g],
            v.geoms[g]->element_name(v.pw.element[static_cast<std::size_t>(B.row[k])]), t);
    }
    ph.max_pp = std::max(ph.max_pp, o.max_pp);
    ph.max_pw = std::max(ph.max_pw, o.max_pw);
    ph.deep_pp += o.deep_pp;
    ph.deep_pw.resize(o.deep_pw.size(), 0);
    for (std::size_t g = 0; g < o.deep_pw.size(); ++g) ph.deep_pw[g] += o.deep_pw[g];
    for (std::size_t f = 0; f < 2; ++f) {
        ph.contact_steps[f] += o.touching[f];
        ph.steps_above[f] += o.above1[f];
        ph.steps_deep[f] += o.above2[f];
        ph.depth_sum[f] += static_cast<Real>(o.depth_sum[f]) / ContactEngine::kDepthUnit;
    }
    const Real mx = std::max(o.max_pp, o.max_pw);
    max_overlap_seen = std::max(max_overlap_seen, mx);
    if (mx > checks.abort_overlap) run_checks(v); // names the contact and stops
}

std::string RunMonitor::depth_warning() const {
    if (phases.empty()) return "";
    const PhaseOverlap& q = phases.back();
    const Real f = q.fraction_above(true);
    if (q.steps == 0 || !(f > checks.warn_deep_fraction)) return "";
    return fmt::format("{:.3g} of the contact-steps of phase '{}' were deeper than {} R* (more "
                       "than checks.warn_deep_fraction = {:.3g}; mean depth {:.3g} R*): "
                       "answers that depend on depth (tm_xy, power, the CG cycle time) may "
                       "differ from a 10x stiffer contact's by more than their seed spread "
                       "(the accuracy map that gmix check quotes measures by how much)",
                       f, q.name, checks.deep_above, checks.warn_deep_fraction, q.mean_depth());
}

void RunMonitor::run_checks(const MonitorView& v) {
    const ParticleStore& P = v.P;
    const std::int64_t step = v.step;
    const Real t = v.t, dt = v.dt;
    check_finite(v);
    const Real vmax = checks.max_speed_factor * v_ref;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const Real sp = P.v[a].norm();
        if (sp > vmax) {
            dump_state(v, "speed tripwire");
            throw RuntimeError(fmt::format(
                "particle id {} moves at {:.4g} m/s at step {} (t = {:.6g} s), more than "
                "checks.max_speed_factor = {} x {:.3g} m/s: the run is unstable (reduce time.dt, "
                "now {:.4g} s) or the limit is too low",
                P.id[a], sp, step, t, checks.max_speed_factor, v_ref, dt));
        }
    }
    auto scan = [&](const BatchData& B, bool wall) {
        for (std::size_t k = 0; k < B.n; ++k) {
            const Real r = B.overlap[k] / B.rstar[k];
            if (r <= checks.warn_overlap) {
                max_overlap_seen = std::max(max_overlap_seen, r);
                continue;
            }
            max_overlap_seen = std::max(max_overlap_seen, r);
            const std::size_t a = static_cast<std::size_t>(B.i[k]);
            const std::string other =
                wall ? fmt::format("geometry '{}' element {}",
                                   v.geom_names[static_cast<std::size_t>(B.j[k])],
                                   v.geoms[static_cast<std::size_t>(B.j[k])]->element_name(
                                       v.pw.element[static_cast<std::size_t>(B.row[k])]))
                     : fmt::format("particle id {}", P.id[static_cast<std::size_t>(B.j[k])]);
            if (r > checks.abort_overlap) {
                dump_state(v, "overlap tripwire");
                throw RuntimeError(fmt::format(
                    "overlap {:.3g} R* between particle id {} and {} at step {} (t = {:.6g} s) "
                    "exceeds checks.abort_overlap = {} (speed {:.3g} m/s): a pinched particle or "
                    "too soft/too fast a contact",
                    r, P.id[a], other, step, t, checks.abort_overlap, P.v[a].norm()));
            }
            if (overlap_warnings++ < 5)
                std::fprintf(stderr,
                             "gmix: warning: overlap %.3g R* between particle id %lld and %s at "
                             "step %lld (speed %.3g m/s) exceeds checks.warn_overlap = %g\n",
                             r, static_cast<long long>(P.id[a]), other.c_str(),
                             static_cast<long long>(step), P.v[a].norm(), checks.warn_overlap);
        }
    };
    scan(v.eng.pp_batch, false);
    scan(v.eng.pw_batch, true);
}

void RunMonitor::dump_state(const MonitorView& v, const std::string& why) {
    const ParticleStore& P = v.P;
    const std::string& out_dir = v.out_dir;
    if (out_dir.empty()) return;
    try {
        fs::create_directories(out_dir);
        ResultSink sink((fs::path(out_dir) / "abort_state.h5").string());
        sink.attr("/", "reason", why);
        sink.attr("/", "step", static_cast<Real>(v.step));
        sink.attr("/", "t", v.t);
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
                     out_dir.c_str());
    } catch (const std::exception&) {
        // the dump is a courtesy; the original error is what matters
    }
}

/// Memory the machine can give a new run (MemAvailable, bytes); 0 when unknown.
double available_memory_bytes() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    double kb = 0;
    std::string unit;
    while (in >> key >> kb >> unit)
        if (key == "MemAvailable:") return kb * 1024.0;
    return 0;
}

} // namespace gmix
