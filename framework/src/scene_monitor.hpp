#pragma once
// The run-time checks and the overlap record (scene_checks.cpp): the tripwires on overlap,
// speed and finite state, the per-phase depth record and its end-of-run warning. They see the
// particles, the contact engine and the geometries through MonitorView, not the whole scene.
#include "engine.hpp"
#include "scene_config.hpp"

#include <gmix/data/contact_store.hpp>
#include <gmix/data/particle_store.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace gmix {

class Geometry;

/// What the checks read at a step.
struct MonitorView {
    const ParticleStore& P;
    const ContactEngine& eng;
    const ContactStore& pw;
    const std::vector<Geometry*>& geoms;
    const std::vector<std::string>& geom_names;
    std::int64_t step;
    Real t, dt;
    const std::string& out_dir; // for abort_state.h5 ("" : none)
};

struct RunMonitor {
    ChecksConfig checks;
    Real v_ref = 1.0; // m/s: the reference speed of the speed tripwire
    Real max_overlap_seen = 0;
    std::int64_t overlap_warnings = 0;
    std::vector<PhaseOverlap> phases;
    std::size_t phase_now = 0;

    /// Adds this step's overlap statistics to the current phase; stops past abort_overlap.
    void record_overlaps(const MonitorView& v);
    /// The tripwires (finite state, speed, overlap); throws RuntimeError naming the particle.
    void run_checks(const MonitorView& v);
    /// At the end of a run: the warning when the last phase ran deep (checks.warn_deep_fraction),
    /// or "" (printed to stderr and written to results.h5 as /run/overlap warning).
    std::string depth_warning() const;

private:
    void check_finite(const MonitorView& v) const;
    static void dump_state(const MonitorView& v, const std::string& why);
};

// The checks at build (scene_checks.cpp).
/// Signed distances (m) of the points x to element e of geometry g (negative: behind it).
std::vector<Real> distances_to(const Geometry& g, int e, const std::vector<Vec3>& x,
                               const std::vector<Real>& r);
/// No geometry reaches into another: the surface-mesh vertices of each against the others.
void check_geometry_overlap(const std::vector<Geometry*>& geoms,
                            const std::vector<std::string>& names, std::vector<Params>& params);
/// Memory the machine can give a new run (MemAvailable, bytes); 0 when unknown.
double available_memory_bytes();

} // namespace gmix
