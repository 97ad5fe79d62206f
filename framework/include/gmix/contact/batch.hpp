#pragma once
// ContactBatch: SoA views of the overlapping contacts of one family, computed once per step by
// the kernel (contact_kinematics), then handed to each composed contact slot in order
// normal -> damping -> tangential -> rolling. Slots add to the outputs fn, ft, tr.
#include <gmix/core/types.hpp>

#include <cstddef>

namespace gmix {

/// Sub-model slots. A contact model fills one or more (a bitmask of these).
enum Slot : unsigned {
    slot_normal = 1u << 0,
    slot_damping = 1u << 1,
    slot_tangential = 1u << 2,
    slot_rolling = 1u << 3,
};

inline constexpr int kMaxHistory = 8;

struct ContactBatch {
    std::size_t n = 0; // number of overlapping contacts
    bool wall = false; // particle-geometry family: j is a geometry index
    Real dt = 0;
    // inputs, per contact k < n
    const Index* i = nullptr;        // particle index
    const Index* j = nullptr;        // particle index (pp) or geometry index (pw)
    const Index* row = nullptr;      // row in the ContactStore (history index)
    const Index* pair = nullptr;     // species pair: species_i * n_species + species_j
    const Vec3* normal = nullptr;    // unit normal from j to i
    const Real* overlap = nullptr;   // delta > 0 (m)
    const Real* rstar = nullptr;     // effective radius (m); wall: R_i
    const Real* mstar = nullptr;     // effective mass (kg); wall: m_i
    const Real* vn = nullptr;        // normal relative velocity (m/s), < 0 approaching
    const Vec3* vt = nullptr;        // tangential relative velocity at the contact point (m/s)
    const Vec3* wrel = nullptr;      // omega_i - omega_j (rad/s); null without rotation
    Real* history[kMaxHistory] = {}; // history column base pointers (row-major, width per spec)
    // outputs (zeroed by the kernel)
    Real* fn = nullptr; // normal force magnitude along +normal on i (N); may be < 0 (tensile)
    Vec3* ft = nullptr; // tangential force on i (N); -ft on j; lever from the contact point
    Vec3* tr = nullptr; // extra torque on i (N m), -tr on j (rolling); null without rotation
};

/// The particle-pair contacts of one step handed whole to a model that fuses the pipeline
/// (ContactModel::fuses_pairs): the overlap kinematics, its law and each contact's force and
/// torques in one pass, without the batch's per-contact inputs and outputs. The kernel has
/// found the touching contacts and written i, j, row, pair; the model writes the outputs of
/// entry t < n. Particle columns are x, y, z triples per particle. The kinematics must be
/// lanes::pair_kinematics and the outputs the assembly's sums of fn n + ft, so that a fused model
/// gives the bits of the batch path.
struct FusedPairs {
    std::size_t n = 0;
    Real dt = 0;
    const Index* i = nullptr;    // particle index of the contact's i
    const Index* j = nullptr;    // particle index of its j
    const Index* row = nullptr;  // row in the ContactStore (history index)
    const Index* pair = nullptr; // species pair: species_i * n_species + species_j
    const Real* x = nullptr;     // positions (m), 3 per particle
    const Real* v = nullptr;     // velocities (m/s), 3 per particle
    const Real* omega = nullptr; // angular velocities (rad/s), 3 per particle
    const Real* radius = nullptr;
    const Real* mass = nullptr;
    Real* history[kMaxHistory] = {}; // history column base pointers, as in ContactBatch
    // outputs per entry
    Real* overlap = nullptr;  // delta (m)
    Real* rstar = nullptr;    // effective radius (m)
    Vec3* force = nullptr;    // fn n + ft: the force on i (N), -force on j
    Vec3* torque_i = nullptr; // -(R_i - delta/2) n x ft + tr: the torque on i (N m)
    Vec3* torque_j = nullptr; // -(R_j - delta/2) n x ft - tr: the torque on j (N m)
};

/// Loop a per-contact law over a batch. The law is inlined: no virtual call per contact.
///   law(k) is called for k in [0, n).
template <class F>
inline void for_each_contact(const ContactBatch& b, F&& law) {
    const std::size_t n = b.n;
    for (std::size_t k = 0; k < n; ++k) law(k);
}

/// beta = ln e / sqrt(ln^2 e + pi^2) (< 0 for e < 1, 0 for e = 1).
inline Real restitution_beta(Real e) {
    const Real l = std::log(e);
    return l / std::sqrt(l * l + 9.869604401089358);
}

} // namespace gmix
