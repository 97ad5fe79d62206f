#include "data_file.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace gmix {

DataFileAtoms read_data_file(const std::string& path, Real rho) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw ConfigError(
            fmt::format("cannot open data file '{}': {}", path,
                        std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
    std::ifstream in(path);
    if (!in) throw ConfigError(fmt::format("cannot open data file '{}'", path));
    struct Row {
        std::int64_t id;
        Vec3 x, v, w;
        Real r;
    };
    std::vector<Row> rows;
    std::map<std::int64_t, std::size_t> by_id;
    std::map<std::int64_t, std::size_t> line_of; // id -> line of its Atoms row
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
                    throw ConfigError(
                        fmt::format("{}:{}: '{} atoms' is not a count", path, lineno, first));
                }
                header_line = lineno;
            }
            continue;
        }
        if (section == "Atoms") {
            Row r{};
            int type = 0;
            Real d = 0, dens = 0;
            std::istringstream rs(body);
            if (!(rs >> r.id >> type >> d >> dens >> r.x.x() >> r.x.y() >> r.x.z()))
                throw ConfigError(
                    fmt::format("{}:{}: expected 'id type diameter density x y z'", path, lineno));
            if (r.id < 1 || type < 1)
                throw ConfigError(fmt::format("{}:{}: atom id {} and type {} must be positive "
                                              "integers (LAMMPS numbering starts at 1)",
                                              path, lineno, r.id, type));
            if (std::fabs(dens - rho) > 1e-9 * rho)
                throw ConfigError(fmt::format("{}:{}: density {} differs from the species "
                                              "density {} kg/m^3",
                                              path, lineno, dens, rho));
            if (!std::isfinite(d) || !(d >= 1e-7))
                throw ConfigError(fmt::format("{}:{}: diameter {} m of atom {}: expected a "
                                              "finite diameter of at least 1e-7 m",
                                              path, lineno, d, r.id));
            if (!r.x.allFinite())
                throw ConfigError(
                    fmt::format("{}:{}: atom {} has a non-finite position", path, lineno, r.id));
            if (const auto dup = line_of.find(r.id); dup != line_of.end())
                throw ConfigError(fmt::format("{}:{}: atom id {} appears twice (also on line "
                                              "{}); ids must be unique",
                                              path, lineno, r.id, dup->second));
            line_of[r.id] = lineno;
            r.r = 0.5 * d;
            r.v = r.w = Vec3::Zero();
            by_id[r.id] = rows.size();
            rows.push_back(r);
        } else if (section == "Velocities") {
            std::istringstream rs(body);
            std::int64_t id = 0;
            Vec3 v = Vec3::Zero(), w = Vec3::Zero();
            if (!(rs >> id >> v.x() >> v.y() >> v.z() >> w.x() >> w.y() >> w.z()))
                throw ConfigError(
                    fmt::format("{}:{}: expected 'id vx vy vz wx wy wz'", path, lineno));
            auto it = by_id.find(id);
            if (it == by_id.end())
                throw ConfigError(fmt::format("{}:{}: velocity of unknown atom id {} (Velocities "
                                              "must follow Atoms)",
                                              path, lineno, id));
            rows[it->second].v = v;
            rows[it->second].w = w;
        }
    }
    if (rows.empty()) throw ConfigError(fmt::format("no 'Atoms' rows in data file '{}'", path));
    if (header_atoms >= 0 && static_cast<std::size_t>(header_atoms) != rows.size())
        throw ConfigError(fmt::format("{}:{}: the header says {} atoms, the Atoms section has {} "
                                      "rows",
                                      path, header_line, header_atoms, rows.size()));
    DataFileAtoms g;
    for (const auto& [id, k] : by_id) {
        g.ids.push_back(id);
        g.positions.push_back(rows[k].x);
        g.velocities.push_back(rows[k].v);
        g.omegas.push_back(rows[k].w);
        g.radii.push_back(rows[k].r);
    }
    return g;
}

} // namespace gmix
