// The decomposition of a distributed run (mpirun -np N test_rcb): Zoltan's recursive coordinate
// bisection over N ranks of particles that start spread over the ranks at random. Checked:
// every particle has exactly one owner and lies in its owner's box; the boxes do not overlap
// and cover space; the weights are balanced within Zoltan's tolerance (5 %) plus one
// particle's weight; the same particles dealt the same way give the same cuts (a different
// deal may give other cuts: Zoltan's median search stops within its tolerance, and the results
// of a run do not depend on the cuts); the exact reductions give the same bits as the serial
// sum.
#include "comm.hpp"
#include "rcb.hpp"

#include "expect.hpp"

#include <mpi.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace gmix;
using mpitest::expect;
using mpitest::failures;
using mpitest::passes;

namespace {

struct Cloud {
    std::vector<std::int64_t> id;
    std::vector<Vec3> x;
    std::vector<Real> w;
};

/// n particles in a half-filled cylinder, weights 1 + contacts (2..9); the share of rank r
/// of a deal that depends on seed
Cloud deal(int n, int rank, int size, unsigned seed) {
    std::mt19937_64 g(42), d(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    Cloud c;
    for (int k = 0; k < n; ++k) {
        Vec3 x;
        do x = Vec3(u(g), 0.5 * (u(g) - 1), 2 * u(g));
        while (x.x() * x.x() + x.y() * x.y() > 1);
        const double w = 1.0 + static_cast<double>(2 + g() % 8);
        if (static_cast<int>(d() % static_cast<unsigned>(size)) != rank) continue;
        c.id.push_back(k);
        c.x.push_back(x);
        c.w.push_back(w);
    }
    return c;
}
} // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    {
        dist::Comm comm;
        const int rank = comm.rank(), size = comm.size();
        const int n = 20000;
        dist::Rcb rcb(comm);
        std::vector<std::vector<Aabb>> cuts;
        for (unsigned seed : {1u, 2u, 1u}) {
            Cloud c = deal(n, rank, size, seed);
            const dist::Partition p = rcb.partition(c.id, c.x, c.w);
            // ownership: one owner each, inside its box
            bool inside = true, valid = true;
            double mine = 0;
            std::vector<double> load(static_cast<std::size_t>(size), 0.0);
            for (std::size_t k = 0; k < c.id.size(); ++k) {
                valid = valid && p.owner[k] >= 0 && p.owner[k] < size;
                inside = inside && p.owner_of(c.x[k]) == p.owner[k];
                if (valid) load[static_cast<std::size_t>(p.owner[k])] += c.w[k];
                mine += c.w[k];
            }
            expect(valid, "every particle has an owner among the ranks", rank);
            expect(inside, "every particle lies in its owner's box (half-open boxes)", rank);
            std::vector<double> total(load.size());
            MPI_Allreduce(load.data(), total.data(), size, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
            double all = 0, most = 0;
            for (double t : total) {
                all += t;
                most = std::max(most, t);
            }
            expect(most <= 1.05 * all / size + 10.0,
                   "the heaviest rank carries at most 5 % above the mean (+ one particle)", rank);
            // the boxes tile space: every probe point has exactly one owner
            std::mt19937_64 g(7);
            std::uniform_real_distribution<double> u(-3, 3);
            bool tiled = true;
            for (int k = 0; k < 2000; ++k) {
                const Vec3 q(u(g), u(g), u(g));
                int hits = 0;
                for (const Aabb& b : p.boxes)
                    hits += (q.array() >= b.lo.array()).all() && (q.array() < b.hi.array()).all();
                tiled = tiled && hits == 1;
            }
            expect(tiled, "the boxes tile space (one owner per point)", rank);
            cuts.push_back(p.boxes);
            // exact reductions: the same bits as one process summing every weight in id order
            ExactSum s;
            for (double w : c.w) s.add(w * 1e-3);
            const double got = comm.sum(s);
            Cloud everything = deal(n, 0, 1, seed);
            ExactSum ref;
            for (double w : everything.w) ref.add(w * 1e-3);
            expect(got == ref.value(), "the exact sum over ranks equals the serial one", rank);
            expect(comm.sum(static_cast<std::int64_t>(c.id.size())) == n,
                   "the integer sum counts every particle once", rank);
        }
        bool same = cuts[0].size() == cuts[2].size();
        for (std::size_t r = 0; same && r < cuts[0].size(); ++r)
            same = cuts[0][r].lo == cuts[2][r].lo && cuts[0][r].hi == cuts[2][r].hi;
        expect(same, "the same deal gives the same cuts", rank);
        if (rank == 0)
            std::printf("test_rcb on %d ranks: %d passed, %d failed\n", size, passes, failures);
    }
    MPI_Finalize();
    return failures == 0 ? 0 : 1;
}
