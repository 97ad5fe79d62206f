#pragma once
// The scene's private state, shared by the files that implement Scene: scene.cpp (accessors),
// scene_config.cpp (the kernel's config blocks), scene_build.cpp (compose, resolve, bind,
// advise, report), scene_run.cpp (the stepper), scene_checks.cpp (run-time checks),
// scene_checkpoint.cpp and scene_output.cpp.
#include <gmix/core/version.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/build_id.hpp>
#include <gmix/scene/scene.hpp>

#include "checkpoint.hpp"

#include "engine.hpp"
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

namespace gmix {
namespace fs = std::filesystem;

/// time: the time step (a value or a fraction of the Rayleigh time), the run length and the
/// time-step checks.
struct TimeConfig {
    Params node;                // time: (for errors found once the time scales are known)
    Real dt = 0;                // s; 0 with rayleigh_fraction
    Real rayleigh_fraction = 0; // > 0: dt from the Rayleigh time
    std::optional<Real> t_end;
    std::optional<std::int64_t> steps;
    std::string dt_check = "error";
    Real min_steps = 8, warn_steps = 10, max_coupled_wdt = 1.0, v_check = 1.0;
    Real squeeze_overlap = 0.5; // overlap / R* of the squeeze check (moving walls); 0: off
    static TimeConfig parse(Params& root, const TrajectoryReader* offline, Real analyze_until);
};

/// checks: the run-time tripwires and the overlap record's phases.
struct ChecksConfig {
    std::int64_t every = 100;
    Real warn_overlap = 0.1, abort_overlap = 0.5, max_speed_factor = 20;
    bool memory_error = true;
    Real count_above = 0.3, deep_above = 0.5;
    Real warn_deep_fraction = 2e-4; // of the last phase's contact-steps above deep_above
    std::vector<PhaseOverlap> phases;
    static ChecksConfig parse(Params& root);
};

/// checkpoint: when to write one and where.
struct CheckpointConfig {
    std::int64_t every = 0;
    Real minutes = 0;
    std::string file = "checkpoint.h5";
    bool at_signal = true, at_end = false;
    bool periodic_or_end() const { return every > 0 || minutes > 0 || at_end; }
    /// After step `step` (the run's last if last), seconds since the previous checkpoint.
    bool due(std::int64_t step, bool last, double seconds) const {
        if (last) return at_end;
        return (every > 0 && step % every == 0) || (minutes > 0 && seconds >= 60.0 * minutes);
    }
    static CheckpointConfig parse(Params& root);
};

/// neighbor and kernel: the neighbour search and execution options.
struct NeighbourConfig {
    Params node; // neighbor: (the default skin is recorded once the radii are known)
    std::optional<Real> skin;
    bool fuse_slots = false, wall_bounds = true, fine_grid = false, fused_pairs = true;
    Real rebuild_fraction = 0.5;
    int sort_every = 10;
    static NeighbourConfig parse(Params& root);
};

/// Bounds checked before any particle is sampled: a hard ceiling on the number of particles,
/// and the memory a run of that many would need against what the machine has.
struct ParticleLimits {
    double max_particles = 1e9;
    double bytes_per_particle = 2560; // measured resident size of a stirred-bed run
    double available_bytes = 0;       // 0: unknown (no check)
    bool memory_error = true;         // false: only warn
    std::vector<std::string>* warnings = nullptr;
    double planned_total = 0;
    /// A source asks for n more particles (how: the key that gave the number).
    void reserve(const Params& p, double n, const std::string& how);
};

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

// Hidden: the nested class would otherwise inherit the exported visibility of Scene.
struct __attribute__((visibility("hidden"))) Scene::Impl {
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
    /// The order observers sample in at a step: the labellers first (config order), then the
    /// others (config order). They finish in config order.
    std::vector<std::size_t> sample_order;
    std::vector<HistorySpec> history;
    Real dt = 0, t_end = 0, t = 0;
    std::int64_t step = 0, total = 0;
    // t = t_origin + (step - origin_step) dt: (0, 0) unless a run continued with another dt
    Real t_origin = 0;
    std::int64_t origin_step = 0;
    Vec3 g{0, -9.81, 0};
    bool forces_valid = false;
    TimeConfig time;
    ChecksConfig checks;
    CheckpointConfig ck;
    NeighbourConfig nb;
    Real v_ref = 1.0;
    std::string dt_report;
    std::map<std::string, std::vector<Real>> pair_tables;
    // run-time checks
    Real max_overlap_seen = 0;
    std::int64_t overlap_warnings = 0;
    std::vector<PhaseOverlap> phases;
    std::size_t phase_now = 0;
    void record_overlaps();
    void run_checks();
    /// At the end of a run: the warning when the last phase ran deep (checks.warn_deep_fraction),
    /// or "" (printed to stderr and written to results.h5 as /run/overlap warning).
    std::string depth_warning() const;
    void dump_state(const std::string& why) const;
    std::string report;
    std::vector<std::string> warnings;
    RunSummary summary;
    std::uint64_t seed = 0;
    std::mt19937_64 rng;
    /// The particle sources (the particles: list, in order), their contexts and the bounds on
    /// what they may plan.
    std::vector<ComponentPtr> source_owned;
    std::vector<Source*> sources;
    std::vector<SourceContext> source_ctx;
    ParticleLimits limits;
    std::vector<Real> planned_r, species_rmin;
    std::vector<int> planned_s;
    std::size_t inserted_total = 0;
    void maybe_insert();
    // checkpoints
    std::int64_t first_step = 0; // step the run continued from (0: fresh)
    std::string restarted_from;
    /// Names of the composed components that do not save their state (empty: checkpointable).
    std::vector<std::string> not_checkpointable() const;
    StateMap state_map() const;
    void save_counters(StateWriter& w) const;   // step, time, random engine, overlap record
    void save_components(StateWriter& w) const; // stores, engine, sources, every component
    /// What a restart must match: the resolved config without the keys a continuation may change.
    std::string restart_digest() const {
        return root.resolved_yaml_without({"time.end", "time.steps", "checkpoint"});
    }
    std::string checkpoint_path() const { return (fs::path(opt.out_dir) / ck.file).string(); }

