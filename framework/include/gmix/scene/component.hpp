#pragma once
// The five plugin kinds and what they declare. One virtual call per batch, never per contact.
#include <gmix/config/params.hpp>
#include <gmix/contact/batch.hpp>
#include <gmix/core/exact_sum.hpp>
#include <gmix/core/mesh.hpp>
#include <gmix/data/contact_store.hpp>
#include <gmix/data/particle_store.hpp>
#include <gmix/io/state.hpp>
#include <gmix/io/state_fields.hpp>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace gmix {

class SceneView;
class ResultSink;

enum class Kind { contact = 1, geometry = 2, integrator = 3, observer = 4, source = 5, reader = 6 };
GMIX_API const char* kind_name(Kind k);

/// What a component needs; resolve() merges these and allocates exactly that.
struct GMIX_API Requirements {
    bool rotation = false;            // omega, torque, inertia columns
    std::vector<HistorySpec> history; // per-contact history (both families)
    struct Column {
        std::string name;
        ColumnType type;
        std::int64_t fill = 0; // an integer column's value for new particles
    };
    std::vector<Column> columns; // extra per-particle columns
    bool contact_energy = false; // contact models asked for their stored energy
    /// Per species-pair tables a contact model publishes at bind (e.g. "Gstar") and the ones it
    /// reads from another composed model. resolve() checks every need has a provider.
    std::vector<std::string> provides, needs;

    void need_rotation() { rotation = true; }
    void add_history(const std::string& name, int width) { history.push_back({name, width, {}}); }
    void add_column(const std::string& name, ColumnType t, std::int64_t fill = 0) {
        columns.push_back({name, t, fill});
    }
    void provide_pair_table(const std::string& name) { provides.push_back(name); }
    void need_pair_table(const std::string& name) { needs.push_back(name); }
};

struct Species {
    std::string name;
    Real density = 0; // kg/m^3
};

class Geometry;

/// Handed to bind(): the resolved scene data a component may keep pointers into.
struct GMIX_API BindContext {
    ParticleStore* particles = nullptr;
    const std::vector<Species>* species = nullptr;
    const std::vector<Geometry*>* geometries = nullptr;
    const std::vector<int>* geometry_species = nullptr; // species index of each geometry
    const std::vector<HistorySpec>* history = nullptr;
    Real dt = 0;
    Real t_end = 0;
    Vec3 gravity{0, 0, 0};
    std::string out_dir;
    /// Named per species-pair tables (n_species^2 entries, index species_i * n + species_j),
    /// published by one contact model and read by others; contact models bind in slot order.
    std::map<std::string, std::vector<Real>>* pair_tables = nullptr;
    /// Every particle that will exist in the run (placed now or inserted later): radius and
    /// species; and the smallest radius each species can have (e.g. the PSD lower bound).
    const std::vector<Real>* planned_radius = nullptr;
    const std::vector<int>* planned_species = nullptr;
    const std::vector<Real>* species_r_min = nullptr;
    /// Names of the geometries (config 'name', in order) and of the observers with their
    /// models (in config order); self_observer: the index of the observer being bound (-1
    /// for other components). For cross-references checked before the run starts.
    const std::vector<std::string>* geometry_names = nullptr;
    const std::vector<std::pair<std::string, std::string>>* observers = nullptr;
    int self_observer = -1;
    /// The labelling time of the scene's first labeller (gmix::Labeller, s), the default of
    /// every observer that measures from a labelling time (t_label); NaN without a labeller.
    Real label_time = NAN;
    /// The integer columns the scene's labellers set (e.g. label_axial, label_radial).
    const std::vector<std::string>* label_columns = nullptr;
    void publish_pair_table(const std::string& name, std::vector<Real> table) const;
    const std::vector<Real>& pair_table(const std::string& name) const;
    /// Index of a declared history column (throws if it was not declared).
    int history_id(const std::string& name) const;
    /// Species index by name, or -1.
    int species_id(const std::string& name) const;
    std::size_t n_species() const { return species->size(); }
};

/// What a contact model reports to the time-step advisor.
struct TimeScales {
    Real rayleigh = kInf;   // Rayleigh time of the smallest particle (s); inf: not defined
    Real collision = kInf;  // shortest collision duration at the reference speed (s)
    Real overlap_ratio = 0; // peak overlap / R* of that collision at the reference speed
    /// Angular frequency of the fastest coupled tangential-rolling-rotation mode at the peak
    /// overlap of that collision (rad/s; 0: none). The advisor checks omega dt against the
    /// stability limit 2 of the velocity-Verlet scheme.
    Real coupled_omega = 0;
    std::string detail; // one line for the start-up report
    /// A model that has no time scale says why (e.g. "a tangential law: the normal law's
    /// coupled-mode check covers it"); a model that reports none and gives no reason is an error
    /// at gmix check, so a forgotten time_scales() cannot silently disable the time-step check.
    std::string none_because;
    bool defined() const { return rayleigh < kInf || collision < kInf || coupled_omega > 0; }
    static TimeScales none(std::string why) {
        TimeScales t;
        t.none_because = std::move(why);
        return t;
    }
};

