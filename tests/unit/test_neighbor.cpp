// Neighbour search equals brute force on random polydisperse sets (radius ratio 5), through
// periodic rebuilds with particles moving past the skin; wall candidates equal brute force.
#include <doctest/doctest.h>
#include <gmix/scene/component.hpp>

#include "engine.hpp"

#include <algorithm>
#include <random>

using namespace gmix;

namespace {
std::vector<std::pair<std::int64_t, std::int64_t>> engine_pairs(const ParticleStore& P,
                                                                const ContactStore& s) {
    std::vector<std::pair<std::int64_t, std::int64_t>> out;
    for (std::size_t c = 0; c < s.size(); ++c)
        out.push_back(
            {P.id[static_cast<std::size_t>(s.i[c])], P.id[static_cast<std::size_t>(s.j[c])]});
    std::sort(out.begin(), out.end());
    return out;
}

struct Slab final : Geometry { // half-space y >= 0 plus one at x <= 1
    Aabb bounds(Real) const override { return {}; }
    int elements() const override { return 2; }
    void query(const SphereBatch& s, SurfaceHits& h) const override {
        for (std::size_t k = 0; k < s.n; ++k) {
            if (s.element[k] == 0) {
                h.distance[k] = s.x[k].y();
                h.normal[k] = Vec3(0, 1, 0);
            } else {
                h.distance[k] = 1.0 - s.x[k].x();
                h.normal[k] = Vec3(-1, 0, 0);
            }
            h.velocity[k].setZero();
        }
    }
};
} // namespace

TEST_CASE("cell grid equals brute force, radius ratio 5, with motion and rebuilds") {
    // 1500 particles: the serial paths; 6000 (above the kernel's parallel threshold): the grid,
    // the candidate lists, the history carry-over and the per-particle indexes in parallel
    struct Case {
        bool fine;
        std::size_t n;
    };
    for (const Case& k : {Case{false, 1500}, Case{true, 1500}, Case{false, 6000}}) {
        const bool fine = k.fine; // plain variables: clang captures no structured binding
        const std::size_t n = k.n;
        INFO("grid " << (fine ? "fine" : "plain") << ", " << n << " particles");
        std::mt19937_64 rng(42);
        std::uniform_real_distribution<Real> ux(0.0, 1.0), ur(0.004, 0.02), dv(-1.0, 1.0);
        ParticleStore P;
        P.resize(n);
        for (std::size_t a = 0; a < n; ++a) {
            // ids deliberately not equal to indices
            P.id[a] = static_cast<std::int64_t>(3 * (n - a) + 7);
            P.x[a] = Vec3(ux(rng), ux(rng), 0.3 * ux(rng));
            P.radius[a] = ur(rng);
            P.mass[a] = 1;
        }
        P.radius[0] = 0.004;
        P.radius[1] = 0.02; // ratio 5 present
        ContactEngine eng;
        eng.skin = 0.003;
        eng.fine_grid = fine;
        ContactStore pp, pw;
        Slab slab;
        std::vector<Geometry*> G{&slab};
        int rebuilds = 0;
        for (int round = 0; round < 25; ++round) {
            if (eng.needs_rebuild(P, G, 0.0) == 2) {
                eng.rebuild(P, G, 0.0, pp, pw);
                ++rebuilds;
                CHECK(engine_pairs(P, pp) == brute_force_pairs(P, eng.skin));
                // every pair within contact range is among the candidates right after a rebuild
                // wall candidates: exactly the particles within radius + skin of each element
                std::size_t expect = 0;
                for (std::size_t a = 0; a < n; ++a) {
                    expect += P.x[a].y() < P.radius[a] + eng.skin;
                    expect += 1.0 - P.x[a].x() < P.radius[a] + eng.skin;
                }
                CHECK(pw.size() == expect);
                // keys sorted (history remap relies on it)
                CHECK(std::is_sorted(pp.key.begin(), pp.key.end()));
                CHECK(std::is_sorted(pw.key.begin(), pw.key.end()));
            }
            // move everything by up to 0.4 skin per round: rebuilds must trigger when needed
            for (std::size_t a = 0; a < n; ++a)
                P.x[a] += 0.4 * eng.skin * Vec3(dv(rng), dv(rng), dv(rng)) / std::sqrt(3.0);
            // between rebuilds, the candidate list must hold every overlapping pair
            if (eng.needs_rebuild(P, G, 0.0) == 0) {
                auto cand = engine_pairs(P, pp);
                for (const auto& pr : brute_force_pairs(P, 0.0))
                    CHECK(std::binary_search(cand.begin(), cand.end(), pr));
            }
        }
        CHECK(rebuilds >= 5);
    }
}

