#pragma once
// ContactEngine (kernel-private): cell-grid neighbour search with a Verlet skin, contact
// kinematics into SoA batches, and force/torque assembly in a fixed order.
#include <gmix/core/exact_sum.hpp>
#include <gmix/scene/component.hpp>

#include <array>
#include <vector>

namespace gmix {

/// SoA storage behind one ContactBatch (capacity = candidate count, set at rebuild).
struct BatchData {
    std::vector<Index> i, j, row, pair;
    std::vector<Vec3> normal, vt, wrel, ft, tr;
    std::vector<Real> overlap, rstar, mstar, vn, fn;
    std::vector<Vec3> fsum, ti, tj; // a fused model's outputs: force on i, torques on i and j
    std::size_t n = 0;
    void reserve(std::size_t cap, bool rotation);
    void reserve_fused(std::size_t cap);
    /// The last row, never a contact (the capacity exceeds the candidates): the zero terms that a
    /// candidate which does not touch points at in the assembly.
    std::size_t sentinel() const { return i.empty() ? 0 : i.size() - 1; }
    void zero_row(bool wall, bool fused);
    /// The first contact whose i is at least p (the batch is sorted by i).
    std::size_t first_as_i(std::size_t p) const;
    ContactBatch view(bool wall, Real dt, ContactStore& store, bool rotation);
};

// GMIX_API: not a public type; exported only so that the kernel's own tests can drive it.
class GMIX_API ContactEngine {
public:
    Real skin = 0;
    std::int64_t rebuilds = 0;

    /// True when some particle moved more than skin/2 since the last build, or a moving
    /// geometry's surface may have moved more than skin/2.
    /// 2: rebuild everything; 1: only the particle-geometry candidates; 0: nothing.
    int needs_rebuild(const ParticleStore& P, const std::vector<Geometry*>& G, Real t) const;
    void rebuild(const ParticleStore& P, const std::vector<Geometry*>& G, Real t, ContactStore& pp,
                 ContactStore& pw);
    void rebuild_walls(const ParticleStore& P, const std::vector<Geometry*>& G, Real t,
                       ContactStore& pw);
    std::int64_t wall_rebuilds = 0;

    /// Particle order by cell of the neighbour grid (z, y, x raster), for spatial sorting.
    void spatial_order(const ParticleStore& P, std::vector<Index>& order);
    int sort_every = 0;          // full rebuilds between spatial sorts (0: never)
    bool use_bounds = true;      // cull wall queries by the geometries' element bounds
    Real rebuild_fraction = 0.5; // rebuild when something moved more than this x skin
    bool fine_grid = false;      // size-aware search: cells of 2 R_min + skin, reach per particle
    /// A distributed run: the particles [0, owned) are this process's, the rest ghost copies.
    /// Pairs of two ghosts and the walls of ghosts are not candidates (no process needs them).
    std::size_t owned = static_cast<std::size_t>(-1);

    /// Overlap tests and kinematics of every candidate; fills the batches, zeroes ended history.
    void kinematics(const ParticleStore& P, const std::vector<Geometry*>& G,
                    const std::vector<int>& geom_species, int n_species, ContactStore& pp,
                    ContactStore& pw, const std::vector<ContactModel*>* fuse = nullptr, Real dt = 0,
                    const ContactModel* fused_pairs = nullptr);
    /// The models on batch entries [k0, k1) (one thread's part, right after its kinematics).
    void run_models(const std::vector<ContactModel*>& models, BatchData& B, bool wall, Real dt,
                    ContactStore& store, bool rot, std::size_t k0, std::size_t k1);
    /// Run the contact models on the batch, split into one contiguous sub-batch per thread.
    void compute_slots(const std::vector<ContactModel*>& models, ContactBatch& b);
    /// Gather slot outputs into f (and torque) per particle in a fixed order (contacts as i, as
    /// j, walls), in parallel; loads on geometries in candidate order.
    void assemble(ParticleStore& P, const std::vector<Geometry*>& G);

    BatchData pp_batch, pw_batch;
    /// The loads on the geometries of the last force computation, summed on first use.
    const std::vector<WallLoads>& loads(const ParticleStore& P, const std::vector<Geometry*>& G) {
        if (!loads_valid_) sum_loads(P, G);
        return loads_;
    }

    /// Overlaps of the last kinematics pass (every step): the largest delta / R* of each
    /// family, and the contacts that became deeper than deep_ratio during it (each contact is
    /// counted once in its lifetime: bit 2 of its touching flag remembers it), walls per
    /// geometry. Independent of the thread count (a max and integer sums).
    /// Depth of every contact-step: per family (0 pairs, 1 walls), the touching contacts, those
    /// deeper than deep_ratio and than deep_ratio2, and the sum of their delta / R* in fixed
    /// point (units of 2^-32: integer sums, so exact and independent of the thread count).
    struct OverlapStats {
        Real max_pp = 0, max_pw = 0;
        std::int64_t at_pp = -1, at_pw = -1; // batch position of the deepest contact (-1: none)
        std::int64_t deep_pp = 0;
        std::vector<std::int64_t> deep_pw; // per geometry
        std::array<std::int64_t, 2> touching{}, above1{}, above2{}, depth_sum{};
    };
    Real deep_ratio = 0.3, deep_ratio2 = 0.5;
    static constexpr Real kDepthUnit = 4294967296.0; // 2^32: depth_sum / kDepthUnit = sum of ratios
    const OverlapStats& overlap_stats() const { return ostats_; }
    /// A distributed run replaces them by their sums and maxima over the processes.
    OverlapStats& overlap_stats() { return ostats_; }
    /// The exact sums behind loads(): per geometry force x, y, z, torque x, y, z (a distributed
    /// run sums them over the processes).
    std::vector<ExactSum> load_sums(const ParticleStore& P, const std::vector<Geometry*>& G) {
        if (!loads_valid_) sum_loads(P, G);
        std::vector<ExactSum> out;
        for (const auto& L : load_sums_) out.insert(out.end(), L.begin(), L.end());
        return out;
    }

