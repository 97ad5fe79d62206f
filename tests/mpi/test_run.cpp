// The distributed step (mpirun -np N test_run): a stirred bed (the analytic agitator turning in a
// settling, polydisperse bed with Hertz-Mindlin-rolling contacts, walls included) run over N
// processes with Scene::distribute gives, at the end, every particle's position, velocity and
// spin bit for bit as the serial run does. Once with the cuts where the bisection puts them and
// once with random weights at every rebuild, so that the cuts move and particles and their
// contact history (tangential and rolling springs, wall contacts) migrate at every rebuild.
#include "expect.hpp"

#include <gmix/testing/harness.hpp>

#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace gmix;
using mpitest::expect;
using mpitest::failures;
using mpitest::passes;

namespace {
struct Row {
    std::int64_t id;
    double x[3], v[3], w[3];
};

const char* kBed = R"(
name: mpi_bed
seed: 5
time: {dt: 2.0e-5, steps: 1}
gravity: [0, -30.0, 0]
species: [{name: pp, density: 640}]
particles:
  - {species: pp, count: 2500, radius: {uniform: [0.00145, 0.00175]}, placement: random,
     velocity_spread: 0.05,
     region: {min: [-0.048, -0.048, 0.001], max: [0.048, 0.0, 0.06], cylinder_radius: 0.048}}
contact:
  - {model: hertz, E: 1.325e9, nu: 0.25, moduli_mode: material_E_nu, stiffness_scale: 1.0e-3, restitution: 0.5}
  - {model: mindlin, mu_s: 0.8}
  - {model: rolling, mu_r: 0.4}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.05, z_min: 0.0, z_max: 0.062}
  - model: hsbr_agitator
    name: agitator
    rpm: 120
    shaft_diameter: 0.012
    length: 0.062
    vessel_radius: 0.05
    gap_check: off
    blades:
      - {angle_deg: 200, z: [0.02, 0.035], r_in: 0.005, r_out: 0.046, thickness: 0.003}
      - {angle_deg: 300, z: [0.02, 0.035], r_in: 0.005, r_out: 0.046, thickness: 0.003}
neighbor: {skin: 0.0006}
checks: {warn_overlap: 1.0, abort_overlap: 3.0}
)";

std::vector<Row> rows(const ParticleStore& P, std::size_t n) {
    std::vector<Row> out(n);
    for (std::size_t k = 0; k < n; ++k) {
        out[k].id = P.id[k];
        for (int q = 0; q < 3; ++q) {
            out[k].x[q] = P.x[k][q];
            out[k].v[q] = P.v[k][q];
            out[k].w[q] = P.omega[k][q];
        }
    }
    return out;
}

/// Every process's rows, on every process, in id order.
std::vector<Row> gather(const std::vector<Row>& mine, int size) {
    const int bytes = static_cast<int>(mine.size() * sizeof(Row));
    std::vector<int> count(static_cast<std::size_t>(size)), disp(static_cast<std::size_t>(size));
    MPI_Allgather(&bytes, 1, MPI_INT, count.data(), 1, MPI_INT, MPI_COMM_WORLD);
    int total = 0;
    for (int q = 0; q < size; ++q) {
        disp[static_cast<std::size_t>(q)] = total;
        total += count[static_cast<std::size_t>(q)];
    }
    std::vector<Row> all(static_cast<std::size_t>(total) / sizeof(Row));
    MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, all.data(), count.data(), disp.data(), MPI_BYTE,
                   MPI_COMM_WORLD);
    std::sort(all.begin(), all.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
    return all;
}

bool same(const std::vector<Row>& a, const std::vector<Row>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Row)) == 0;
}
} // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const std::int64_t steps = 2500;
    try {
        // the serial run, on rank 0, then given to every rank
        std::vector<Row> serial;
        std::int64_t serial_rebuilds = 0;
        bool touching = true; // the bed has contacts with history, pairs and walls (rank 0)
        if (rank == 0) {
            testing::Harness h(kBed);
            h.scene->advance(steps);
            serial = rows(h.particles(), h.particles().size());
            serial_rebuilds = h.scene->rebuilds();
            const auto [cpp, cpw] = h.scene->active_contacts();
            touching = cpp > 1000 && cpw > 100;
            std::printf("serial: %zu pair and %zu wall contacts touching at the end\n", cpp, cpw);
        }
        serial = gather(serial, size);
        MPI_Bcast(&serial_rebuilds, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
        expect(touching, "the settling bed has pair and wall contacts", rank);
        expect(serial.size() == 2500 && serial_rebuilds >= 5,
               "the serial run has its particles and rebuilds (" + std::to_string(serial_rebuilds) +
                   ")",
               rank);
        for (std::uint64_t stress : {std::uint64_t{0}, std::uint64_t{17}}) {
            testing::Harness h(kBed);
            h.scene->distribute(stress);
            h.scene->advance(steps);
            const std::size_t own = h.scene->owned_particles();
            const std::vector<Row> all = gather(rows(h.particles(), own), size);
            const std::string how = stress ? " (cuts moved at every rebuild)" : "";
            expect(all.size() == serial.size(), "every particle is owned once" + how, rank);
            expect(same(all, serial),
                   "positions, velocities and spins equal the serial run's, bitwise" + how, rank);
            std::int64_t rb = h.scene->rebuilds();
            expect(rb == serial_rebuilds, "the processes rebuild when the serial run does" + how,
                   rank);
            std::int64_t ghosts = static_cast<std::int64_t>(h.particles().size() - own), sum = 0;
            MPI_Allreduce(&ghosts, &sum, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
            if (rank == 0)
                std::printf("test_run%s on %d ranks: %lld ghosts at the end\n", how.c_str(), size,
                            static_cast<long long>(sum));
        }
    } catch (const std::exception& e) {
        std::printf("FAILED (rank %d): %s\n", rank, e.what());
        std::fflush(stdout);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    if (rank == 0)
        std::printf("test_run on %d ranks: %d passed, %d failed\n", size, passes, failures);
    MPI_Finalize();
    return failures == 0 ? 0 : 1;
}
