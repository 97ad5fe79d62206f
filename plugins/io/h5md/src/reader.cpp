// The h5md reader (HDF5 C API).
#include "reader.hpp"

#include "layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace gmix::h5md {

H5mdReader::H5mdReader(Params&) {}

namespace {
/// The names of the groups under /particles.
std::vector<std::string> particle_groups(hid_t file) {
    std::vector<std::string> out;
    if (!exists(file, "/particles")) return out;
    hid_t g = H5Gopen2(file, "/particles", H5P_DEFAULT);
    H5G_info_t info{};
    if (g >= 0 && H5Gget_info(g, &info) >= 0)
        for (hsize_t k = 0; k < info.nlinks && k < 1000; ++k) {
            const ssize_t n =
                H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
            if (n <= 0) continue;
            std::string name(static_cast<std::size_t>(n) + 1, '\0');
            H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(),
                               H5P_DEFAULT);
            out.emplace_back(name.c_str());
        }
    if (g >= 0) H5Gclose(g);
    return out;
}
} // namespace

H5mdReader::~H5mdReader() {
    if (file_ >= 0) H5Fclose(file_);
}

template <class T>
bool H5mdReader::read(const std::string& p, hid_t mem, std::vector<T>& out, long frame,
                      std::size_t per_frame) const {
    hid_t ds = H5Dopen2(file_, p.c_str(), H5P_DEFAULT);
    if (ds < 0) return false;
    hid_t fs = H5Dget_space(ds);
    const int rank = H5Sget_simple_extent_ndims(fs);
    hsize_t dims[3] = {0, 0, 0};
    herr_t r = -1;
    if (rank >= 1 && rank <= 3) {
        H5Sget_simple_extent_dims(fs, dims, nullptr);
        if (frame < 0) {
            std::size_t n = 1;
            for (int k = 0; k < rank; ++k) n *= dims[k];
            out.resize(n);
            r = n ? H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) : 0;
        } else {
            hsize_t start[3] = {static_cast<hsize_t>(frame), 0, 0};
            hsize_t count[3] = {1, dims[1], rank > 2 ? dims[2] : 1};
            H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
            out.resize(per_frame);
            hid_t ms = H5Screate_simple(rank, count, nullptr);
            r = H5Dread(ds, mem, ms, fs, H5P_DEFAULT, out.data());
            H5Sclose(ms);
        }
    }
    H5Sclose(fs);
    H5Dclose(ds);
    return r >= 0;
}