    using PhaseTimes = std::array<double, static_cast<int>(Phase::count)>;
    std::vector<Geometry*> moving; // geometries with prescribed motion
    void compute_forces(bool allow_rebuild, PhaseTimes* ph = nullptr);
    /// One step of the fixed phase list (insertion, integrate_pre, move_geometry, forces,
    /// body_forces, integrate_post); adds the wall time of each phase to ph if given.
    void step_once(PhaseTimes* ph);
    /// Reorder the particles by neighbour cell (cache locality); contacts follow by renumbering.
    void sort_particles();
    /// The contact model whose fused particle-pair pass runs (null: the batch path).
    const ContactModel* fused_pair_model() const;
    std::vector<Index> order_, new_of_old_;
    std::vector<ContactModel*> model_ptrs_;
    std::int64_t sorts = 0;
    Real fastest_wall() const {
        Real v = 0;
        for (const Geometry* g : geoms) v = std::max(v, g->max_surface_speed());
        return v;
    }
    void body_forces();
    void check_finite() const;
    std::size_t candidate_bytes() const;
    double memory_estimate_mb() const;
    void build_report();
    void write_results(const RunSummary& s);
};

/// Frames of an offline analysis: those at t <= until (the frames are in time order).
std::size_t analyzed_frames(const TrajectoryReader& tr, Real until);
std::string slots_text(unsigned s);
int lowest_slot(unsigned s);
/// Signed distances (m) of the points x to element e of geometry g (negative: behind it).
std::vector<Real> distances_to(const Geometry& g, int e, const std::vector<Vec3>& x,
                               const std::vector<Real>& r);
/// No geometry reaches into another: the surface-mesh vertices of each against the others.
void check_geometry_overlap(const std::vector<Geometry*>& geoms,
                            const std::vector<std::string>& names, std::vector<Params>& params);
/// A checkpoint's particles and contacts must make sense before the run uses them.
void validate_loaded(const StateReader& r, const ParticleStore& P, std::size_t n_species,
                     const ContactStore& pp, const ContactStore& pw,
                     const std::vector<Geometry*>& geoms);
/// The current time as ISO 8601 UTC text (for provenance).
std::string utc_now_text();
/// Memory the machine can give a new run (MemAvailable, bytes); 0 when unknown.
double available_memory_bytes();

} // namespace gmix
