#include "data_file.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace gmix {

namespace {
struct Row {
    std::int64_t id = 0;
    Vec3 x = Vec3::Zero(), v = Vec3::Zero(), w = Vec3::Zero();
    Real r = 0;
    std::size_t line = 0;
};

/// What the reader has seen so far.
struct Reading {
    const std::string& path;
    Real rho;
    int type_wanted;
    std::vector<Row> rows;
    std::map<std::int64_t, std::size_t> by_id;   // id -> row (atoms of the wanted type)
    std::map<std::int64_t, std::size_t> line_of; // id -> line of its Atoms row (every type)
    int first_type = 0; // type_wanted = 0: the single type of the file, from its first row
    std::size_t first_type_line = 0;

    [[noreturn]] void fail(std::size_t line, const std::string& msg) const {
        throw ConfigError(fmt::format("{}:{}: {}", path, line, msg));
    }

    /// One Atoms row: id type diameter density x y z [ix iy iz].
    void atom(const std::string& body, std::size_t lineno) {
        Row r;
        int type = 0;
        Real d = 0, dens = 0;
        std::istringstream rs(body);
        if (!(rs >> r.id >> type >> d >> dens >> r.x.x() >> r.x.y() >> r.x.z()))
            fail(lineno, "expected 'id type diameter density x y z'");
        if (r.id < 1 || type < 1)
            fail(lineno, fmt::format("atom id {} and type {} must be positive integers (LAMMPS "
                                     "numbering starts at 1)",
                                     r.id, type));
        if (const auto dup = line_of.find(r.id); dup != line_of.end())
            fail(lineno, fmt::format("atom id {} appears twice (also on line {}); ids must be "
                                     "unique",
                                     r.id, dup->second));
        line_of[r.id] = lineno;
        if (type_wanted > 0 && type != type_wanted) return;
        if (type_wanted == 0 && first_type == 0) {
            first_type = type;
            first_type_line = lineno;
        }
        if (type_wanted == 0 && type != first_type)
            fail(lineno, fmt::format("atom {} has type {}, the atom on line {} type {}: the file "
                                     "holds several atom types; give each its own particles "
                                     "group with atom_type: N (and its species)",
                                     r.id, type, first_type_line, first_type));
        if (std::fabs(dens - rho) > 1e-9 * rho)
            fail(lineno,
                 fmt::format("density {} differs from the species density {} kg/m^3", dens, rho));
        if (!std::isfinite(d) || !(d >= 1e-7))
            fail(lineno, fmt::format("diameter {} m of atom {}: expected a finite diameter of at "
                                     "least 1e-7 m",
                                     d, r.id));
        if (!r.x.allFinite()) fail(lineno, fmt::format("atom {} has a non-finite position", r.id));
        r.r = 0.5 * d;
        r.line = lineno;
        by_id[r.id] = rows.size();
        rows.push_back(r);
    }

    /// One Velocities row: id vx vy vz wx wy wz.
    void velocity(const std::string& body, std::size_t lineno) {
        std::istringstream rs(body);
        std::int64_t id = 0;
        Vec3 v = Vec3::Zero(), w = Vec3::Zero();
        if (!(rs >> id >> v.x() >> v.y() >> v.z() >> w.x() >> w.y() >> w.z()))
            fail(lineno, "expected 'id vx vy vz wx wy wz'");
        auto it = by_id.find(id);
        if (it == by_id.end() && line_of.count(id) == 0)
            fail(lineno,
                 fmt::format("velocity of unknown atom id {} (Velocities must follow Atoms)", id));
        if (it == by_id.end()) return; // an atom of another type
        const Real spin = w.norm() * rows[it->second].r;
        if (!v.allFinite() || !w.allFinite() || v.norm() > kMaxDataSpeed || spin > kMaxDataSpeed)
            fail(lineno, fmt::format("atom {} has velocity ({:.3g}, {:.3g}, {:.3g}) m/s and "
                                     "spin ({:.3g}, {:.3g}, {:.3g}) rad/s: expected finite "
                                     "speeds below {:g} m/s (also |omega| r) for a granular state",
                                     id, v.x(), v.y(), v.z(), w.x(), w.y(), w.z(), kMaxDataSpeed));
        rows[it->second].v = v;
        rows[it->second].w = w;
    }
};
} // namespace

DataFileAtoms read_data_file(const std::string& path, Real rho, int type_wanted) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw ConfigError(
            fmt::format("cannot open data file '{}': {}", path,
                        std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
    std::ifstream in(path);
    if (!in) throw ConfigError(fmt::format("cannot open data file '{}'", path));
    Reading R{path, rho, type_wanted, {}, {}, {}, 0, 0};
    std::string line, section;
    std::size_t lineno = 0;
    std::int64_t header_atoms = -1;
    std::size_t header_line = 0;
    bool first_line = true;
    while (std::getline(in, line)) {
        ++lineno;
        if (first_line) { // the first line of a LAMMPS data file is a title
            first_line = false;
            continue;
        }
        const auto hash = line.find('#');
        const std::string body = line.substr(0, hash);
        std::istringstream ss(body);
        std::string first;
        if (!(ss >> first)) continue;
        if (std::isalpha(static_cast<unsigned char>(first[0]))) {
            section = first;
            continue;
        }
        if (section.empty()) { // header: "N atoms", box bounds, ...
            std::string what;
            if (ss >> what && what == "atoms") {
                try {
                    header_atoms = std::stoll(first);
                } catch (...) {
                    R.fail(lineno, fmt::format("'{} atoms' is not a count", first));
                }
                header_line = lineno;
            }
            continue;
        }
        if (section == "Atoms") R.atom(body, lineno);
        if (section == "Velocities") R.velocity(body, lineno);
    }
    if (R.rows.empty())
        throw ConfigError(type_wanted > 0 ? fmt::format("no atoms of type {} in data file '{}'",
                                                        type_wanted, path)
                                          : fmt::format("no 'Atoms' rows in data file '{}'", path));
    if (header_atoms >= 0 && static_cast<std::size_t>(header_atoms) != R.line_of.size())
        R.fail(header_line, fmt::format("the header says {} atoms, the Atoms section has {} rows",
                                        header_atoms, R.line_of.size()));
    DataFileAtoms g;
    for (const auto& [id, k] : R.by_id) {
        g.ids.push_back(id);
        g.lines.push_back(R.rows[k].line);
        g.positions.push_back(R.rows[k].x);
        g.velocities.push_back(R.rows[k].v);
        g.omegas.push_back(R.rows[k].w);
        g.radii.push_back(R.rows[k].r);
    }
    return g;
}

} // namespace gmix
