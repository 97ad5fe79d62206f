#pragma once
// Scene: owns the stores, species, components and time, and runs the fixed phase list of a step.
#include <gmix/plugin/registry.hpp>
#include <gmix/scene/component.hpp>

#include <array>
#include <csignal>
#include <memory>
#include <string>
#include <vector>

namespace gmix {

class ContactEngine;
class SceneView;
class TrajectoryReader;

/// Phases of a step, in order.
enum class Phase {
    integrate_pre,
    move_geometry,
    neighbor,
    contact_kinematics,
    contact_slots,
    assemble,
    body_forces,
    integrate_post,
    observe,
    output,
    count
};
GMIX_API const char* phase_name(Phase p);

struct RunSummary {
    std::int64_t steps = 0;
    Real t_end = 0;
    double wall_seconds = 0;
    double particle_steps_per_second = 0;
    std::int64_t rebuilds = 0;
    std::size_t max_contacts = 0;
    std::array<double, static_cast<int>(Phase::count)> phase_seconds{};
    std::int64_t first_step = 0; // > 0: the run continued from a checkpoint at this step
    bool stopped = false;        // stopped before the end (signal or stop_at): no results
    int stop_signal = 0;         // the signal that stopped it (0: stop_at)
    std::string checkpoint;      // the last checkpoint written ("" = none)
    std::string processes;       // a distributed run: ghosts, duplicated pairs, traffic ("")
};

/// Overlaps of one named phase of a run (checks.phases), measured at every step.
struct PhaseOverlap {
    std::string name;
    Real t_from = 0, t_to = 0;         // the phase's time span (s)
    std::int64_t steps = 0;            // steps of this phase that were run
    Real max_pp = 0, max_pw = 0;       // largest overlap / R*, particle pairs and walls
    std::int64_t deep_pp = 0;          // particle contacts deeper than checks.count_above
    std::vector<std::int64_t> deep_pw; // wall contacts deeper than that, per geometry
    std::string where_pp, where_pw;    // the deepest contact of each family: who, where, when
    /// How deep the phase ran, per family (0: particle pairs, 1: walls): contact-steps (one
    /// touching contact during one step), those deeper than checks.count_above and than
    /// checks.deep_above, and the sum of delta / R* over the contact-steps.
    std::array<std::int64_t, 2> contact_steps{}, steps_above{}, steps_deep{};
    std::array<Real, 2> depth_sum{};
    /// Fraction of the contact-steps (both families, f < 0: pairs and walls) above count_above
    /// (deep = false) or deep_above (deep = true); 0 when there were none.
    Real fraction_above(bool deep, int f = -1) const {
        const auto& a = deep ? steps_deep : steps_above;
        const std::int64_t n = f < 0 ? contact_steps[0] + contact_steps[1] : contact_steps[f];
        const std::int64_t k = f < 0 ? a[0] + a[1] : a[f];
        return n > 0 ? static_cast<Real>(k) / static_cast<Real>(n) : 0;
    }
    /// Contact-time-weighted mean overlap / R* (both families, f < 0); 0 without contacts.
    Real mean_depth(int f = -1) const {
        const std::int64_t n = f < 0 ? contact_steps[0] + contact_steps[1] : contact_steps[f];
        const Real s = f < 0 ? depth_sum[0] + depth_sum[1] : depth_sum[f];
        return n > 0 ? s / static_cast<Real>(n) : 0;
    }
};

struct BuildOptions {
    std::string out_dir;     // where results go ("" = no output files)
    int threads = 0;         // 0: leave OpenMP's default
    bool check_only = false; // gmix check: build and resolve, do not run
    /// Set (to the signal number) by the program's SIGINT/SIGTERM handler: the run writes a
    /// checkpoint at the end of the current step and stops.
    const volatile std::sig_atomic_t* stop_flag = nullptr;
    std::int64_t stop_at = -1; // >= 0: write a checkpoint after this step and stop
    /// Offline analysis (gmix analyze): the scene has no time:, particles: or contact: block;
    /// its particles, times and time step come from this trajectory, see Scene::analyze.
    const TrajectoryReader* offline = nullptr;
    /// Offline analysis: use only the frames at t <= this (s); the last of them ends the run.
    Real analyze_until = kInf;
};

class GMIX_API Scene {
public:
    /// Build a scene from the configuration root. Loads the config's plugins: into reg.
    static std::unique_ptr<Scene> build(Params root, PluginRegistry& reg, const BuildOptions& opt);
    ~Scene();

