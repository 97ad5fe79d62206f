// Params: types, defaults, constraints, and error messages naming file:line:col, key path and
// component, with "did you mean" for unknown keys.
#include <doctest/doctest.h>
#include <gmix/config/params.hpp>

#include <string>

using namespace gmix;

namespace {
std::string error_of(auto&& f) {
    try {
        f();
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "(no error)";
}
} // namespace

TEST_CASE("typed reads with defaults and constraints") {
    Params p =
        Params::from_string("a: 1.5\nb: 3\nc: true\nd: hello\nv: [1, 2, 3]\nl: [1, 2]\n", "t.yaml");
    CHECK(p.get<Real>("a", 0.0) == 1.5);
    CHECK(p.get<std::int64_t>("b", 0) == 3);
    CHECK(p.get<bool>("c", false) == true);
    CHECK(p.get<std::string>("d", "") == "hello");
    CHECK(p.get<Vec3>("v", Vec3::Zero()) == Vec3(1, 2, 3));
    CHECK(p.get<std::vector<Real>>("l", {}).size() == 2);
    CHECK(p.get<Real>("missing", 7.0) == 7.0);
    CHECK_FALSE(p.maybe<Real>("nothing").has_value());
    p.finish();
    // the default is recorded in the resolved document
    CHECK(p.resolved_yaml().find("missing: 7") != std::string::npos);
}

TEST_CASE("unknown key names file, line, column, path, component and the nearest key") {
    Params root = Params::from_string("contact:\n  model: hertz\n  restituion: 0.5\n", "hsbr.yaml");
    Params c = root.child("contact");
    c.set_component("hertz");
    c.consume("model");
    c.get<Real>("restitution", 0.5);
    const std::string e = error_of([&] { root.finish(); });
    CHECK(e == "unknown key 'restituion' in contact (hertz) at hsbr.yaml:3:3; did you mean "
               "'restitution'?");
}

TEST_CASE("unknown key far from every valid key lists the valid keys") {
    Params root = Params::from_string("x: 1\nzzzzzzzz: 2\n", "f.yaml");
    root.get<Real>("x", 0.0);
    const std::string e = error_of([&] { root.finish(); });
    CHECK(e.find("unknown key 'zzzzzzzz'") != std::string::npos);
    CHECK(e.find("f.yaml:2:1") != std::string::npos);
    CHECK(e.find("valid keys: x") != std::string::npos);
}

TEST_CASE("wrong type, constraint and units give located messages") {
    Params root =
        Params::from_string("time:\n  dt: abc\n  end: -1\n  r: 5 mm\n  v: [1, 2]\n", "c.yaml");
    Params t = root.child("time");
    CHECK(error_of([&] { t.get<Real>("dt", gt(0), "time step"); }) ==
          "'dt' in time at c.yaml:2:7: expected a number, got 'abc'");
    CHECK(error_of([&] { t.get<Real>("end", gt(0), "end"); }) ==
          "'end' in time at c.yaml:3:8: must be > 0, got -1");
    CHECK(error_of([&] {
              t.get<Real>("r", gt(0), "radius");
          }).find("expected a plain number in SI units, got '5 mm'") != std::string::npos);
    CHECK(error_of([&] {
              t.get<Vec3>("v", any(), "velocity");
          }).find("expected a list of three numbers") != std::string::npos);
    CHECK(error_of([&] { t.get<Real>("missing", gt(0), "time step (s)"); }) ==
          "missing required key 'missing' (time step (s)) in time at c.yaml:2:3");
}

TEST_CASE("choices suggest the nearest valid choice") {
    Params root = Params::from_string("mode: projct\n", "m.yaml");
    const std::string e = error_of([&] {
        root.choice("mode", "project_rescale", {"project_rescale", "project"});
    });
    CHECK(e.find("'projct' is not one of project_rescale | project; did you mean 'project'?") !=
          std::string::npos);
    CHECK(e.find("m.yaml:1:7") != std::string::npos);
}

TEST_CASE("malformed YAML and missing files") {
    CHECK(error_of([] {
              Params::from_string("a: [1, 2\nb: 3\n", "bad.yaml");
          }).find("malformed YAML in bad.yaml:") == 0);
    CHECK(error_of([] {
              Params::from_file("/nonexistent/x.yaml");
          }).find("cannot open configuration file '/nonexistent/x.yaml'") == 0);
    CHECK(error_of([] { Params::from_string("- 1\n- 2\n", "list.yaml"); }).find("must be a map") !=
          std::string::npos);
}

TEST_CASE("lists of maps carry their index in the path") {
    Params root = Params::from_string(
        "species:\n  - {name: a, density: 1}\n  - {name: b, density: -1}\n", "s.yaml");
    auto l = root.list("species");
    REQUIRE(l.size() == 2);
    CHECK(l[0].get<Real>("density", gt(0), "rho") == 1);
    CHECK(error_of([&] {
              l[1].get<Real>("density", gt(0), "rho");
          }).find("'density' in species[1] at s.yaml:3:24: must be > 0, got -1") == 0);
}

TEST_CASE("overrides replace values before parsing") {
    Params root =
        Params::from_string("time: {dt: 1e-5, end: 1}\nparticles:\n  - {count: 10}\n", "o.yaml");
    root.set_override("time.end=0.5");
    root.set_override("particles.0.count=20");
    root.set_override("new.key=3");
    CHECK(root.child("time").get<Real>("end", 0.0) == 0.5);
    CHECK(root.list("particles")[0].get<std::int64_t>("count", 0) == 20);
    CHECK(root.child("new").get<Real>("key", 0.0) == 3);
    CHECK(error_of([&] { root.set_override("novalue"); }).find("expected key.path=value") !=
          std::string::npos);
}

TEST_CASE("overrides address list entries by index, name or model, with errors naming --set") {
    Params root =
        Params::from_string("seed: 1\ngeometry:\n  - {model: cylinder_shell, name: vessel}\n"
                            "  - {model: hsbr_agitator, name: agitator, rpm: 40}\n"
                            "observers:\n  - {model: lacey, name: a}\n"
                            "  - {model: lacey, name: b}\n  - {model: progress}\n",
                            "n.yaml");
    root.set_override("geometry.agitator.rpm=60");
    root.set_override("geometry.1.blade_thickness=0.004");
    root.set_override("observers.b.bins=7");
    root.set_override("observers.progress.every=9");
    CHECK(root.list("geometry")[1].get<Real>("rpm", 0.0) == 60);
    CHECK(root.list("geometry")[1].get<Real>("blade_thickness", 0.0) == 0.004);
    CHECK(root.list("observers")[1].get<int>("bins", 0) == 7);
    CHECK(root.list("observers")[0].get<int>("bins", 0) == 0);
    CHECK(root.list("observers")[2].get<int>("every", 0) == 9);
    const auto err = [&](const char* a) { return error_of([&] { root.set_override(a); }); };
    CHECK(err("observers.lacey.bins=3")
              .find("--set 'observers.lacey.bins=3': 'observers' has 2 "
                    "entries named or of model 'lacey'") == 0);
    CHECK(err("geometry.shaft.rpm=1")
              .find("give an index (0 to 1) or a name (vessel, "
                    "agitator)") != std::string::npos);
    CHECK(err("geometry.5.rpm=1").find("'geometry' has 2 entries (0 to 1), there is no entry 5") !=
          std::string::npos);
    CHECK(err("seed.x=1").find("--set 'seed.x=1': 'seed' is a value, not a block") == 0);
    CHECK(err("time..end=1").find("empty component") != std::string::npos);
    CHECK(err("seed=[1").find("--set 'seed=[1': the value is not valid YAML") == 0);
}

TEST_CASE("describe mode records keys, defaults and docs without a document") {
    Params p = Params::describe_mode("demo");
    p.get<Real>("mu_s", 0.5, ge(0), "friction");
    p.get<Real>("dt", gt(0), "time step");
    p.child("sub").get<bool>("flag", true, any(), "a flag");
    REQUIRE(p.docs().size() == 4);
    CHECK(p.docs()[0].path == "mu_s");
    CHECK(p.docs()[0].def == "0.5");
    CHECK(p.docs()[0].check == ">= 0");
    CHECK(p.docs()[1].def == "(required)");
    CHECK(p.docs()[3].path == "sub.flag");
}

TEST_CASE("edit distance and nearest") {
    CHECK(edit_distance("kitten", "sitting") == 3);
    CHECK(nearest("restituion", {"restitution", "mu_s"}) == "restitution");
    CHECK(nearest("xyz", {"restitution", "mu_s"}).empty());
}

namespace {
std::string load_error(const std::string& text) {
    try {
        Params::from_string(text, "f.yaml");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}
std::string file_error(const std::string& path) {
    try {
        Params::from_file(path);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}
} // namespace

TEST_CASE("the document itself: duplicate keys, a second document, NUL and invalid UTF-8, "
          "directories and devices are refused with the place") {
    CHECK(load_error("time: {dt: 1.0e-5, dt: 1.0e-2}\n") ==
          "f.yaml:1:20: duplicate key 'dt' (first at line 1): YAML keeps one of them silently; "
          "remove the other");
    CHECK(load_error("a: 1\nb:\n  - {c: 1, d: 2}\n  - {c: 1, c: 3}\n")
              .find("f.yaml:4:12: "
                    "duplicate key 'c'") == 0);
    CHECK(load_error("a: 1\n---\nb: 2\n").find("f.yaml:3: a second YAML document") == 0);
    CHECK(load_error(std::string("a: x\0y\n", 7)).find("f.yaml:1:5: a NUL byte") == 0);
    CHECK(load_error("a: \xff\n").find("f.yaml:1:4: invalid UTF-8 byte 0xff") == 0);
    CHECK(load_error("name: caf\xc3\xa9\n").empty()); // valid UTF-8 passes
    CHECK(load_error("a: 1\nb: {c: 1}\n").empty());
    CHECK(file_error("/tmp").find("is a directory") != std::string::npos);
    CHECK(file_error("/dev/zero").find("is not a regular file") != std::string::npos);
}