class GMIX_API Component {
public:
    virtual ~Component();
    virtual void declare(Requirements&) const {}
    virtual void bind(const BindContext&) {}
    /// Shown in the composition report (e.g. the mixed pair table).
    virtual std::string report() const { return {}; }
    /// Checkpoints. save_state writes everything that changes during the run (what bind() and
    /// the constructor set up is rebuilt from the config), load_state reads it back after
    /// bind() so that the run continues bitwise exactly. Contact models are stateless by
    /// contract (history lives in the contact store); geometries and integrators with motion
    /// or random state override both.
    virtual void save_state(StateWriter&) const {}
    virtual void load_state(const StateReader&) {}
    /// False: this component does not save its state, and the kernel refuses to checkpoint a
    /// scene that composes it (observers default to false until they implement save_state).
    virtual bool checkpointable() const { return true; }
};

class GMIX_API ContactModel : public Component {
public:
    ~ContactModel() override;
    /// Bitmask of Slot values this model fills with its configuration: a subset of the static
    /// kSlots every contact model type declares (GMIX_CONTACT registers kSlots).
    virtual unsigned slots() const = 0;
    /// Adds this model's slots to the batch outputs. Const: the kernel may call it on disjoint
    /// sub-batches concurrently; per-contact state lives in the history columns.
    virtual void compute(ContactBatch&) const = 0;
    /// Elastic energy stored in the batch's contacts (J). Only called when an observer asks.
    virtual Real potential_energy(const ContactBatch&) const { return 0; }
    /// The same energy added exactly to acc, over the contacts k with count[k] != 0 (count
    /// null: every contact): what a distributed run sums over its processes, each pair once.
    /// Models built on the law template (gmix/contact/law.hpp) have it; others add
    /// potential_energy() of the whole batch and are refused in distributed runs that observe
    /// the energy (exact_energy() false).
    virtual void add_potential_energy(const ContactBatch& b, const std::uint8_t* count,
                                      ExactSum& acc) const {
        if (!count) acc.add(potential_energy(b));
    }
    virtual bool exact_energy() const { return false; }
    /// Time scales of the bound particles for the time-step advisor (after bind); a model
    /// without any returns TimeScales::none("why").
    virtual TimeScales time_scales(Real v_ref) const = 0;
    /// True when this model can run the particle-pair pipeline fused (compute_pairs) and is the
    /// only contact model of the scene; particle-geometry contacts still go through compute().
    virtual bool fuses_pairs() const { return false; }
    /// The fused pass over touching pairs [0, n) (called concurrently on disjoint ranges).
    virtual void compute_pairs(FusedPairs&) const {}
    /// The instruction set the fused pass runs on (e.g. "AVX3"), for the report and results.
    virtual std::string pairs_target() const { return {}; }
};

/// Spheres queried against one geometry: entry k is particle x[k], radius[k], element[k].
struct SphereBatch {
    std::size_t n = 0;
    const Vec3* x = nullptr;
    const Real* radius = nullptr;
    const Index* element = nullptr;
    /// Per-contact memory a geometry may keep while the contact lasts (e.g. the side of a thin
    /// wall the sphere came from): the geometry owns bits 4-7 (mask kGeometryMemoryBits); the
    /// kernel zeroes the byte when the contact ends and keeps it across rebuilds, sorting and
    /// checkpoints. Null when there is no contact to remember (candidate searches, analysis).
    std::uint8_t* memory = nullptr;
    /// Only distances below radius[k] + margin matter: a geometry may report any distance of at
    /// least radius[k] + margin for an entry farther away (a mesh then stops searching early).
    /// The kernel sets the skin for candidate searches and 0 for the contacts of a step.
    Real margin = kInf;
};
inline constexpr std::uint8_t kGeometryMemoryBits = 0xf0;
/// Per entry: distance from the sphere centre to the element's surface (signed: negative behind a
/// half-space), unit normal from the surface towards the centre, and the velocity of the wall
/// material at the contact point.
struct SurfaceHits {
    Real* distance = nullptr;
    Vec3* normal = nullptr;
    Vec3* velocity = nullptr;
};
/// Loads the particles exert on one geometry during a step: force and torque about the origin.
struct WallLoads {
    Vec3 force{0, 0, 0};
    Vec3 torque{0, 0, 0};
};

