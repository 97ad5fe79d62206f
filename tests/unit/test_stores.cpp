// ContactStore: history carried over by key on rebuild, only for touching contacts; the
// declarative checkpoint field list.
#include <doctest/doctest.h>
#include <gmix/data/contact_store.hpp>
#include <gmix/data/particle_store.hpp>
#include <gmix/io/state_fields.hpp>

#include <cmath>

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

namespace {
struct Inner {
    std::vector<Real> a;
    int n = 0;
    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("a", s.a);
        io("n", s.n);
    }
};
struct Row {
    bool flag = false;
    std::int64_t id = 0;
    Real t = 0;
    std::string name;
};
struct Everything {
    Real x = 0;
    std::size_t count = 0;
    bool on = false;
    std::string label;
    Vec3 p{0, 0, 0};
    std::vector<Real> r;
    std::vector<float> f;
    std::vector<Vec3> v;
    std::vector<std::int8_t> small;
    std::vector<bool> bits;
    std::vector<std::vector<Real>> table;
    std::vector<Row> rows;
    Inner inner;
    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("x", s.x);
        io("count", s.count);
        io("on", s.on);
        io("label", s.label);
        io("p", s.p);
        io("r", s.r);
        io("f", s.f);
        io("v", s.v);
        io("small", s.small);
        io("bits", s.bits);
        io("table", s.table);
        io.rows("rows", s.rows, [](auto& row, auto& col) {
            col("flag", row.flag);
            col("id", row.id);
            col("t", row.t);
            col("name", row.name);
        });
        io.group("inner", s.inner);
    }
};
} // namespace

TEST_CASE("a declarative field list saves and loads every field type bitwise, and names what is "
          "wrong") {
    Everything a;
    a.x = 0.1;
    a.count = 123456789012u;
    a.on = true;
    a.label = "lacey axial";
    a.p = Vec3(1e-300, -0.0, 3.5);
    a.r = {1.0 / 3, -2e10};
    a.f = {0.25f, -1e-20f};
    a.v = {Vec3(1, 2, 3), Vec3(-4, 5e-17, 6)};
    a.small = {-128, 0, 127};
    a.bits = {true, false, true};
    a.table = {{1, 2, 3}, {}, {4}};
    a.rows = {{true, 7, 0.5, "vessel"}, {false, -3, 1.0 / 7, ""}, {true, 1LL << 40, -0.0, "b"}};
    a.inner = {{9, 8}, -5};
    StateMap map;
    StateSaver save(StateWriter(map, "obs/"));
    Everything::state_fields(static_cast<const Everything&>(a), save);
    CHECK(map.count("obs/rows/rows") == 1);
    CHECK(map.count("obs/inner/n") == 1);
    Everything b;
    StateLoader load(StateReader(map, "obs/", "ck.h5"));
    Everything::state_fields(b, load);
    CHECK(b.x == a.x);
    CHECK(b.count == a.count);
    CHECK(b.on);
    CHECK(b.label == a.label);
    CHECK(b.p == a.p);
    CHECK(std::signbit(b.p.y()));
    CHECK(b.r == a.r);
    CHECK(b.f == a.f);
    CHECK(b.v == a.v);
    CHECK(b.small == a.small);
    CHECK(b.bits == a.bits);
    CHECK(b.table == a.table);
    REQUIRE(b.rows.size() == 3);
    for (std::size_t k = 0; k < 3; ++k) {
        CHECK(b.rows[k].flag == a.rows[k].flag);
        CHECK(b.rows[k].id == a.rows[k].id);
        CHECK(b.rows[k].t == a.rows[k].t);
        CHECK(b.rows[k].name == a.rows[k].name);
    }
    CHECK(b.inner.a == a.inner.a);
    CHECK(b.inner.n == -5);
    auto error = [&](auto&& edit) {
        StateMap m = map;
        edit(m);
        Everything c;
        try {
            StateLoader l(StateReader(m, "obs/", "ck.h5"));
            Everything::state_fields(c, l);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    CHECK(error([](StateMap& m) { m.erase("obs/inner/n"); }).find("inner/n") != std::string::npos);
    CHECK(error([](StateMap& m) {
              m["obs/small"] = std::vector<std::int64_t>{300};
          }).find("out of range") != std::string::npos);
    CHECK(error([](StateMap& m) {
              m["obs/rows/t"] = std::vector<Real>{1, 2};
          }).find("row count") != std::string::npos);
    CHECK(error([](StateMap& m) {
              m["obs/table/lengths"] = std::vector<std::int64_t>{3, 5};
          }).find("table/lengths") != std::string::npos);
    CHECK(error([](StateMap& m) {
              m["obs/p"] = std::vector<Real>{1, 2};
          }).find("3 values") != std::string::npos);
    Everything d;
    d.rows = {{false, 1, 0, "two\nlines"}};
    StateMap m2;
    StateSaver s2(StateWriter(m2, ""));
    CHECK_THROWS_AS(Everything::state_fields(static_cast<const Everything&>(d), s2), Error);
}
