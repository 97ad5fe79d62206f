// ContactStore: history carried over by key on rebuild, only for touching contacts.
#include <doctest/doctest.h>
#include <gmix/data/contact_store.hpp>
#include <gmix/data/particle_store.hpp>

using namespace gmix;

TEST_CASE("history survives a rebuild by key and new contacts start at zero") {
    ContactStore s;
    s.set_specs({{"spring", 3, "test"}});
    std::vector<std::uint64_t> k{1, 5, 9};
    std::vector<Index> i{0, 1, 2}, j{1, 2, 3}, e{-1, -1, -1};
    s.replace(k, i, j, e);
    REQUIRE(s.size() == 3);
    for (std::size_t c = 0; c < 3; ++c) {
        s.touching[c] = 1;
        for (int w = 0; w < 3; ++w)
            s.history(0)[c * 3 + static_cast<std::size_t>(w)] =
                static_cast<Real>(10 * c + static_cast<std::size_t>(w) + 1);
    }
    s.touching[2] = 0; // key 9 not touching: its history must not be carried
    std::vector<std::uint64_t> k2{0, 5, 9, 12};
    std::vector<Index> i2{0, 1, 2, 3}, j2{4, 2, 3, 5}, e2{-1, -1, -1, -1};
    s.replace(k2, i2, j2, e2);
    REQUIRE(s.size() == 4);
    CHECK(s.history(0)[0] == 0.0);  // key 0 is new
    CHECK(s.history(0)[3] == 11.0); // key 5 carried
    CHECK(s.history(0)[5] == 13.0);
    CHECK(s.history(0)[6] == 0.0); // key 9 was not touching
    CHECK(s.history(0)[9] == 0.0); // key 12 is new
    CHECK(s.touching[1] == 1);
    s.clear_history(1);
    CHECK(s.history(0)[3] == 0.0);
    CHECK(s.bytes_per_contact() ==
          sizeof(std::uint64_t) + 3 * sizeof(Index) + 1 + 3 * sizeof(Real));
}

TEST_CASE("particle columns exist only when declared") {
    ParticleStore p;
    p.resize(10);
    CHECK_FALSE(p.has_rotation());
    CHECK(p.omega.empty());
    CHECK(p.column_bytes().size() == 8);
    p.enable_rotation();
    CHECK(p.omega.size() == 10);
    auto& c = p.add_column("label", ColumnType::integer, "test");
    CHECK(c.integer.size() == 10);
    p.resize(12);
    CHECK(p.column("label")->integer.size() == 12);
    CHECK_THROWS_AS(p.add_column("label", ColumnType::real, "other"), ConfigError);
}