class GMIX_API Geometry : public Component {
public:
    ~Geometry() override;
    virtual Aabb bounds(Real t) const = 0;
    /// Number of primitives; each gives at most one contact per particle.
    virtual int elements() const = 0;
    virtual std::string element_name(int e) const { return std::to_string(e); }
    virtual void query(const SphereBatch&, SurfaceHits&) const = 0;
    /// Prescribed motion to time t + dt.
    virtual void advance(Real /*t*/, Real /*dt*/) {}
    /// true: accept_loads is called every step with the force and torque the particles exert
    /// on this geometry (exact sums over its contacts, a cost per step); false (the default): the
    /// loads are summed only when an observer asks for them (SceneView::geometry_loads).
    virtual bool wants_loads() const { return false; }
    virtual void accept_loads(const WallLoads&) {}
    /// Optional bounding box of element e at the current time (world frame): the kernel then
    /// queries only particles within R + skin of it when it collects wall candidates.
    virtual bool element_bounds(int e, Aabb& box) const {
        (void)e;
        (void)box;
        return false;
    }
    /// Fastest speed of any surface point (m/s): for the time-step and speed checks.
    virtual Real max_surface_speed() const { return 0; }
    /// Angular velocity of the wall material (rad/s), for rolling resistance against walls.
    virtual Vec3 angular_velocity() const { return Vec3::Zero(); }
    /// A point on the rotation axis at the current time (m): power_draw takes the torque about
    /// it (the loads' torque is about the origin).
    virtual Vec3 rotation_center() const { return Vec3::Zero(); }
    /// Velocity of the body's translation (m/s), for the power a translating wall takes.
    virtual Vec3 translation_velocity() const { return Vec3::Zero(); }
    /// Optional triangles of the surfaces at the current time (for pictures and trajectory
    /// files; the triangle list must not change during a run, only the vertices move).
    virtual bool surface_mesh(Mesh& m) const {
        (void)m;
        return false;
    }
};

class GMIX_API Integrator : public Component {
public:
    ~Integrator() override;
    /// Half kick with the previous forces, then drift.
    virtual void pre(ParticleStore&, Real dt) = 0;
    /// Second half kick with the new forces.
    virtual void post(ParticleStore&, Real dt) = 0;
};

struct Schedule {
    std::int64_t every_steps = 0; // 0: use every_time
    Real every_time = 0;          // s; 0 and every_steps 0: every step
    bool at_start = true;         // sample the initial state
    bool at_end = true;           // sample the final state
    /// The observer measures from this time on (t_label, average_from; s). A run that ends at or
    /// before it is an error at gmix check naming from_key.
    Real from = 0;
    const char* from_key = "t_label";
};

struct StepInfo {
    std::int64_t step = 0;
    std::int64_t total_steps = 0;
    Real t = 0;
    Real dt = 0;
    Real t_end = 0;
    double wall_seconds = 0;     // since the time loop started
    std::int64_t first_step = 0; // the step the time loop started at (> 0 after a restart)
};

/// Reads the common schedule keys of an observer: every (steps) or interval (s).
GMIX_API Schedule parse_schedule(Params& p, std::int64_t default_every);

/// Another observer whose results an observer reads in finish() (ResultSink::read...).
struct ObserverInput {
    std::string key;                 // the config key that names it (for the error message)
    std::string name;                // the observer's name
    std::vector<std::string> models; // the models it may be
    bool in_list = false;            // the key holds a list of names
};

class GMIX_API Observer : public Component {
public:
    ~Observer() override;
    virtual Schedule schedule() const = 0;
    virtual void sample(const SceneView&, const StepInfo&) = 0;
    virtual void finish(ResultSink&) = 0;
    bool checkpointable() const override { return false; }
    /// The observers whose results this one reads in finish(). The kernel checks before the
    /// run that each exists, is of one of the models given and is listed before this one (the
    /// observers finish in config order), naming the key and the fix otherwise.
    virtual std::vector<ObserverInput> inputs() const { return {}; }
    /// How it runs when a case is split over processes (Scene::distribute). gathered: on the
    /// first process only, over every particle gathered there in id order (it reads the scene
    /// through the SceneView it is given, sets no column but a labeller's label_columns(), and
    /// its results do not depend on the storage order: then they equal the serial run's);
    /// finish() runs there too. undeclared (the default): a distributed run refuses it.
    enum class Distribution { undeclared, gathered };
    virtual Distribution distribution() const { return Distribution::undeclared; }
};