TEST_CASE("kinematics: overlap, normal, effective radius and mass of a pp pair") {
    ParticleStore P;
    P.resize(2);
    P.id = {0, 1};
    P.x[0] = Vec3(0, 0, 0);
    P.x[1] = Vec3(0.0015, 0, 0);
    P.radius = {0.001, 0.001};
    P.mass = {1.0, 3.0};
    P.v[0] = Vec3(1, 0.5, 0);
    P.v[1] = Vec3(-1, 0, 0);
    ContactEngine eng;
    eng.skin = 1e-4;
    ContactStore pp, pw;
    std::vector<Geometry*> G;
    eng.rebuild(P, G, 0, pp, pw);
    eng.kinematics(P, G, {}, 1, pp, pw);
    REQUIRE(eng.pp_batch.n == 1);
    CHECK(eng.pp_batch.overlap[0] == doctest::Approx(0.0005).epsilon(1e-12));
    CHECK(eng.pp_batch.normal[0].x() == doctest::Approx(-1.0)); // from j (1) to i (0)
    CHECK(eng.pp_batch.rstar[0] == doctest::Approx(0.0005));
    CHECK(eng.pp_batch.mstar[0] == doctest::Approx(0.75));
    CHECK(eng.pp_batch.vn[0] == doctest::Approx(-2.0)); // approaching
    CHECK(eng.pp_batch.vt[0].y() == doctest::Approx(0.5));
}

TEST_CASE("spatial sort: permuting the particles keeps every candidate and its history") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<Real> ux(0.0, 1.0), ur(0.004, 0.02);
    ParticleStore P;
    const std::size_t n = 1500;
    P.resize(n);
    for (std::size_t a = 0; a < n; ++a) {
        P.id[a] = static_cast<std::int64_t>(a);
        P.x[a] = Vec3(ux(rng), ux(rng), 0.3 * ux(rng));
        P.radius[a] = ur(rng);
        P.mass[a] = 1.0 + static_cast<Real>(a);
    }
    ContactEngine eng;
    eng.skin = 0.003;
    ContactStore pp, pw;
    pp.set_specs({{"h", 2, "test"}});
    pw.set_specs({{"h", 2, "test"}});
    Slab slab;
    std::vector<Geometry*> G{&slab};
    eng.rebuild(P, G, 0.0, pp, pw);
    // a recognisable history per contact: the two ids (particle pairs) or id and element (walls)
    auto tag = [&](const ContactStore& s, std::size_t c, bool wall) {
        const Real a = static_cast<Real>(P.id[static_cast<std::size_t>(s.i[c])]);
        const Real b = wall ? static_cast<Real>(s.element[c])
                            : static_cast<Real>(P.id[static_cast<std::size_t>(s.j[c])]);
        return std::pair<Real, Real>(a, b);
    };
    for (auto* s : {&pp, &pw})
        for (std::size_t c = 0; c < s->size(); ++c) {
            const auto [a, b] = tag(*s, c, s == &pw);
            s->history(0)[2 * c] = a;
            s->history(0)[2 * c + 1] = b;
            s->touching[c] = 1;
        }
    const auto before = engine_pairs(P, pp);
    const std::size_t pw_before = pw.size();
    std::vector<Index> order, new_of_old(n);
    eng.spatial_order(P, order);
    REQUIRE(order.size() == n);
    for (std::size_t k = 0; k < n; ++k)
        new_of_old[static_cast<std::size_t>(order[k])] = static_cast<Index>(k);
    CHECK(!std::is_sorted(order.begin(), order.end())); // the random set is reordered
    P.permute(order);
    pp.renumber(new_of_old, false);
    pw.renumber(new_of_old, true);
    CHECK(std::is_sorted(pp.key.begin(), pp.key.end()));
    CHECK(std::is_sorted(pw.key.begin(), pw.key.end()));
    CHECK(engine_pairs(P, pp) == before);
    CHECK(pw.size() == pw_before);
    // each history row still belongs to its pair; masses moved with their particles
    std::size_t wrong = 0;
    for (auto* s : {&pp, &pw})
        for (std::size_t c = 0; c < s->size(); ++c) {
            const auto [a, b] = tag(*s, c, s == &pw);
            wrong += s->history(0)[2 * c] != a || s->history(0)[2 * c + 1] != b;
        }
    CHECK(wrong == 0);
    for (std::size_t k = 0; k < n; ++k) CHECK(P.mass[k] == 1.0 + static_cast<Real>(P.id[k]));
    // the orientation of a pair follows the ids: i is the particle with the smaller id
    for (std::size_t c = 0; c < pp.size(); ++c)
        CHECK(P.id[static_cast<std::size_t>(pp.i[c])] < P.id[static_cast<std::size_t>(pp.j[c])]);
    // a rebuild in the new order carries every history over by key
    eng.rebuild(P, G, 0.0, pp, pw);
    CHECK(engine_pairs(P, pp) == brute_force_pairs(P, eng.skin));
    wrong = 0;
    for (auto* s : {&pp, &pw})
        for (std::size_t c = 0; c < s->size(); ++c) {
            const auto [a, b] = tag(*s, c, s == &pw);
            wrong += s->history(0)[2 * c] != a || s->history(0)[2 * c + 1] != b;
        }
    CHECK(wrong == 0);
}
