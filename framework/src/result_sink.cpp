// ResultSink: HDF5 output (C API, private to the kernel).
#include <gmix/io/result_sink.hpp>

#include <fmt/format.h>
#include <hdf5.h>

#include <cstdio>
#include <filesystem>

namespace gmix {

namespace {
struct Quiet {
    Quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
void quiet() {
    static Quiet q;
}

std::string parent_of(const std::string& p) {
    const auto k = p.find_last_of('/');
    if (k == std::string::npos || k == 0) return "/";
    return p.substr(0, k);
}
} // namespace

struct ResultSink::Impl {
    hid_t file = -1;
    hid_t lcpl = -1;
    std::string tmp;
    std::string group;
    std::string full(const std::string& p) const {
        if (!p.empty() && p[0] == '/') return p;
        const std::string g = group.empty() ? std::string("/") : group;
        if (p.empty()) return g;
        return g == "/" ? "/" + p : g + "/" + p;
    }
    void ensure_group(const std::string& g) {
        if (g == "/" || g.empty()) return;
        if (H5Lexists(file, g.c_str(), H5P_DEFAULT) > 0) return;
        ensure_group(parent_of(g));
        hid_t id = H5Gcreate2(file, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (id < 0) throw Error(fmt::format("HDF5: cannot create group '{}' in '{}'", g, tmp));
        H5Gclose(id);
    }
};

ResultSink::ResultSink(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
    quiet();
    impl_->tmp = path + ".tmp";
    impl_->file = H5Fcreate(impl_->tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (impl_->file < 0)
        throw Error(
            fmt::format("cannot create results file '{}' (is the folder writable?)", impl_->tmp));
}

ResultSink::~ResultSink() {
    if (impl_->file >= 0) {
        H5Fclose(impl_->file);
        std::remove(impl_->tmp.c_str());
    }
}

void ResultSink::set_group(const std::string& group) {
    impl_->group = group;
}

void ResultSink::write(const std::string& path, std::span<const Real> data, std::size_t cols) {
    const std::string p = impl_->full(path);
    impl_->ensure_group(parent_of(p));
    hsize_t dims[2] = {cols > 1 ? data.size() / cols : data.size(), cols};
    hid_t space = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
    hid_t ds = H5Dcreate2(impl_->file, p.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                          H5P_DEFAULT, H5P_DEFAULT);
    if (ds < 0) {
        H5Sclose(space);
        throw Error(
            fmt::format("HDF5: cannot create dataset '{}' in '{}' (duplicate name?)", p, path_));
    }
    if (!data.empty()) H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    H5Dclose(ds);
    H5Sclose(space);
}

void ResultSink::write_int(const std::string& path, std::span<const std::int64_t> data) {
    const std::string p = impl_->full(path);
    impl_->ensure_group(parent_of(p));
    hsize_t dims[1] = {data.size()};
    hid_t space = H5Screate_simple(1, dims, nullptr);
    hid_t ds = H5Dcreate2(impl_->file, p.c_str(), H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT,
                          H5P_DEFAULT);
    if (ds < 0) {
        H5Sclose(space);
        throw Error(fmt::format("HDF5: cannot create dataset '{}' in '{}'", p, path_));
    }
    if (!data.empty()) H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    H5Dclose(ds);
    H5Sclose(space);
}

void ResultSink::write_string(const std::string& path, const std::string& text) {
    const std::string p = impl_->full(path);
    impl_->ensure_group(parent_of(p));
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, text.empty() ? 1 : text.size());
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t ds = H5Dcreate2(impl_->file, p.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (ds < 0) {
        H5Sclose(space);
        H5Tclose(t);
        throw Error(fmt::format("HDF5: cannot create dataset '{}' in '{}'", p, path_));
    }
    const char zero = 0;
    H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.empty() ? &zero : text.data());
    H5Dclose(ds);
    H5Sclose(space);
    H5Tclose(t);
}

void ResultSink::write_table(const std::string& group, const std::vector<std::string>& names,
                             const std::vector<std::vector<Real>>& columns) {
    std::string all;
    for (std::size_t k = 0; k < names.size(); ++k) {
        write(group.empty() ? names[k] : group + "/" + names[k], columns.at(k));
        all += (k ? "," : "") + names[k];
    }
    attr(group, "columns", all);
}

namespace {
hid_t open_obj(ResultSink::Impl& im, const std::string& p) {
    if (p != "/" && H5Lexists(im.file, p.c_str(), H5P_DEFAULT) <= 0) im.ensure_group(p);
    return H5Oopen(im.file, p.c_str(), H5P_DEFAULT);
}
} // namespace

void ResultSink::attr(const std::string& path, const std::string& key, Real value) {
    const std::string p = impl_->full(path);
    hid_t obj = open_obj(*impl_, p);
    hid_t space = H5Screate(H5S_SCALAR);
    if (H5Aexists(obj, key.c_str()) > 0) H5Adelete(obj, key.c_str());
    hid_t a = H5Acreate2(obj, key.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
    H5Aclose(a);
    H5Sclose(space);
    H5Oclose(obj);
}

void ResultSink::attr(const std::string& path, const std::string& key, const std::string& value) {
    const std::string p = impl_->full(path);
    hid_t obj = open_obj(*impl_, p);
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, value.empty() ? 1 : value.size());
    hid_t space = H5Screate(H5S_SCALAR);
    if (H5Aexists(obj, key.c_str()) > 0) H5Adelete(obj, key.c_str());
    hid_t a = H5Acreate2(obj, key.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT);
    const char zero = 0;
    H5Awrite(a, t, value.empty() ? &zero : value.data());
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(t);
    H5Oclose(obj);
}

void ResultSink::commit() {
    if (impl_->file < 0) return;
    if (H5Fflush(impl_->file, H5F_SCOPE_GLOBAL) < 0 || H5Fclose(impl_->file) < 0) {
        impl_->file = -1;
        std::remove(impl_->tmp.c_str());
        throw Error(fmt::format("cannot write results file '{}' (disk full?)", impl_->tmp));
    }
    impl_->file = -1;
    std::error_code ec;
    std::filesystem::rename(impl_->tmp, path_, ec);
    if (ec)
        throw Error(fmt::format("cannot rename '{}' to '{}': {}", impl_->tmp, path_, ec.message()));
}

// ---------------------------------------------------------------------------------------------

namespace {
struct File {
    hid_t id;
    explicit File(const std::string& f) {
        quiet();
        id = H5Fopen(f.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        if (id < 0) throw Error(fmt::format("cannot open HDF5 file '{}'", f));
    }
    ~File() { H5Fclose(id); }
};
} // namespace

namespace {
std::vector<Real> dataset_of(hid_t f, const std::string& path, const std::string& file) {
    hid_t ds =
        H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0 ? H5Dopen2(f, path.c_str(), H5P_DEFAULT) : -1;
    if (ds < 0) throw Error(fmt::format("no dataset '{}' in '{}'", path, file));
    hid_t space = H5Dget_space(ds);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    std::vector<Real> out(static_cast<std::size_t>(n));
    if (n > 0) H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
    H5Sclose(space);
    H5Dclose(ds);
    return out;
}

hid_t attr_of(hid_t f, const std::string& path, const std::string& key, const std::string& file) {
    hid_t a = H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0 || path == "/"
                  ? H5Aopen_by_name(f, path.c_str(), key.c_str(), H5P_DEFAULT, H5P_DEFAULT)
                  : -1;
    if (a < 0) throw Error(fmt::format("no attribute '{}' on '{}' in '{}'", key, path, file));
    return a;
}

std::string attr_string_of(hid_t f, const std::string& path, const std::string& key,
                           const std::string& file) {
    hid_t a = attr_of(f, path, key, file);
    hid_t t = H5Aget_type(a);
    const std::size_t n = H5Tget_size(t);
    std::string s(n, '\0');
    H5Aread(a, t, s.data());
    H5Tclose(t);
    H5Aclose(a);
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
}

Real attr_real_of(hid_t f, const std::string& path, const std::string& key,
                  const std::string& file) {
    hid_t a = attr_of(f, path, key, file);
    Real v = 0;
    H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
    return v;
}
} // namespace

std::vector<Real> read_dataset(const std::string& file, const std::string& path) {
    File f(file);
    return dataset_of(f.id, path, file);
}

std::string read_string(const std::string& file, const std::string& path) {
    File f(file);
    hid_t ds = H5Dopen2(f.id, path.c_str(), H5P_DEFAULT);
    if (ds < 0) throw Error(fmt::format("no dataset '{}' in '{}'", path, file));
    hid_t t = H5Dget_type(ds);
    const std::size_t n = H5Tget_size(t);
    std::string s(n, '\0');
    H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data());
    H5Tclose(t);
    H5Dclose(ds);
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
}

std::string read_attr_string(const std::string& file, const std::string& path,
                             const std::string& key) {
    File f(file);
    return attr_string_of(f.id, path, key, file);
}

Real read_attr_real(const std::string& file, const std::string& path, const std::string& key) {
    File f(file);
    return attr_real_of(f.id, path, key, file);
}

bool ResultSink::has(const std::string& path, const std::string& key) const {
    const std::string p = impl_->full(path);
    if (p != "/" && H5Lexists(impl_->file, p.c_str(), H5P_DEFAULT) <= 0) return false;
    return key.empty() || H5Aexists_by_name(impl_->file, p.c_str(), key.c_str(), H5P_DEFAULT) > 0;
}

std::vector<Real> ResultSink::read(const std::string& path) const {
    return dataset_of(impl_->file, impl_->full(path), impl_->tmp);
}

Real ResultSink::read_attr_real(const std::string& path, const std::string& key) const {
    return attr_real_of(impl_->file, impl_->full(path), key, impl_->tmp);
}

std::string ResultSink::read_attr_string(const std::string& path, const std::string& key) const {
    return attr_string_of(impl_->file, impl_->full(path), key, impl_->tmp);
}

} // namespace gmix
