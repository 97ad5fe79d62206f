#pragma once
// Structure-aware damage to an HDF5 file for the checkpoint and trajectory fuzz targets: the
// fuzzer's bytes pick datasets and edits (delete, truncate, a special value, a string in
// place of numbers, an empty dataset), so that the file stays valid HDF5 and the inputs reach
// gmix's readers rather than the HDF5 library's format checks.
#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace gmix::fuzz {

inline herr_t collect(hid_t, const char* name, const H5O_info_t* info, void* out) {
    if (info->type == H5O_TYPE_DATASET)
        static_cast<std::vector<std::string>*>(out)->push_back(std::string("/") + name);
    return 0;
}

/// Apply the edits encoded in data (4 bytes each) to the HDF5 file at path.
inline void h5_mutate(const std::string& path, const std::uint8_t* data, std::size_t size) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    if (f < 0) return;
    std::vector<std::string> sets;
    H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_NATIVE, collect, &sets, H5O_INFO_BASIC);
    static const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                                      std::numeric_limits<double>::infinity(),
                                      -1.0,
                                      0.0,
                                      1e308,
                                      -1e308,
                                      2147483648.0,
                                      9.3e18};
    for (std::size_t k = 0; k + 3 < size && !sets.empty(); k += 4) {
        const std::string& ds_name = sets[data[k] % sets.size()];
        const int op = data[k + 1] % 5;
        hid_t ds = H5Dopen2(f, ds_name.c_str(), H5P_DEFAULT);
        if (ds < 0) continue;
        hid_t sp = H5Dget_space(ds);
        const int rank = H5Sget_simple_extent_ndims(sp);
        hsize_t dims[8] = {0};
        if (rank > 0 && rank <= 8) H5Sget_simple_extent_dims(sp, dims, nullptr);
        hssize_t npts = H5Sget_simple_extent_npoints(sp);
        hid_t type = H5Dget_type(ds);
        const bool numeric = H5Tget_class(type) == H5T_FLOAT || H5Tget_class(type) == H5T_INTEGER;
        const bool is_float = H5Tget_class(type) == H5T_FLOAT;
        std::vector<double> v;
        if (numeric && npts > 0) {
            v.resize(static_cast<std::size_t>(npts));
            if (H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
                v.clear();
        }
        H5Tclose(type);
        H5Sclose(sp);
        H5Dclose(ds);
        if (op == 2 && !v.empty()) { // one value becomes special, in place
            const std::size_t at = (std::size_t(data[k + 2]) * 256 + data[k + 3]) % v.size();
            v[at] = specials[data[k + 3] % 8];
            if (!is_float && !std::isfinite(v[at])) v[at] = -1;
            ds = H5Dopen2(f, ds_name.c_str(), H5P_DEFAULT);
            H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
            H5Dclose(ds);
            continue;
        }
        H5Ldelete(f, ds_name.c_str(), H5P_DEFAULT);
        if (op == 0) continue; // deleted
        hid_t nsp = -1, nds = -1;
        if (op == 1 && numeric && rank >= 1) { // fewer rows
            hsize_t nd[8];
            for (int q = 0; q < rank; ++q) nd[q] = dims[q];
            nd[0] = dims[0] ? data[k + 2] % dims[0] : 0;
            std::size_t per = 1;
            for (int q = 1; q < rank; ++q) per *= dims[q];
            v.resize(static_cast<std::size_t>(nd[0]) * per);
            nsp = H5Screate_simple(rank, nd, nullptr);
            nds = H5Dcreate2(f, ds_name.c_str(), H5T_NATIVE_DOUBLE, nsp, H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT);
            if (nds >= 0 && !v.empty())
                H5Dwrite(nds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
        } else if (op == 3) { // a string where numbers were
            hid_t st = H5Tcopy(H5T_C_S1);
            H5Tset_size(st, 4);
            nsp = H5Screate(H5S_SCALAR);
            nds = H5Dcreate2(f, ds_name.c_str(), st, nsp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            if (nds >= 0) H5Dwrite(nds, st, H5S_ALL, H5S_ALL, H5P_DEFAULT, "bad");
            H5Tclose(st);
        } else { // an empty dataset
            hsize_t zero[1] = {0};
            nsp = H5Screate_simple(1, zero, nullptr);
            nds = H5Dcreate2(f, ds_name.c_str(), H5T_NATIVE_DOUBLE, nsp, H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT);
        }
        if (nds >= 0) H5Dclose(nds);
        if (nsp >= 0) H5Sclose(nsp);
    }
    H5Fclose(f);
}

} // namespace gmix::fuzz
