#pragma once
// Checkpoint state: named records that components write in save_state() and read back in
// load_state(). A record is a flat array of doubles, 64-bit integers, floats, or a string; the
// kernel stores them (HDF5, one dataset per record) and checks what is read back. Keys are
// relative to the component's own group, e.g. "series/t".
#include <gmix/core/types.hpp>

#include <map>
#include <span>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace gmix {

using StateRecord =
    std::variant<std::vector<Real>, std::vector<std::int64_t>, std::vector<float>, std::string>;
using StateMap = std::map<std::string, StateRecord>;

class GMIX_API StateWriter {
public:
    StateWriter(StateMap& map, std::string prefix) : map_(&map), prefix_(std::move(prefix)) {}
    /// A writer for a sub-group (keys prefix/name/...).
    StateWriter sub(const std::string& name) const { return {*map_, prefix_ + name + "/"}; }

    void put(const std::string& key, std::span<const Real> v);
    void put(const std::string& key, std::span<const float> v);
    void put(const std::string& key, std::span<const std::int64_t> v);
    void put(const std::string& key, std::span<const Vec3> v);
    void put(const std::string& key, const std::string& s);
    void put_real(const std::string& key, Real v) { put(key, std::span<const Real>(&v, 1)); }
    void put_int(const std::string& key, std::int64_t v) {
        put(key, std::span<const std::int64_t>(&v, 1));
    }
    /// Any other integer vector (int, uint8, size_t, ...), stored as int64.
    template <class I>
    requires std::is_integral_v<I> &&
        (!std::is_same_v<I, std::int64_t>)void put(const std::string& key,
                                                   const std::vector<I>& v) {
        std::vector<std::int64_t> w(v.begin(), v.end());
        put(key, std::span<const std::int64_t>(w));
    }
    void put(const std::string& key, const std::vector<Real>& v) {
        put(key, std::span<const Real>(v));
    }
    void put(const std::string& key, const std::vector<float>& v) {
        put(key, std::span<const float>(v));
    }
    void put(const std::string& key, const std::vector<std::int64_t>& v) {
        put(key, std::span<const std::int64_t>(v));
    }
    void put(const std::string& key, const std::vector<Vec3>& v) {
        put(key, std::span<const Vec3>(v));
    }

private:
    StateMap* map_;
    std::string prefix_;
};

class GMIX_API StateReader {
public:
    StateReader(const StateMap& map, std::string prefix, std::string file = {})
        : map_(&map), prefix_(std::move(prefix)), file_(std::move(file)) {}
    StateReader sub(const std::string& name) const { return {*map_, prefix_ + name + "/", file_}; }
    bool has(const std::string& key) const;

    /// Each getter throws Error naming the checkpoint file and key when the record is missing
    /// or of another type (a checkpoint of another version or composition).
    std::vector<Real> reals(const std::string& key) const;
    std::vector<float> floats(const std::string& key) const;
    std::vector<std::int64_t> ints(const std::string& key) const;
    std::vector<Vec3> vec3s(const std::string& key) const;
    std::string string(const std::string& key) const;
    Real real(const std::string& key) const;
    std::int64_t integer(const std::string& key) const;
    /// An integer vector into any integer type (range-checked).
    template <class I>
    requires std::is_integral_v<I> std::vector<I> ints_as(const std::string& key)
    const {
        const auto w = ints(key);
        std::vector<I> v(w.size());
        for (std::size_t k = 0; k < w.size(); ++k) {
            v[k] = static_cast<I>(w[k]);
            if (static_cast<std::int64_t>(v[k]) != w[k]) fail(key, "an integer out of range");
        }
        return v;
    }
    /// Throws Error(file: checkpoint record 'key': what).
    [[noreturn]] void fail(const std::string& key, const std::string& what) const;
    const std::string& file() const { return file_; }

private:
    const StateRecord& get(const std::string& key) const;
    const StateMap* map_;
    std::string prefix_, file_;
};

} // namespace gmix
