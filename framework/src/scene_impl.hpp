#pragma once
// The scene's private state, shared by the files that implement Scene: scene.cpp (accessors),
// scene_build.cpp (compose, resolve, bind, advise, report), scene_run.cpp (the stepper),
// scene_checkpoint.cpp and scene_output.cpp. Two parts stand alone: the kernel's config blocks
// (scene_config.hpp, parsed by scene_config.cpp) and the run-time checks with the overlap record
// (scene_monitor.hpp, scene_checks.cpp), which see the particles, the engine and the
// geometries through a MonitorView, not the scene.
#include <gmix/core/version.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/build_id.hpp>
#include <gmix/scene/scene.hpp>

#include "checkpoint.hpp"
#include "domain.hpp"
#include "scene_config.hpp"
#include "scene_monitor.hpp"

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

// Hidden: the nested class would otherwise inherit the exported visibility of Scene.
struct __attribute__((visibility("hidden"))) Scene::Impl : RunMonitor {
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
    std::unique_ptr<Domain> domain; // a distributed run's processes (null: serial)
    // a distributed run (scene_dist.cpp)
    ParticleStore gathered;             // first process: every particle in id order, to observe
    std::vector<WallLoads> dist_loads;  // the loads on the geometries, summed over the processes
    Real dist_energy = 0;               // the contact energy, summed over the processes
    std::vector<bool> energy_observers; // per observer: it reads the contact energy
    std::vector<std::uint8_t> energy_count_; // per pair in the batch: counted here
    /// The contact models' stored energy, exactly, over the pairs with count_pp[k] != 0 (null:
    /// all) and every wall contact.
    ExactSum contact_energy_sum(const std::uint8_t* count_pp);
    std::vector<std::array<int, 2>> where_from; // per phase: who described the deepest contacts
    std::vector<std::array<Real, 2>> seen_max;
    std::vector<std::int64_t> stats_buf; // the per-step counts summed over the processes
    /// This step's overlap statistics into the record (summed over the processes first).
    void record_step_overlaps();
    /// The observers due at this step, on the first process over the gathered particles.
    void sample_distributed(const SceneView& view, const StepInfo& info, bool start, bool end);
    /// results.h5 from the first process, with every particle and the record of all processes.
    void write_results_distributed(RunSummary& s);
    std::string traffic_report(std::int64_t steps);
    TimeConfig time;
    CheckpointConfig ck;
    NeighbourConfig nb;
    std::string dt_report;
    std::map<std::string, std::vector<Real>> pair_tables;
    /// What the run-time checks (RunMonitor, the base) read at this step.
    MonitorView monitor_view() const {
        return {P, eng, pw, geoms, geom_names, step, t, dt, opt.out_dir};
    }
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
    ParticleStore insert_view_; // distributed insertion: every particle's id, position, radius
    void maybe_insert();
    // checkpoints
    std::int64_t first_step = 0; // step the run continued from (0: fresh)
    std::string restarted_from;
    /// Names of the composed components that do not save their state (empty: checkpointable).
    std::vector<std::string> not_checkpointable() const;
    StateMap state_map() const { return state_map(P, pp, pw, false); }
    /// With the particles and contacts given (a distributed run's, gathered in id order).
    StateMap state_map(const ParticleStore& ps, const ContactStore& cpp, const ContactStore& cpw,
                       bool force_rebuild) const;
    void save_counters(StateWriter& w) const; // step, time, random engine, overlap record
    /// stores, engine, sources, every component
    void save_components(StateWriter& w, const ParticleStore& ps, const ContactStore& cpp,
                         const ContactStore& cpw, bool force_rebuild) const;
    /// Distributed: every particle and touching contact gathered, written by the first process.
    void save_checkpoint_distributed(const std::string& path);
    /// Distributed: each phase's deepest-contact texts from the process that described them.
    void resolve_where();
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
    std::size_t candidate_bytes() const;
    double memory_estimate_mb() const;
    void build_report();
    void write_results(const RunSummary& s);
};

std::string slots_text(unsigned s);
int lowest_slot(unsigned s);
/// A checkpoint's particles and contacts must make sense before the run uses them.
void validate_loaded(const StateReader& r, const ParticleStore& P, std::size_t n_species,
                     const ContactStore& pp, const ContactStore& pw,
                     const std::vector<Geometry*>& geoms);
/// The current time as ISO 8601 UTC text (for provenance).
std::string utc_now_text();

} // namespace gmix
