#pragma once
// The kernel's own configuration blocks (time, checks, checkpoint, neighbor/kernel), the
// particle limits and an observer's schedule entry: data that reads itself from the config,
// without the scene (scene_config.cpp implements the parsers).
#include <gmix/config/params.hpp>
#include <gmix/scene/component.hpp>
#include <gmix/scene/scene.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gmix {

class TrajectoryReader;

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

/// Frames of an offline analysis: those at t <= until (the frames are in time order).
std::size_t analyzed_frames(const TrajectoryReader& tr, Real until);

} // namespace gmix
