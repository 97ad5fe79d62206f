// TrajectoryReader (HDF5 C API, private to the kernel).
#include <gmix/io/trajectory.hpp>

#include <fmt/format.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace gmix {

struct TrajectoryReader::Impl {
    hid_t file = -1;
    ~Impl() {
        if (file >= 0) H5Fclose(file);
    }
    bool exists(const std::string& p) const {
        // check each component: H5Lexists fails on a missing intermediate group
        std::string cur;
        std::stringstream ss(p);
        for (std::string part; std::getline(ss, part, '/');) {
            if (part.empty()) continue;
            cur += "/" + part;
            if (H5Lexists(file, cur.c_str(), H5P_DEFAULT) <= 0) return false;
        }
        return true;
    }
    /// Read a whole dataset (or the hyperslab of frame k of a [frames, rows(, 3)] dataset).
    template <class T>
    bool read(const std::string& p, hid_t mem, std::vector<T>& out, long frame = -1,
              std::size_t per_frame = 0) const {
        hid_t ds = H5Dopen2(file, p.c_str(), H5P_DEFAULT);
        if (ds < 0) return false;
        hid_t fs = H5Dget_space(ds);
        const int rank = H5Sget_simple_extent_ndims(fs);
        hsize_t dims[3] = {0, 0, 0};
        H5Sget_simple_extent_dims(fs, dims, nullptr);
        herr_t r = 0;
        if (frame < 0) {
            std::size_t n = 1;
            for (int k = 0; k < rank; ++k) n *= dims[k];
            out.resize(n);
            if (n) r = H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
        } else {
            hsize_t start[3] = {static_cast<hsize_t>(frame), 0, 0};
            hsize_t count[3] = {1, dims[1], rank > 2 ? dims[2] : 1};
            H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
            out.resize(per_frame);
            hid_t ms = H5Screate_simple(rank, count, nullptr);
            r = H5Dread(ds, mem, ms, fs, H5P_DEFAULT, out.data());
            H5Sclose(ms);
        }
        H5Sclose(fs);
        H5Dclose(ds);
        return r >= 0;
    }
};

TrajectoryReader::TrajectoryReader(const std::string& path, const std::string& group)
    : impl_(std::make_unique<Impl>()), path_(path), group_(group) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    if (!std::filesystem::exists(path))
        throw ConfigError(fmt::format("trajectory '{}' does not exist", path));
    impl_->file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (impl_->file < 0)
        throw ConfigError(fmt::format("trajectory '{}' is not a readable HDF5 file (a run still "
                                      "writing it? an unfinished run's file is '.part')",
                                      path));
    const std::string g = "/particles/" + group;
    if (!impl_->exists(g + "/position/value"))
        throw ConfigError(fmt::format("'{}' has no {}/position: not an H5MD trajectory of gmix "
                                      "h5md_writer",
                                      path, g));
    if (!impl_->read(g + "/position/step", H5T_NATIVE_INT64, steps_) ||
        !impl_->read(g + "/position/time", H5T_NATIVE_DOUBLE, times_))
        throw ConfigError(fmt::format("'{}': cannot read {}/position step and time", path, g));
    {
        hid_t ds = H5Dopen2(impl_->file, (g + "/position/value").c_str(), H5P_DEFAULT);
        hid_t fs = H5Dget_space(ds);
        hsize_t dims[3] = {0, 0, 0};
        H5Sget_simple_extent_dims(fs, dims, nullptr);
        rows_ = dims[1];
        H5Sclose(fs);
        H5Dclose(ds);
    }
    for (const char* need : {"id", "radius"})
        if (!has(need))
            throw ConfigError(fmt::format("'{}' has no field '{}': write the trajectory with "
                                          "fields [position, radius, species, id, ...] to "
                                          "analyse it offline",
                                          path, need));
    // every field: one row per frame of position, the same particle rows, the right rank
    if (times_.empty() || times_.size() != steps_.size())
        throw ConfigError(fmt::format("'{}': {}/position has no frames (or step and time differ "
                                      "in length)",
                                      path, g));
    for (std::size_t k = 0; k < steps_.size(); ++k)
        if (steps_[k] < 0 || steps_[k] > (std::int64_t{1} << 60) ||
            (k > 0 && steps_[k] <= steps_[k - 1]))
            throw ConfigError(fmt::format("'{}': frame step numbers must be >= 0 and increase; "
                                          "frame {} has step {} (file damaged?)",
                                          path, k, steps_[k]));
    for (std::size_t k = 0; k < times_.size(); ++k)
        if (!std::isfinite(times_[k]) || (k > 0 && !(times_[k] > times_[k - 1])))
            throw ConfigError(fmt::format("'{}': frame times must increase; frame {} has t = {} s "
                                          "after {} s (file damaged?)",
                                          path, k, times_[k], k ? times_[k - 1] : 0.0));
    for (const char* field :
         {"position", "id", "radius", "species", "velocity", "angular_velocity"}) {
        if (!has(field)) continue;
        const std::string ds_path = g + "/" + field + "/value";
        hid_t ds = H5Dopen2(impl_->file, ds_path.c_str(), H5P_DEFAULT);
        hid_t fs = ds >= 0 ? H5Dget_space(ds) : -1;
        const int rank = fs >= 0 ? H5Sget_simple_extent_ndims(fs) : -1;
        hsize_t dims[3] = {0, 0, 0};
        if (rank >= 1 && rank <= 3) H5Sget_simple_extent_dims(fs, dims, nullptr);
        if (fs >= 0) H5Sclose(fs);
        if (ds >= 0) H5Dclose(ds);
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
    if (!impl_->exists("/parameters"))
        throw ConfigError(fmt::format("'{}' has no /parameters (written by an older gmix): the "
                                      "time step is unknown",
                                      path));
    hid_t par = H5Gopen2(impl_->file, "/parameters", H5P_DEFAULT);
    hid_t a = H5Aopen(par, "dt", H5P_DEFAULT);
    if (a < 0 || H5Aread(a, H5T_NATIVE_DOUBLE, &dt_) < 0)
        throw ConfigError(fmt::format("'{}': /parameters has no dt", path));
    H5Aclose(a);
    a = H5Aopen(par, "species_names", H5P_DEFAULT);
    if (a >= 0) {
        hid_t t = H5Aget_type(a);
        std::string s(H5Tget_size(t), '\0');
        H5Aread(a, t, s.data());
        H5Tclose(t);
        H5Aclose(a);
        std::stringstream ss(s.c_str());
        for (std::string line; std::getline(ss, line);)
            if (!line.empty()) species_names_.push_back(line);
    }
    H5Gclose(par);
    impl_->read("/parameters/species_density", H5T_NATIVE_DOUBLE, species_density_);
    // time-independent: read once (the writer fills a row when its particle first appears)
    if (impl_->exists(g + "/mass") && !impl_->read(g + "/mass", H5T_NATIVE_DOUBLE, mass_))
        mass_.clear();
}