/// A post-processing observer: it samples nothing and works at the end of the run on the
/// results of the observers it declares in inputs() (a model fitted to another observer's
/// curve, say). It has no state of its own, so it does not stop a checkpoint.
class GMIX_API PostProcessor : public Observer {
public:
    explicit PostProcessor(Params& p) : where_(p.where()) {}
    ~PostProcessor() override;
    Schedule schedule() const final;
    void sample(const SceneView&, const StepInfo&) final {}
    bool checkpointable() const override { return true; }
    std::vector<ObserverInput> inputs() const override = 0;
    /// It reads other observers' results only, on the first process.
    Distribution distribution() const override { return Distribution::gathered; }
    /// Where its config entry is (file:line:column), for messages.
    const std::string& where() const { return where_; }

private:
    std::string where_;
};

/// An observer that labels the particles: it declares integer columns (Requirements::add_column)
/// and sets them at label_time() for the other observers to read (lacey's label_source column,
/// the trajectory's labels). The kernel samples every labeller before the other observers at a
/// step, so a label set at a step is seen by all of them at that step; the first labeller's
/// time is BindContext::label_time, so that the labelling time is given once.
class GMIX_API Labeller : public Observer {
public:
    ~Labeller() override;
    /// When the labels are set (s): at the first sample at or after this time.
    virtual Real label_time() const = 0;
    /// The columns it sets (declared in declare()).
    virtual std::vector<std::string> label_columns() const = 0;
};

/// The labelling time an observer measures from (its t_label key): the value given, else the
/// scene's labeller's (BindContext::label_time), else 0. Read it in the constructor and resolve
/// it in bind(), before the kernel asks for the schedule.
struct LabelTime {
    Real value = 0;
    bool given = false;
    void read(Params& p, const std::string& doc, const char* key = "t_label") {
        if (auto v = p.maybe<Real>(key, ge(0),
                                   doc + "; default: the time of the scene's labeller "
                                         "(mixing_labels), else 0")) {
            value = *v;
            given = true;
        }
    }
    void bind(const BindContext& ctx) {
        if (!given && std::isfinite(ctx.label_time)) value = ctx.label_time;
    }
};

/// What a particle source is handed when it plans, places and inserts.
struct GMIX_API SourceContext {
    int species = -1; // index of the group's species (its 'species:' key)
    std::string species_name;
    Real density = 0; // kg/m^3
    const std::vector<Geometry*>* geometries = nullptr;
    /// The scene's random engine: sources draw from it in config order, so a run is reproducible
    /// from its seed.
    std::mt19937_64* rng = nullptr;
    Vec3 gravity{0, 0, 0};
    /// Given positions may overlap a wall by at most this many radii (checks.abort_overlap).
    Real abort_overlap = 0.5;
    /// Call with the number of particles a key asks for (how: e.g. "count") before drawing any:
    /// fails at p when the run would exceed the particle ceiling or the memory available here.
    std::function<void(const Params& p, double n, const std::string& how)> reserve;
};

/// A particle source: one entry of the particles: list, selected by its placement: key. It plans
/// every particle it will create before the run (so the time-step advisor and the neighbour
/// search see the planned radii), places those present at t = 0, and may insert more later.
class GMIX_API Source : public Component {
public:
    ~Source() override;
    /// At build, in config order and before any particle is placed: read files, draw the sizes.
    virtual void plan(const SourceContext&) = 0;
    /// Every particle this source creates in the run (placed and inserted), in creation order.
    virtual const std::vector<Real>& planned_radius() const = 0;
    /// Smallest radius it can create (e.g. the lower bound of a size distribution); by default
    /// the smallest planned radius.
    virtual Real min_radius() const;
    /// At build, after every earlier source placed its own: append the particles present at t = 0
    /// (ids are their index in the store).
    virtual void place_initial(ParticleStore&, const SourceContext&) = 0;
    /// Time of the next insertion (s); kInf when nothing is pending.
    virtual Real next_time() const { return kInf; }
    /// Append the particles due at time t (called when t reaches next_time()); returns how many.
    virtual std::size_t insert(Real t, ParticleStore&, const SourceContext&) {
        (void)t;
        return 0;
    }
};

/// The checkpoint overrides of a component whose state is one declarative field list (see
/// gmix/io/state_fields.hpp): Self declares
///   template <class S, class IO> static void state_fields(S& s, IO& io) { io("t", s.t_); ... }
/// and derives from CheckpointFields<Self> (an observer) or CheckpointFields<Self, Base> (Base
/// being any component class, whose constructors it inherits).
template <class Self, class Base = Observer>
class CheckpointFields : public Base {
public:
    using Base::Base;
    bool checkpointable() const override { return true; }
    void save_state(StateWriter& w) const override {
        StateSaver io(w);
        Self::state_fields(static_cast<const Self&>(*this), io);
    }
    void load_state(const StateReader& r) override {
        StateLoader io(r);
        Self::state_fields(static_cast<Self&>(*this), io);
    }
};

} // namespace gmix
