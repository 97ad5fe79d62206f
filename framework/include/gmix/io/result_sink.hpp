#pragma once
// ResultSink: the HDF5-backed output handed to observers (plugins do not include HDF5).
// Paths are '/'-separated; groups are created as needed. The file is written under a temporary
// name and renamed into place only when the run finishes, so an existing results file is never
// left half-written.
#include <gmix/core/types.hpp>

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace gmix {

class GMIX_API ResultSink {
public:
    /// Opens path + ".tmp" for writing; commit() renames it to path.
    explicit ResultSink(const std::string& path);
    ~ResultSink();
    ResultSink(const ResultSink&) = delete;
    ResultSink& operator=(const ResultSink&) = delete;

    /// Relative paths below are taken inside this group (e.g. "/observers/energy").
    void set_group(const std::string& group);
    /// 1-D or (rows x cols) dataset of doubles.
    void write(const std::string& path, std::span<const Real> data, std::size_t cols = 1);
    void write_int(const std::string& path, std::span<const std::int64_t> data);
    void write_string(const std::string& path, const std::string& text);
    /// A table: one 1-D dataset per column in group, plus a "columns" attribute.
    void write_table(const std::string& group, const std::vector<std::string>& names,
                     const std::vector<std::vector<Real>>& columns);
    void attr(const std::string& path, const std::string& key, Real value);
    void attr(const std::string& path, const std::string& key, const std::string& value);
    /// Reading back what was written so far (absolute or group-relative paths): an observer's
    /// finish() may use the results of observers that finished before it.
    bool has(const std::string& path, const std::string& key = "") const;
    std::vector<Real> read(const std::string& path) const;
    Real read_attr_real(const std::string& path, const std::string& key) const;
    std::string read_attr_string(const std::string& path, const std::string& key) const;
    /// Close, flush and rename into place.
    void commit();
    const std::string& path() const { return path_; }

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
    std::string path_;
};

/// Reading back (tests, offline tools).
GMIX_API std::vector<Real> read_dataset(const std::string& file, const std::string& path);
GMIX_API std::string read_string(const std::string& file, const std::string& path);
GMIX_API std::string read_attr_string(const std::string& file, const std::string& path,
                                      const std::string& key);
GMIX_API Real read_attr_real(const std::string& file, const std::string& path,
                             const std::string& key);

} // namespace gmix