void H5mdReader::open(const std::string& path) {
    path_ = path;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    if (!std::filesystem::exists(path))
        throw ConfigError(fmt::format("trajectory '{}' does not exist", path));
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file_ < 0)
        throw ConfigError(fmt::format("trajectory '{}' is not a readable HDF5 file (a run still "
                                      "writing it? an unfinished run's file is '.part')",
                                      path));
    // the particle group: 'all', or the only one (a writer with another group name)
    const auto groups = particle_groups(file_);
    group_ = groups.size() == 1 ? groups[0] : "all";
    if (groups.size() > 1 && std::find(groups.begin(), groups.end(), "all") == groups.end()) {
        std::string list;
        for (const auto& n : groups) list += (list.empty() ? "" : ", ") + n;
        throw ConfigError(fmt::format("'{}' holds the particle groups {} and none is 'all': "
                                      "write one group per file to analyse it",
                                      path, list));
    }
    const std::string g = particles_group(group_);
    if (!exists(file_, g + "/position/value"))
        throw ConfigError(fmt::format("'{}' has no {}/position: not an H5MD trajectory of gmix "
                                      "h5md_writer",
                                      path, g));
    if (!read(g + "/position/step", H5T_NATIVE_INT64, steps_) ||
        !read(g + "/position/time", H5T_NATIVE_DOUBLE, times_))
        throw ConfigError(fmt::format("'{}': cannot read {}/position step and time", path, g));
    for (const char* need : {"id", "radius"})
        if (!has(need))
            throw ConfigError(fmt::format("'{}' has no field '{}': write the trajectory with "
                                          "fields [position, radius, species, id, ...] to "
                                          "analyse it offline",
                                          path, need));
    // every field: one row per frame of position, the same particle rows, the right rank
    rows_ = 0;
    bool first = true;
    for (const char* field :
         {"position", "id", "radius", "species", "velocity", "angular_velocity"}) {
        if (!has(field)) continue;
        const std::string ds_path = g + "/" + field + "/value";
        hid_t ds = H5Dopen2(file_, ds_path.c_str(), H5P_DEFAULT);
        hid_t fs = ds >= 0 ? H5Dget_space(ds) : -1;
        const int rank = fs >= 0 ? H5Sget_simple_extent_ndims(fs) : -1;
        hsize_t dims[3] = {0, 0, 0};
        if (rank >= 1 && rank <= 3) H5Sget_simple_extent_dims(fs, dims, nullptr);
        if (fs >= 0) H5Sclose(fs);
        if (ds >= 0) H5Dclose(ds);
        if (first) rows_ = dims[1];
        first = false;
        const bool vec = std::string(field) == "position" || std::string(field) == "velocity" ||
                         std::string(field) == "angular_velocity";
        if (rank != (vec ? 3 : 2) || dims[0] != times_.size() || dims[1] != rows_ ||
            (vec && dims[2] != 3))
            throw ConfigError(fmt::format("'{}': {} has shape [{}, {}{}], expected [{} frames, {} "
                                          "particles{}] (file damaged?)",
                                          path, ds_path, dims[0], dims[1],
                                          rank == 3 ? fmt::format(", {}", dims[2]) : "",
                                          times_.size(), rows_, vec ? ", 3" : ""));
    }
    if (!exists(file_, "/parameters"))
        throw ConfigError(fmt::format("'{}' has no /parameters (written by an older gmix): the "
                                      "time step is unknown",
                                      path));
    hid_t par = H5Gopen2(file_, "/parameters", H5P_DEFAULT);
    hid_t a = H5Aopen(par, "dt", H5P_DEFAULT);
    const bool dt_ok = a >= 0 && H5Aread(a, H5T_NATIVE_DOUBLE, &dt_) >= 0;
    if (a >= 0) H5Aclose(a);
    if (!dt_ok) {
        H5Gclose(par);
        throw ConfigError(fmt::format("'{}': /parameters has no dt", path));
    }
    std::stringstream ss(read_str_attr(par, "species_names"));
    for (std::string line; std::getline(ss, line);)
        if (!line.empty()) species_names_.push_back(line);
    H5Gclose(par);
    read("/parameters/species_density", H5T_NATIVE_DOUBLE, species_density_);
    // time-independent: read once (the writer fills a row when its particle first appears)
    if (exists(file_, g + "/mass") && !read(g + "/mass", H5T_NATIVE_DOUBLE, mass_)) mass_.clear();
    check_metadata();
}

bool H5mdReader::has(const std::string& field) const {
    return file_ >= 0 && exists(file_, particles_group(group_) + "/" + field + "/value");
}

void H5mdReader::read_frame(std::size_t k, TrajectoryFrame& f) const {
    const std::string g = particles_group(group_) + "/";
    const long fr = static_cast<long>(k);
    std::vector<std::int64_t> id, sp;
    std::vector<Real> x, v, w, r;
    bool ok = read(g + "id/value", H5T_NATIVE_INT64, id, fr, rows_) &&
              read(g + "position/value", H5T_NATIVE_DOUBLE, x, fr, 3 * rows_) &&
              read(g + "radius/value", H5T_NATIVE_DOUBLE, r, fr, rows_);
    const bool hv = has("velocity"), hw = has("angular_velocity"), hs = has("species");
    if (ok && hv) ok = read(g + "velocity/value", H5T_NATIVE_DOUBLE, v, fr, 3 * rows_);
    if (ok && hw) ok = read(g + "angular_velocity/value", H5T_NATIVE_DOUBLE, w, fr, 3 * rows_);
    if (ok && hs) ok = read(g + "species/value", H5T_NATIVE_INT64, sp, fr, rows_);
    if (!ok) throw ConfigError(fmt::format("'{}': cannot read frame {} (file damaged?)", path_, k));
    const bool hm = mass_.size() == rows_;
    f.step = steps_[k];
    f.t = times_[k];
    f.id.clear();
    f.x.clear();
    f.v.clear();
    f.omega.clear();
    f.radius.clear();
    f.mass.clear();
    f.species.clear();
    for (std::size_t q = 0; q < rows_; ++q) {
        if (id[q] < 0) continue; // a row whose particle does not exist yet
        f.id.push_back(id[q]);
        f.x.emplace_back(x[3 * q], x[3 * q + 1], x[3 * q + 2]);
        if (hv) f.v.emplace_back(v[3 * q], v[3 * q + 1], v[3 * q + 2]);
        if (hw) f.omega.emplace_back(w[3 * q], w[3 * q + 1], w[3 * q + 2]);
        f.radius.push_back(r[q]);
        const std::int64_t s = hs ? sp[q] : 0;
        f.species.push_back(s < 0 || s > INT32_MAX ? -1 : static_cast<std::int32_t>(s));
        f.mass.push_back(hm ? mass_[q] : NAN);
    }
}

} // namespace gmix::h5md
