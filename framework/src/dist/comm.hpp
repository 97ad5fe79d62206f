#pragma once
// The kernel's view of the processes of a distributed run (built with -DGMIX_MPI=ON): rank,
// size and the reductions whose results do not depend on the number of processes or on how the
// particles are split over them (integer sums and maxima, exact floating-point sums).
#include <gmix/core/exact_sum.hpp>
#include <gmix/core/types.hpp>

#include <mpi.h>

#include <cstdint>
#include <vector>

namespace gmix::dist {

class Comm {
public:
    explicit Comm(MPI_Comm c = MPI_COMM_WORLD) : comm_(c) {
        MPI_Comm_rank(comm_, &rank_);
        MPI_Comm_size(comm_, &size_);
    }
    int rank() const { return rank_; }
    int size() const { return size_; }
    MPI_Comm native() const { return comm_; }

    std::int64_t sum(std::int64_t v) const {
        std::int64_t r = 0;
        MPI_Allreduce(&v, &r, 1, MPI_INT64_T, MPI_SUM, comm_);
        return r;
    }
    std::int64_t max(std::int64_t v) const {
        std::int64_t r = 0;
        MPI_Allreduce(&v, &r, 1, MPI_INT64_T, MPI_MAX, comm_);
        return r;
    }
    Real max(Real v) const {
        Real r = 0;
        MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MAX, comm_);
        return r;
    }
    /// The exact sum of every process's share: the same bits for any split of the terms.
    Real sum(const ExactSum& s) const { return ExactSum::from_limbs(sum_limbs(s.limbs())).value(); }
    /// Every process's exact-sum digits, summed (as integers: exact).
    template <class L>
    L sum_limbs(const L& l) const {
        L r = l;
        MPI_Allreduce(l.data(), r.data(), static_cast<int>(l.size()), MPI_INT64_T, MPI_SUM, comm_);
        return r;
    }
    /// The box around every process's box (min and max are exact).
    Aabb bounds(const Aabb& b) const {
        double lo[3] = {b.lo.x(), b.lo.y(), b.lo.z()}, hi[3] = {-b.hi.x(), -b.hi.y(), -b.hi.z()};
        double glo[3], ghi[3];
        MPI_Allreduce(lo, glo, 3, MPI_DOUBLE, MPI_MIN, comm_);
        MPI_Allreduce(hi, ghi, 3, MPI_DOUBLE, MPI_MIN, comm_);
        Aabb r;
        r.lo = Vec3(glo[0], glo[1], glo[2]);
        r.hi = Vec3(-ghi[0], -ghi[1], -ghi[2]);
        return r;
    }

private:
    MPI_Comm comm_;
    int rank_ = 0, size_ = 1;
};

} // namespace gmix::dist