    /// Run the time loop to the end; writes results.h5 (if out_dir is set) and returns a summary.
    RunSummary run();
    /// Advance n steps without observers or output (tests).
    void advance(std::int64_t n);
    /// Advance n steps and time them (benchmarks): observers sample on their schedule, nothing
    /// is finished or written at the end; wall and per-phase seconds, rebuilds during the steps.
    RunSummary advance_timed(std::int64_t n);
    /// Evaluate contact and body forces at the current state (rebuilding neighbours if needed),
    /// without integrating: for tests and reference fixtures.
    void compute_forces();
    /// Offline analysis: feed every frame of the trajectory given in BuildOptions::offline to
    /// the observers on their schedule (as in the run that wrote it), then write results.h5.
    /// Throws ConfigError when an observer samples at steps the trajectory has no frame for.
    RunSummary analyze();
    /// Write the complete state (particles, contacts, engine, geometry, RNG, insertion, every
    /// component's save_state) to path, atomically. Throws Error if a component is not
    /// checkpointable or the file cannot be written (the old file then stays as it was).
    void save_checkpoint(const std::string& path) const;
    /// Continue from a checkpoint (after build, before run). Refuses one written by another
    /// gmix build or from another configuration (time.end, time.steps and checkpoint: may
    /// differ) unless force is set.
    void load_checkpoint(const std::string& path, bool force = false);
    /// Split the case over the processes of MPI_COMM_WORLD (a build with -DGMIX_MPI=ON; after
    /// build or load_checkpoint, before the first step; every process built the same scene).
    /// Each process then holds its owned particles, [0, owned_particles()) of particles(),
    /// followed by ghost copies; the owned particles follow the serial run bit for bit.
    /// Observers that do not declare their distribution are refused (ConfigError).
    /// stress_seed > 0 moves the cuts at every rebuild (tests).
    void distribute(std::uint64_t stress_seed = 0);
    /// The particles of particles() this process owns (all of them in a serial run).
    std::size_t owned_particles() const;
    /// This process's rank in a distributed run (0 in a serial one).
    int process() const;
    /// Largest overlap / R* seen so far (every step).
    Real max_overlap_ratio() const;
    /// The run's overlap record per phase (checks.phases; one phase 'run' by default) and the
    /// depth above which contacts are counted (checks.count_above, in R*).
    const std::vector<PhaseOverlap>& overlap_phases() const;
    Real overlap_count_above() const;
    /// The depth above which contact-steps count as deep (checks.deep_above, in R*).
    Real overlap_deep_above() const;

    SceneView view() const;
    /// The composition report (text, also stored in results.h5).
    std::string composition_report() const;
    /// The configuration with every default filled in.
    std::string resolved_yaml() const;

    ParticleStore& particles();
    const ParticleStore& particles() const;
    const std::vector<Species>& species() const;
    const std::vector<Geometry*>& geometries() const;
    const ContactStore& pp_contacts() const;
    const ContactStore& pw_contacts() const;
    Real time() const;
    Real dt() const;
    std::int64_t step() const;
    std::int64_t total_steps() const;
    /// Particles of the run once every insertion is done (those present plus those planned).
    std::size_t planned_particles() const;
    /// Memory the run will need (MB): the planned particles' columns plus about 12 contact
    /// candidates per particle (store row and batch columns), as the composition report says.
    double memory_estimate_mb() const;
    Vec3 gravity() const;
    /// Elastic energy stored in all contacts (J), from the contact models.
    Real contact_potential_energy() const;
    /// Number of overlapping contacts at the last force evaluation (pp, pw).
    std::pair<std::size_t, std::size_t> active_contacts() const;
    std::int64_t rebuilds() const;
    const std::string& name() const;
    /// Names of the geometries (config 'name'), in order.
    const std::vector<std::string>& geometry_names() const;
    /// Force and torque (about the origin) the particles exerted on geometry g at the last step.
    WallLoads geometry_loads(std::size_t g) const;

    struct Impl;

private:
    explicit Scene(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

/// The processes of a distributed run (gmix under mpirun, a build with -DGMIX_MPI=ON).
namespace processes {
/// True in a build with MPI.
GMIX_API bool available();
/// Start MPI once (before Scene::distribute; the tests' own main may have started it).
GMIX_API void start();
/// End MPI if start() started it.
GMIX_API void stop();
/// Take every process down with this exit code (a failure on one must not leave the others
/// waiting); exits the process in a serial build.
[[noreturn]] GMIX_API void abort(int code);
} // namespace processes

/// The read-only face of a Scene given to observers.
class GMIX_API SceneView {
public:
    explicit SceneView(const Scene& s) : s_(&s) {}
    const ParticleStore& particles() const { return s_->particles(); }
    const std::vector<Species>& species() const { return s_->species(); }
    const std::vector<Geometry*>& geometries() const { return s_->geometries(); }
    const ContactStore& pp_contacts() const { return s_->pp_contacts(); }
    const ContactStore& pw_contacts() const { return s_->pw_contacts(); }
    Real time() const { return s_->time(); }
    Real dt() const { return s_->dt(); }
    std::int64_t step() const { return s_->step(); }
    Vec3 gravity() const { return s_->gravity(); }
    Real contact_potential_energy() const { return s_->contact_potential_energy(); }
    std::pair<std::size_t, std::size_t> active_contacts() const { return s_->active_contacts(); }
    const std::vector<std::string>& geometry_names() const { return s_->geometry_names(); }
    WallLoads geometry_loads(std::size_t g) const { return s_->geometry_loads(g); }

private:
    const Scene* s_;
};

inline SceneView Scene::view() const {
    return SceneView(*this);
}

} // namespace gmix