    /// Checkpoint: the positions and times of the last builds and the rebuild counters; load()
    /// rebuilds the per-particle views of the restored candidate lists.
    /// force_rebuild: no build positions, so that a continuation rebuilds at its first step
    /// (a checkpoint of a distributed run, whose contact lists hold the touching contacts only).
    void save(StateWriter& w, bool force_rebuild = false) const;
    void load(const StateReader& r, const ParticleStore& P, std::size_t n_geometries,
              const ContactStore& pp, const ContactStore& pw);

private:
    struct DepthTally;
    bool fused_ = false; // the last kinematics ran a fused model on the pairs
    std::size_t touching_pairs(const ParticleStore& P, ContactStore& pp, std::size_t c0,
                               std::size_t c1, Index* touching);
    void pair_kinematics(const ParticleStore& P, int n_species, ContactStore& pp,
                         const std::vector<ContactModel*>* fuse, Real dt, const ContactModel* fm);
    void batch_pairs(const ParticleStore& P, int n_species, ContactStore& pp, const Index* touching,
                     std::size_t m, std::size_t w, DepthTally& tl);
    void fused_pairs(const ParticleStore& P, int n_species, ContactStore& pp, Real dt,
                     const ContactModel& fm, const Index* touching, std::size_t m, std::size_t w0,
                     DepthTally& tl);
    void wall_kinematics(const ParticleStore& P, const std::vector<Geometry*>& G,
                         const std::vector<int>& geom_species, int n_species, ContactStore& pw,
                         const std::vector<ContactModel*>* fuse, Real dt);
    void merge_stats(std::size_t n_geometries);
    std::size_t partners(const ParticleStore& P, std::size_t a, std::vector<std::uint64_t>& out,
                         std::size_t used) const;
    void sort_wall_keys();
    void group_by_geometry(const ContactStore& pw);
    void assemble_pairs(std::size_t np);
    std::vector<Vec3> x_build_, x_walls_;
    Real t_build_ = 0, t_walls_ = 0;
    // scratch (kept to avoid per-step allocation)
    std::vector<std::int64_t> cell_of_;
    Vec3 lo_ = Vec3::Zero();
    Real h_ = 0, rmax_ = 0;
    std::array<std::int64_t, 3> dims_{};
    void make_grid(const ParticleStore& P);
    void bin_cells(const ParticleStore& P); // cell_of_, cell_start_, cell_items_, binned_
    std::vector<Index> cell_start_, cell_items_;
    /// Position, radius and id of the particles in cell order (cell_items_), so that the
    /// candidate search streams through memory instead of gathering by index.
    struct Binned {
        Real x, y, z, r;
        std::int64_t id;
    };
    std::vector<Binned> binned_;
    std::vector<std::size_t> run_count_; // candidates per thread of a rebuild, then offsets
    std::vector<std::uint64_t> key_;
    std::vector<Index> ki_, kj_, ke_, fill_, i2_, j2_, e2_;
    std::vector<std::uint64_t> k2_;
    std::vector<std::size_t> perm_;
    std::vector<std::vector<std::uint64_t>> tl_;      // per-thread candidate lists of a rebuild
    std::vector<std::vector<std::vector<Index>>> wl_; // per thread, per (geometry, element)
    struct WallScratch {
        std::vector<Index> idx, e;
        std::vector<Vec3> x, n, v;
        std::vector<Real> r, d;
    };
    std::vector<WallScratch> wscratch_;
    // per-particle views of the candidates (built at rebuild) and batch position per candidate
    void index_pairs(const ParticleStore& P, const ContactStore& pp);
    std::vector<Index> by_id_, bucket_; // the storage indices in id order; its scratch
    static constexpr std::uint64_t kRunEnd = 0xffffffffu; // no id: the end of a candidate run
    void index_walls(std::size_t np, const ContactStore& pw);
    std::vector<Index> istart_, jstart_, jlist_, wstart_, wlist_, m_pp_, m_pw_;
    std::vector<Index> csr_fill_; // scratch of the CSR indexes (no allocation per rebuild)
    std::vector<std::vector<Index>> jcount_; // per thread: its contacts per j, then its offsets
    std::vector<std::uint8_t> flag_;
    std::vector<Index> touch_idx_; // kinematics: the touching candidates of each chunk
    std::vector<Vec3> fi_, ti_;    // assembly: force and torque of each particle's contacts as i
    std::vector<Vec3> wg_;
    std::vector<std::size_t> cnt_;
    std::vector<std::pair<std::size_t, std::size_t>> groups_;
    std::vector<Vec3> qx_, qn_, qv_;
    std::vector<Real> qr_, qd_;
    std::vector<Index> qe_;
    std::vector<WallLoads> loads_;
    bool loads_valid_ = false;
    std::vector<std::array<ExactSum, 6>> load_sums_; // per geometry: force, torque
    void sum_loads(const ParticleStore& P, const std::vector<Geometry*>& G);
    OverlapStats ostats_;
    std::vector<OverlapStats> tstats_; // per thread
};

/// Brute-force candidate pairs (tests): all (a, b), id_a < id_b, with gap < skin.
GMIX_API std::vector<std::pair<std::int64_t, std::int64_t>>
brute_force_pairs(const ParticleStore& P, Real skin);

} // namespace gmix
