// StateWriter/StateReader and the checkpoint file format (HDF5 C API, private to the kernel).
#include "checkpoint.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <unistd.h>

namespace gmix {

void StateWriter::put(const std::string& key, std::span<const Real> v) {
    (*map_)[prefix_ + key] = std::vector<Real>(v.begin(), v.end());
}
void StateWriter::put(const std::string& key, std::span<const float> v) {
    (*map_)[prefix_ + key] = std::vector<float>(v.begin(), v.end());
}
void StateWriter::put(const std::string& key, std::span<const std::int64_t> v) {
    (*map_)[prefix_ + key] = std::vector<std::int64_t>(v.begin(), v.end());
}
void StateWriter::put(const std::string& key, std::span<const Vec3> v) {
    std::vector<Real> w(3 * v.size());
    for (std::size_t k = 0; k < v.size(); ++k)
        for (int c = 0; c < 3; ++c) w[3 * k + static_cast<std::size_t>(c)] = v[k][c];
    (*map_)[prefix_ + key] = std::move(w);
}
void StateWriter::put(const std::string& key, const std::string& s) {
    (*map_)[prefix_ + key] = s;
}

void StateReader::fail(const std::string& key, const std::string& what) const {
    throw Error(fmt::format("{}: checkpoint record '{}{}': {} (a checkpoint of another gmix "
                            "version or composition?)",
                            file_.empty() ? "checkpoint" : file_, prefix_, key, what));
}
bool StateReader::has(const std::string& key) const {
    return map_->count(prefix_ + key) > 0;
}
const StateRecord& StateReader::get(const std::string& key) const {
    auto it = map_->find(prefix_ + key);
    if (it == map_->end()) fail(key, "missing");
    return it->second;
}
std::vector<Real> StateReader::reals(const std::string& key) const {
    const auto* v = std::get_if<std::vector<Real>>(&get(key));
    if (!v) fail(key, "not an array of doubles");
    return *v;
}
std::vector<float> StateReader::floats(const std::string& key) const {
    const auto* v = std::get_if<std::vector<float>>(&get(key));
    if (!v) fail(key, "not an array of floats");
    return *v;
}
std::vector<std::int64_t> StateReader::ints(const std::string& key) const {
    const auto* v = std::get_if<std::vector<std::int64_t>>(&get(key));
    if (!v) fail(key, "not an array of integers");
    return *v;
}
std::vector<Vec3> StateReader::vec3s(const std::string& key) const {
    const auto w = reals(key);
    if (w.size() % 3) fail(key, "not a list of 3-vectors");
    std::vector<Vec3> v(w.size() / 3);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = Vec3(w[3 * k], w[3 * k + 1], w[3 * k + 2]);
    return v;
}
std::string StateReader::string(const std::string& key) const {
    const auto* v = std::get_if<std::string>(&get(key));
    if (!v) fail(key, "not a string");
    return *v;
}
Real StateReader::real(const std::string& key) const {
    const auto v = reals(key);
    if (v.size() != 1) fail(key, "not a single value");
    return v[0];
}
std::int64_t StateReader::integer(const std::string& key) const {
    const auto v = ints(key);
    if (v.size() != 1) fail(key, "not a single integer");
    return v[0];
}

namespace {
struct Quiet {
    Quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};

// Every gmix file is closed explicitly. HDF5's own exit handler would close files again whose
// close already failed (a full disk) and crashes in HDF5 1.10 doing so: switch it off before the
// library is first used (this runs when libgmix is loaded).
struct NoAtexit {
    NoAtexit() { H5dont_atexit(); }
} no_atexit;

std::string sys_error() {
    return errno ? std::strerror(errno) : "HDF5 write error";
}

/// Create the groups of a '/'-separated dataset path.
bool ensure_parents(hid_t file, const std::string& path) {
    for (std::size_t k = path.find('/', 1); k != std::string::npos; k = path.find('/', k + 1)) {
        const std::string g = path.substr(0, k);
        if (H5Lexists(file, g.c_str(), H5P_DEFAULT) > 0) continue;
        hid_t id = H5Gcreate2(file, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (id < 0) return false;
        H5Gclose(id);
    }
    return true;
}

bool write_record(hid_t file, const std::string& path, const StateRecord& rec) {
    if (!ensure_parents(file, path)) return false;
    hid_t type = -1, space = -1;
    const void* data = nullptr;
    bool own_type = false;
    hsize_t n = 0;
    if (const auto* d = std::get_if<std::vector<Real>>(&rec)) {
        type = H5T_NATIVE_DOUBLE;
        n = d->size();
        data = d->data();
    } else if (const auto* f = std::get_if<std::vector<float>>(&rec)) {
        type = H5T_NATIVE_FLOAT;
        n = f->size();
        data = f->data();
    } else if (const auto* i = std::get_if<std::vector<std::int64_t>>(&rec)) {
        type = H5T_NATIVE_INT64;
        n = i->size();
        data = i->data();
    } else {
        const auto& s = std::get<std::string>(rec);
        type = H5Tcopy(H5T_C_S1);
        own_type = true;
        H5Tset_size(type, s.empty() ? 1 : s.size());
        space = H5Screate(H5S_SCALAR);
        static const char zero = 0;
        data = s.empty() ? &zero : s.data();
    }
    if (space < 0) space = H5Screate_simple(1, &n, nullptr);
    hid_t ds = H5Dcreate2(file, path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bool ok = ds >= 0;
    if (ok && (n > 0 || own_type))
        ok = H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
    if (ds >= 0) ok = H5Dclose(ds) >= 0 && ok;
    H5Sclose(space);
    if (own_type) H5Tclose(type);
    return ok;
}

void fsync_path(const std::string& p, bool dir) {
    const int fd = ::open(p.c_str(), dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0) return;
    const int r = ::fsync(fd);
    const int e = errno;
    ::close(fd);
    if (r != 0 && !dir) {
        errno = e;
        throw Error(fmt::format("cannot write checkpoint '{}': fsync failed: {}", p, sys_error()));
    }
}
} // namespace

void write_state_file(const std::string& path, const StateMap& map) {
    static Quiet q;
    const std::string tmp = path + ".tmp";
    errno = 0;
    hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0)
        throw Error(fmt::format("cannot create checkpoint '{}': {} (is the folder writable?)", tmp,
                                sys_error()));
    bool ok = true;
    std::string bad;
    for (const auto& [key, rec] : map) {
        errno = 0;
        if (!write_record(file, "/state/" + key, rec)) {
            ok = false;
            bad = key;
            break;
        }
    }
    const int err_write = errno;
    errno = 0;
    const bool closed = H5Fclose(file) >= 0;
    const int err_close = errno;
    if (!ok || !closed) {
        std::remove(tmp.c_str());
        errno = !ok ? err_write : err_close;
        throw Error(fmt::format("cannot write checkpoint '{}'{}: {} (disk full?); the previous "
                                "checkpoint, if any, is left as it was",
                                path, bad.empty() ? "" : " (record " + bad + ")", sys_error()));
    }
    try {
        fsync_path(tmp, false);
    } catch (...) {
        std::remove(tmp.c_str());
        throw;
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        throw Error(fmt::format("cannot rename '{}' to '{}': {}", tmp, path, ec.message()));
    }
    const auto dir = std::filesystem::path(path).parent_path();
    fsync_path(dir.empty() ? std::string(".") : dir.string(), true);
}

namespace {
struct ReadCtx {
    StateMap* map;
    std::string error;
};

herr_t visit(hid_t obj, const char* name, const H5O_info_t* info, void* op) {
    auto* c = static_cast<ReadCtx*>(op);
    if (info->type != H5O_TYPE_DATASET) return 0;
    std::string key = name;
    if (key.rfind("state/", 0) != 0) return 0;
    key = key.substr(6);
    hid_t ds = H5Dopen2(obj, name, H5P_DEFAULT);
    if (ds < 0) {
        c->error = key;
        return -1;
    }
    hid_t type = H5Dget_type(ds);
    hid_t space = H5Dget_space(ds);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    const H5T_class_t cls = H5Tget_class(type);
    herr_t r = 0;
    if (cls == H5T_FLOAT && H5Tget_size(type) == 8) {
        std::vector<Real> v(static_cast<std::size_t>(n));
        if (n > 0) r = H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
        (*c->map)[key] = std::move(v);
    } else if (cls == H5T_FLOAT) {
        std::vector<float> v(static_cast<std::size_t>(n));
        if (n > 0) r = H5Dread(ds, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
        (*c->map)[key] = std::move(v);
    } else if (cls == H5T_INTEGER) {
        std::vector<std::int64_t> v(static_cast<std::size_t>(n));
        if (n > 0) r = H5Dread(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
        (*c->map)[key] = std::move(v);
    } else if (cls == H5T_STRING && H5Tis_variable_str(type) > 0) {
        char* p = nullptr; // a variable-length string (as h5py writes them)
        hid_t mt = H5Tcopy(H5T_C_S1);
        H5Tset_size(mt, H5T_VARIABLE);
        r = n == 1 ? H5Dread(ds, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) : -1;
        (*c->map)[key] = std::string(r >= 0 && p ? p : "");
        if (r >= 0 && p) H5Dvlen_reclaim(mt, space, H5P_DEFAULT, &p);
        H5Tclose(mt);
    } else if (cls == H5T_STRING) {
        std::string s(H5Tget_size(type), '\0');
        r = H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data());
        const auto z = s.find('\0');
        if (z != std::string::npos) s.resize(z);
        (*c->map)[key] = std::move(s);
    } else {
        r = -1;
    }
    H5Sclose(space);
    H5Tclose(type);
    H5Dclose(ds);
    if (r < 0) {
        c->error = key;
        return -1;
    }
    return 0;
}
} // namespace

StateMap read_state_file(const std::string& path) {
    static Quiet q;
    if (!std::filesystem::exists(path))
        throw ConfigError(fmt::format("checkpoint '{}' does not exist (give the file written by "
                                      "a run with checkpoint: or the one written at SIGINT)",
                                      path));
    hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
        throw ConfigError(fmt::format("checkpoint '{}' is not a readable HDF5 file (truncated or "
                                      "not a gmix checkpoint)",
                                      path));
    StateMap map;
    ReadCtx c{&map, {}};
    const herr_t r = H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &c, H5O_INFO_BASIC);
    H5Fclose(file);
    if (r < 0)
        throw ConfigError(
            fmt::format("checkpoint '{}': cannot read record '{}' (file damaged?)", path, c.error));
    return map;
}

} // namespace gmix
