// The kernel's own configuration blocks (time, checks, checkpoint, neighbor/kernel), each a
// typed struct that reads itself. Read in this order by Scene::build (the resolved config and the
// generated reference follow it).
#include "scene_config.hpp"

#include <gmix/io/trajectory.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gmix {

TimeConfig TimeConfig::parse(Params& R, const TrajectoryReader* off, Real analyze_until) {
    TimeConfig c;
    if (off && R.has("time"))
        R.fail_key("time", "offline analysis takes the times of the trajectory's frames; remove "
                           "'time:'");
    c.node = R.child("time", "time stepping");
    Params& T = c.node;
    if (!R.has("time") && !off)
        R.fail("missing required block 'time:' (give time.dt in s and time.end in s)");
    Params D = T.child("dt", "time step: a value (s) or {rayleigh_fraction: f}");
    if (off) {
        c.dt = off->dt();
        const std::size_t used = analyzed_frames(*off, analyze_until);
        c.steps = used ? off->steps()[used - 1] : 0;
    } else if (D.is_map()) {
        c.rayleigh_fraction =
            D.get<Real>("rayleigh_fraction", 0.2, in_range_open_lo(0, 1),
                        "dt as a fraction of the Rayleigh time of the smallest particle");
    } else {
        c.dt = T.get<Real>("dt", gt(0), "time step (s), or {rayleigh_fraction: f}");
    }
    if (!off) {
        c.t_end = T.maybe<Real>("end", gt(0), "simulated time to run (s)");
        c.steps = T.maybe<std::int64_t>("steps", ge(0), "number of steps (instead of end)");
        if (c.t_end && c.steps) T.fail("give either time.end or time.steps, not both");
        if (!c.t_end && !c.steps) T.fail("missing time.end (s) or time.steps");
    }
    c.dt_check = T.choice("dt_check", "error", {"error", "warn"},
                          "too few steps per collision: stop (error) or only warn");
    c.min_steps = T.get<Real>("min_steps_per_collision", 8.0, gt(0),
                              "fewest time steps that must resolve the shortest collision");
    c.warn_steps = T.get<Real>("warn_steps_per_collision", 10.0, gt(0),
                               "warn when the shortest collision has fewer time steps");
    c.max_coupled_wdt = T.get<Real>(
        "max_coupled_omega_dt", 1.0, Bound{Bound::Kind::range, 1e-3, 2.0},
        "largest omega dt of the coupled tangential/rolling/rotation mode (stability limit 2)");
    c.squeeze_overlap = T.get<Real>(
        "squeeze_overlap", 0.5, ge(0),
        "overlap / R* at which the coupled mode is checked again when walls move (a moving wall "
        "squeezes force chains to about this depth whatever the stiffness); 0: off");
    c.v_check = T.get<Real>("v_check", 1.0, gt(0),
                            "reference impact speed for the collision check (m/s); the fastest "
                            "wall speed is used when larger");
    return c;
}

