// The distributed step's contact forces (mpirun -np N test_forces): each process computes, with
// the kernel's own engine and contact model, the contacts of its owned particles on its owned
// particles plus their ghost copies, and keeps the forces on the owned ones. Because a contact
// is a pure function of both particles and every particle sums its contacts in the id order of
// its partners, every owned particle's force and torque equal the serial run's bit for bit,
// whatever the decomposition. Checked on a dense, polydisperse, moving and spinning pack with
// the stirred bed's Hertz-Mindlin-rolling model, against the whole pack computed on every rank.
#include "exchange.hpp"

#include "expect.hpp"

#include <gmix/testing/harness.hpp>

#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

using namespace gmix;
using mpitest::expect;
using mpitest::failures;
using mpitest::passes;

#ifndef GMIX_TEST_REACH
#define GMIX_TEST_REACH 1 // the halo reach r + R_max + skin; 0 shows the test fails without R_max
#endif

namespace {
struct Row {
    std::int64_t id;
    double x[3], v[3], w[3];
    double r;
};
Vec3 pos(const Row& a) {
    return Vec3(a.x[0], a.x[1], a.x[2]);
}
constexpr double kDensity = 2500;

/// A LAMMPS data file (atom_style sphere) of the rows, for the file placement.
void write_data(const std::string& path, const std::vector<Row>& rows) {
    std::ofstream f(path);
    f.precision(17);
    f << "gmix test_forces\n\n" << rows.size() << " atoms\n1 atom types\n\nAtoms\n\n";
    for (const Row& a : rows)
        f << a.id << " 1 " << 2 * a.r << ' ' << kDensity << ' ' << a.x[0] << ' ' << a.x[1] << ' '
          << a.x[2] << '\n';
    f << "\nVelocities\n\n";
    for (const Row& a : rows)
        f << a.id << ' ' << a.v[0] << ' ' << a.v[1] << ' ' << a.v[2] << ' ' << a.w[0] << ' '
          << a.w[1] << ' ' << a.w[2] << '\n';
}

struct Loads {
    Vec3 f, t;
};

/// The forces and torques of the contacts of the rows (in order of id), by id.
std::map<std::int64_t, Loads> contact_loads(const std::vector<Row>& rows, const std::string& dir) {
    std::filesystem::create_directories(dir);
    const std::string data = dir + "/pack.data";
    write_data(data, rows);
    const std::string yaml = "time: {dt: 1.0e-6, steps: 1, dt_check: warn}\n"
                             "gravity: [0, 0, 0]\n"
                             "species: [{name: pp, density: 2500}]\n"
                             "particles: [{species: pp, placement: file, file: " +
                             data +
                             "}]\n"
                             "contact: {model: hertz_mindlin_rolling, stiffness_scale: 1.0e-3}\n"
                             "checks: {abort_overlap: 2.0}\n";
    testing::Harness h(yaml);
    ParticleStore& P = h.scene->particles();
    // the store holds the rows in order of id with ids 0..m-1: give them their global ids
    std::vector<Row> sorted = rows;
    std::sort(sorted.begin(), sorted.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
    for (std::size_t k = 0; k < P.size(); ++k)
        P.id[k] = sorted[static_cast<std::size_t>(P.id[k])].id;
    h.scene->compute_forces();
    std::map<std::int64_t, Loads> out;
    for (std::size_t k = 0; k < P.size(); ++k) out[P.id[k]] = {P.f[k], P.torque[k]};
    return out;
}
} // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    {
        dist::Comm comm;
        const int rank = comm.rank(), size = comm.size();
        // a random pack (sequential addition, overlaps below 0.15 r0, solid fraction ~0.3):
        // most particles touch a neighbour, and the distances to a cut vary continuously
        const double r0 = 1e-3, skin = 0.4 * r0, L[3] = {32 * r0, 24 * r0, 20 * r0};
        std::mt19937_64 g(11), d(3);
        std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
        std::vector<Row> all, mine;
        while (all.size() < 2000) {
            Row w{};
            w.r = r0 * (1 + 0.05 * u(g));
            for (int q = 0; q < 3; ++q) {
                w.x[q] = L[q] * u01(g);
                w.v[q] = 0.05 * u(g);
                w.w[q] = 20 * u(g);
            }
            bool ok = true;
            for (const Row& o : all) ok = ok && (pos(o) - pos(w)).norm() > o.r + w.r - 0.15 * r0;
            if (!ok) continue;
            w.id = 3 * static_cast<std::int64_t>(all.size()) + 7; // ids with gaps
            all.push_back(w);
            if (static_cast<int>(d() % static_cast<unsigned>(size)) == rank) mine.push_back(w);
        }
        const double rmax = 1.05 * r0;
        const std::string tmp = (std::filesystem::temp_directory_path() /
                                 ("gmix_test_forces_" + std::to_string(::getpid())))
                                    .string();
        // the serial reference, on every rank
        const auto serial = contact_loads(all, tmp + "/serial");
        // owners by recursive coordinate bisection, migration, ghosts within r + R_max + skin
        dist::Rcb rcb(comm);
        std::vector<std::int64_t> ids;
        std::vector<Vec3> x;
        std::vector<double> wt;
        for (const Row& w : mine) {
            ids.push_back(w.id);
            x.push_back(pos(w));
            wt.push_back(1.0);
        }
        const dist::Partition p = rcb.partition(ids, x, wt);
        std::vector<std::vector<int>> to(mine.size());
        for (std::size_t k = 0; k < mine.size(); ++k) to[k] = {p.owner[k]};
        const std::vector<Row> owned = dist::exchange(comm, mine, to);
        std::vector<std::vector<int>> gto(owned.size());
        for (std::size_t k = 0; k < owned.size(); ++k)
            gto[k] = dist::halo_ranks(p, pos(owned[k]), owned[k].r + GMIX_TEST_REACH * rmax + skin,
                                      rank);
        const std::vector<Row> ghosts = dist::exchange(comm, owned, gto);
        std::vector<Row> local = owned;
        local.insert(local.end(), ghosts.begin(), ghosts.end());
        const auto here = contact_loads(local, tmp + "/rank" + std::to_string(rank));
        bool equal = true, touched = false;
        for (const Row& a : owned) {
            const Loads& s = serial.at(a.id);
            const Loads& h = here.at(a.id);
            equal = equal && std::memcmp(&s, &h, sizeof(Loads)) == 0;
            touched = touched || s.f.norm() > 0;
        }
        expect(touched, "the owned particles are in contact (the test has forces to compare)",
               rank);
        expect(equal, "every owned particle's force and torque equal the serial run's, bitwise",
               rank);
        expect(comm.sum(static_cast<std::int64_t>(owned.size())) ==
                   static_cast<std::int64_t>(all.size()),
               "every particle is owned once", rank);
        const std::int64_t nghost = comm.sum(static_cast<std::int64_t>(ghosts.size()));
        std::filesystem::remove_all(tmp);
        if (rank == 0)
            std::printf("test_forces on %d ranks: %zu particles, %lld ghosts; %d passed, %d "
                        "failed\n",
                        size, all.size(), static_cast<long long>(nghost), passes, failures);
    }
    MPI_Finalize();
    return failures == 0 ? 0 : 1;
}