TrajectoryReader::~TrajectoryReader() = default;

bool TrajectoryReader::has(const std::string& field) const {
    return impl_->exists("/particles/" + group_ + "/" + field + "/value");
}

void TrajectoryReader::read(std::size_t k, TrajectoryFrame& f) const {
    if (k >= frames()) throw Error(fmt::format("'{}': no frame {}", path_, k));
    const std::string g = "/particles/" + group_ + "/";
    const long fr = static_cast<long>(k);
    std::vector<std::int64_t> id, sp;
    std::vector<Real> x, v, w, r;
    bool ok = impl_->read(g + "id/value", H5T_NATIVE_INT64, id, fr, rows_) &&
              impl_->read(g + "position/value", H5T_NATIVE_DOUBLE, x, fr, 3 * rows_) &&
              impl_->read(g + "radius/value", H5T_NATIVE_DOUBLE, r, fr, rows_);
    const bool hv = has("velocity"), hw = has("angular_velocity"), hs = has("species");
    if (ok && hv) ok = impl_->read(g + "velocity/value", H5T_NATIVE_DOUBLE, v, fr, 3 * rows_);
    if (ok && hw)
        ok = impl_->read(g + "angular_velocity/value", H5T_NATIVE_DOUBLE, w, fr, 3 * rows_);
    if (ok && hs) ok = impl_->read(g + "species/value", H5T_NATIVE_INT64, sp, fr, rows_);
    const bool hm = mass_.size() == rows_;
    if (!ok) throw Error(fmt::format("'{}': cannot read frame {}", path_, k));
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
        if (id[q] < 0) continue;
        if (!std::isfinite(x[3 * q] + x[3 * q + 1] + x[3 * q + 2]) || !(r[q] > 0) ||
            !std::isfinite(r[q]))
            throw ConfigError(fmt::format("'{}': frame {} (t = {} s): particle id {} has position "
                                          "({}, {}, {}) m and radius {} m (file damaged?)",
                                          path_, k, times_[k], id[q], x[3 * q], x[3 * q + 1],
                                          x[3 * q + 2], r[q]));
        f.id.push_back(id[q]);
        f.x.emplace_back(x[3 * q], x[3 * q + 1], x[3 * q + 2]);
        if (hv) f.v.emplace_back(v[3 * q], v[3 * q + 1], v[3 * q + 2]);
        if (hw) f.omega.emplace_back(w[3 * q], w[3 * q + 1], w[3 * q + 2]);
        f.radius.push_back(r[q]);
        f.species.push_back(hs ? static_cast<std::int32_t>(sp[q]) : 0);
        f.mass.push_back(hm ? mass_[q] : NAN);
    }
}

} // namespace gmix