ChecksConfig ChecksConfig::parse(Params& R) {
    ChecksConfig c;
    Params K = R.child("checks", "run-time tripwires");
    c.every = K.get<std::int64_t>("every", 100, gt(0), "check the state every N steps");
    c.warn_overlap = K.get<Real>("warn_overlap", 0.1, gt(0), "warn when overlap / R* exceeds this");
    c.abort_overlap =
        K.get<Real>("abort_overlap", 0.5, gt(0), "stop when overlap / R* exceeds this");
    c.max_speed_factor = K.get<Real>("max_speed_factor", 20.0, gt(1),
                                     "stop when a particle is faster than this multiple of "
                                     "max(v_check, fastest wall speed)");
    c.memory_error =
        K.choice("memory", "error", {"error", "warn"},
                 "a run that would need more memory than the machine has available "
                 "(about 2.5 KiB per particle): stop at check (error) or only warn") == "error";
    c.count_above = K.get<Real>(
        "count_above", 0.3, gt(0),
        "count the contacts (once each) whose overlap / R* ever exceeds this, per phase, and "
        "the share of contact-steps deeper than this");
    c.deep_above = K.get<Real>("deep_above", 0.5, gt(0),
                               "the share of contact-steps deeper than this overlap / R* is "
                               "recorded per phase (the deep-contact fraction)");
    c.warn_deep_fraction = K.get<Real>(
        "warn_deep_fraction", 2e-4, in_range(0, 1),
        "warn at the end of a run when more than this share of the last phase's contact-steps "
        "(the production) was deeper than deep_above");
    Real from = 0;
    for (Params q : K.list("phases", "named phases of the run for the overlap record, e.g. "
                                     "[{name: filling, until: 1.0}, {name: production}]")) {
        PhaseOverlap ph;
        ph.name = q.get<std::string>("name", any(), "phase name");
        const Real until =
            q.get<Real>("until", kInf, gt(0), "the phase ends at this time (s); the last: the end");
        if (q.describing()) continue;
        if (ph.name.empty()) q.fail_key("name", "a phase needs a non-empty name");
        for (const auto& o : c.phases)
            if (o.name == ph.name) q.fail_key("name", "phase '" + ph.name + "' is named twice");
        if (!c.phases.empty() && !std::isfinite(c.phases.back().t_to))
            q.fail_key("until", "only the last phase may leave out 'until'");
        if (until <= from)
            q.fail_key("until", fmt::format("phases must follow each other in time: {} s is "
                                            "not after the previous phase's end {} s",
                                            until, from));
        ph.t_from = from;
        ph.t_to = until;
        from = until;
        c.phases.push_back(ph);
    }
    if (c.phases.empty() || std::isfinite(c.phases.back().t_to)) {
        PhaseOverlap ph;
        ph.name = c.phases.empty() ? "run" : "after";
        ph.t_from = from;
        ph.t_to = kInf;
        c.phases.push_back(ph);
    }
    return c;
}

CheckpointConfig CheckpointConfig::parse(Params& R) {
    CheckpointConfig c;
    Params C = R.child("checkpoint", "checkpoint/restart (the file goes to the output folder)");
    c.every = C.get<std::int64_t>("every", 0, ge(0), "write a checkpoint every N steps (0: never)");
    c.minutes = C.get<Real>("wall_minutes", 0.0, ge(0),
                            "write a checkpoint every M minutes of wall-clock time (0: "
                            "never)");
    c.file = C.get<std::string>("file", "checkpoint.h5", any(),
                                "checkpoint file name in the output folder (replaced "
                                "atomically each time)");
    c.at_signal = C.get<bool>("at_signal", true, any(),
                              "at SIGINT/SIGTERM write a checkpoint before stopping");
    c.at_end = C.get<bool>("at_end", false, any(),
                           "write a checkpoint after the last step (to extend the run "
                           "later with a larger time.end)");
    return c;
}

NeighbourConfig NeighbourConfig::parse(Params& R) {
    NeighbourConfig c;
    c.node = R.child("neighbor", "neighbour search");
    Params& N = c.node;
    c.skin = N.maybe<Real>("skin", gt(0), "Verlet skin (m); default: half the mean radius");
    Params K = R.child("kernel", "kernel execution options");
    c.fuse_slots = K.get<bool>(
        "fuse_slots", false, any(),
        "run the contact models right after the kinematics of each thread's chunk (cache reuse; "
        "the kinematics phase time then includes the slots); false: separate, timed phases");
    c.fused_pairs = K.get<bool>(
        "fused_pairs", true, any(),
        "when the only contact model has a fused particle-pair pass (hertz_mindlin_rolling), "
        "run it: kinematics, law and forces in one vectorised pass, the same bits as the batch "
        "path; false: the batch path");
    c.wall_bounds = N.get<bool>(
        "wall_bounds", true, any(),
        "query a geometry element only for particles near its bounding box (when the geometry "
        "gives one, e.g. the agitator blades)");
    c.fine_grid =
        N.choice("grid", "plain", {"plain", "fine"},
                 "plain: cells of 2 R_max + skin, 27 per search; fine: cells of 2 R_min + skin, "
                 "each particle scans the cells its own reach R + R_max + skin needs") == "fine";
    c.rebuild_fraction = N.get<Real>(
        "rebuild_fraction", 0.5, in_range_open_lo(0, 0.5),
        "rebuild when a particle (or a moving wall surface) moved more than this x skin since the "
        "last build; 0.5 is the largest safe value (two particles closing in)");
    c.sort_every = N.get<int>(
        "sort_every", 10, ge(0),
        "reorder the particles by neighbour cell every this many full rebuilds, for cache "
        "locality (0: never); results depend on it only through summation order");

    return c;
}

} // namespace gmix
