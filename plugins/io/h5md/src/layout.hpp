#pragma once
// The gmix H5MD layout, shared by the writer and the reader of this plugin (docs/output.md):
//   /h5md (version, creator, author)
//   /particles/<group>/<field>/{step, time, value}   value [frames, rows(, 3)]
//   /particles/<group>/mass                          [rows], kg (NaN until the row exists)
//   /parameters (attributes dt, species_names; dataset species_density)
//   /geometry/<name>/{triangles, vertices/{step, time, value}}
#include <hdf5.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace gmix::h5md {

inline const std::vector<std::string> kFields{
    "position", "velocity", "angular_velocity", "force", "radius", "species", "id", "labels"};

inline bool is_int_field(const std::string& f) {
    return f == "species" || f == "id" || f == "label_axial" || f == "label_radial";
}
inline bool is_scalar_field(const std::string& f) {
    return f == "radius" || is_int_field(f);
}

inline std::string particles_group(const std::string& group) {
    return "/particles/" + group;
}

/// Whether every component of an absolute path exists (H5Lexists fails on a missing
/// intermediate group).
inline bool exists(hid_t file, const std::string& path) {
    std::string cur;
    std::stringstream ss(path);
    for (std::string part; std::getline(ss, part, '/');) {
        if (part.empty()) continue;
        cur += "/" + part;
        if (H5Lexists(file, cur.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
}

inline void str_attr(hid_t obj, const char* key, const std::string& v) {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, std::max<std::size_t>(v.size(), 1));
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, key, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, v.empty() ? "" : v.c_str());
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
}

/// A fixed-length string attribute, or empty when it is absent or unreadable.
inline std::string read_str_attr(hid_t obj, const char* key) {
    hid_t a = H5Aopen(obj, key, H5P_DEFAULT);
    if (a < 0) return {};
    hid_t t = H5Aget_type(a);
    std::string s;
    if (H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t)) {
        s.assign(H5Tget_size(t), '\0');
        if (H5Aread(a, t, s.data()) < 0) s.clear();
    }
    H5Tclose(t);
    H5Aclose(a);
    return s.c_str();
}

} // namespace gmix::h5md
