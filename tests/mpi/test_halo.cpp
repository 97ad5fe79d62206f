// Migration and ghost copies of a distributed run (mpirun -np N test_halo): particles dealt at
// random over the ranks are moved to their owners (recursive coordinate bisection), then each
// rank receives ghost copies of the particles within reach of its box. Checked against every
// particle gathered on every rank: none lost or duplicated, each owned one inside its owner's
// box, and for every owned particle every partner within r_a + r_b + skin (the neighbour
// search's cutoff) is present on its rank, owned or as a bitwise exact ghost.
#include "exchange.hpp"

#include "expect.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

using namespace gmix;
using mpitest::expect;
using mpitest::failures;
using mpitest::passes;

namespace {
struct Row {
    std::int64_t id;
    double x[3];
    double r;
};
Vec3 pos(const Row& w) {
    return Vec3(w.x[0], w.x[1], w.x[2]);
}
} // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    {
        dist::Comm comm;
        const int rank = comm.rank(), size = comm.size();
        const int n = 12000;
        const double r0 = 0.01, skin = 0.005;
        // a dense slab: radii 0.5..1.5 r0, dealt at random
        std::mt19937_64 g(5), d(9);
        std::uniform_real_distribution<double> u(0, 1);
        std::vector<Row> all, mine;
        for (int k = 0; k < n; ++k) {
            Row w{k, {0.6 * u(g), 0.3 * u(g), 0.4 * u(g)}, r0 * (0.5 + u(g))};
            all.push_back(w);
            if (static_cast<int>(d() % static_cast<unsigned>(size)) == rank) mine.push_back(w);
        }
        const double rmax = 1.5 * r0;
        // partition and migrate
        dist::Rcb rcb(comm);
        std::vector<std::int64_t> id;
        std::vector<Vec3> x;
        std::vector<double> wt;
        for (const Row& w : mine) {
            id.push_back(w.id);
            x.push_back(pos(w));
            wt.push_back(1.0);
        }
        const dist::Partition p = rcb.partition(id, x, wt);
        std::vector<std::vector<int>> to(mine.size());
        for (std::size_t k = 0; k < mine.size(); ++k) to[k] = {p.owner[k]};
        const std::vector<Row> owned = dist::exchange(comm, mine, to);
        bool inside = true;
        for (const Row& w : owned) inside = inside && p.owner_of(pos(w)) == rank;
        expect(inside, "every migrated particle lies in its new owner's box", rank);
        expect(comm.sum(static_cast<std::int64_t>(owned.size())) == n,
               "migration keeps every particle once", rank);
        // ghosts: to every other rank whose box is within r + rmax + skin
        std::vector<std::vector<int>> gto(owned.size());
        for (std::size_t k = 0; k < owned.size(); ++k)
            gto[k] = dist::halo_ranks(p, pos(owned[k]), owned[k].r + rmax + skin, rank);
        const std::vector<Row> ghosts = dist::exchange(comm, owned, gto);
        std::map<std::int64_t, Row> local;
        for (const Row& w : owned) local[w.id] = w;
        bool unique = true;
        for (const Row& w : ghosts) unique = unique && local.emplace(w.id, w).second;
        expect(unique, "no ghost duplicates an owned particle or another ghost", rank);
        // every partner of every owned particle is here, an exact copy
        bool complete = true, exact = true;
        for (const Row& a : owned)
            for (const Row& b : all) {
                if (b.id == a.id) continue;
                if ((pos(a) - pos(b)).norm() >= a.r + b.r + skin) continue;
                auto it = local.find(b.id);
                complete = complete && it != local.end();
                if (it != local.end())
                    exact = exact && std::memcmp(&it->second, &b, sizeof(Row)) == 0;
            }
        expect(complete, "every partner within the cutoff of an owned particle is present", rank);
        expect(exact, "ghosts are bitwise copies", rank);
        const std::int64_t nghost = comm.sum(static_cast<std::int64_t>(ghosts.size()));
        if (rank == 0)
            std::printf("test_halo on %d ranks: %lld ghosts for %d particles; %d passed, %d "
                        "failed\n",
                        size, static_cast<long long>(nghost), n, passes, failures);
    }
    MPI_Finalize();
    return failures == 0 ? 0 : 1;
}
