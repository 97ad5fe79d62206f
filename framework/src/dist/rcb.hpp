#pragma once
// Recursive coordinate bisection of the particles over the processes of a distributed run, by
// Zoltan (Debian's Trilinos packages): each particle weighted by 1 + its contacts, recomputed at
// full neighbour rebuilds. The cuts depend on the particles and the process count only; the
// results of a run do not depend on them (sums in id order, exact reductions). Errors are
// std::runtime_error (this library does not link the kernel; the kernel turns them into its own).
#include "comm.hpp"

#include <gmix/core/types.hpp>

#include <cstdint>
#include <vector>

struct Zoltan_Struct;

namespace gmix::dist {

struct Partition {
    std::vector<int> owner;  // per local particle (in the order given): the process that owns it
    std::vector<Aabb> boxes; // per process: the region it owns (outer sides infinite)
    int owner_of(const Vec3& x) const; // the process whose box holds x
};

class Rcb {
public:
    explicit Rcb(const Comm& c);
    ~Rcb();
    Rcb(const Rcb&) = delete;
    Rcb& operator=(const Rcb&) = delete;
    /// Partition the particles that this process holds now (ids, positions, weights > 0).
    Partition partition(const std::vector<std::int64_t>& id, const std::vector<Vec3>& x,
                        const std::vector<Real>& weight);

private:
    const Comm& comm_;
    Zoltan_Struct* zz_ = nullptr;
    // what the callbacks read during a partition
    const std::vector<std::int64_t>* id_ = nullptr;
    const std::vector<Vec3>* x_ = nullptr;
    const std::vector<Real>* w_ = nullptr;
    friend struct RcbCallbacks;
};

} // namespace gmix::dist
