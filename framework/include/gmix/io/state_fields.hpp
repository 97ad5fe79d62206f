#pragma once
// A component's checkpoint state as one declarative field list, walked both ways: the same
// function names every field once, and saving and loading cannot drift apart.
//
//   class MyObserver final : public gmix::CheckpointFields<MyObserver> {
//   public:
//       template <class S, class IO> static void state_fields(S& s, IO& io) {
//           io("t", s.t_);                       // Real, integers, bool, strings, Vec3,
//           io("height", s.h_);                  // std::vector of Real, float, Vec3, integers
//           io.rows("cycles", s.cycles_, [](auto& c, auto& col) {   // a vector of structs:
//               col("id", c.id);                                    // one column per member
//               col("t_start", c.t_start);
//           });
//           io.group("grid", s.grid_);           // a member with its own state_fields
//                                                // (rows: Real, integer and string members)
//       }
//   };
//
// S is const for saving (StateSaver) and not for loading (StateLoader). CheckpointFields
// (gmix/scene/component.hpp) gives save_state, load_state and checkpointable() from it.
#include <gmix/io/state.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace gmix {

namespace state_detail {
template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};
} // namespace state_detail

/// Writes fields to a StateWriter.
class StateSaver {
public:
    explicit StateSaver(StateWriter w) : w_(std::move(w)) {}
    static constexpr bool saving = true;

    void operator()(const std::string& key, const Real& v) { w_.put_real(key, v); }
    void operator()(const std::string& key, const std::string& v) { w_.put(key, v); }
    void operator()(const std::string& key, const Vec3& v) {
        w_.put(key, std::vector<Real>{v.x(), v.y(), v.z()});
    }
    template <class I>
    requires std::is_integral_v<I>
    void operator()(const std::string& key, const I& v) {
        w_.put_int(key, static_cast<std::int64_t>(v));
    }
    template <class T>
    requires(std::is_arithmetic_v<T> || std::is_same_v<T, Vec3>) void
    operator()(const std::string& key, const std::vector<T>& v) {
        if constexpr (std::is_same_v<T, bool>)
            w_.put(key, std::vector<std::int64_t>(v.begin(), v.end()));
        else
            w_.put(key, v);
    }
    /// Rows of equal-length vectors (e.g. a table of bins), stored flat with the row lengths.
    void operator()(const std::string& key, const std::vector<std::vector<Real>>& v) {
        std::vector<Real> flat;
        std::vector<std::int64_t> len;
        for (const auto& row : v) {
            flat.insert(flat.end(), row.begin(), row.end());
            len.push_back(static_cast<std::int64_t>(row.size()));
        }
        w_.put(key + "/values", flat);
        w_.put(key + "/lengths", len);
    }
    /// A member with its own static state_fields(S&, IO&), in the sub-group key.
    template <class T>
    void group(const std::string& key, const T& member) {
        StateSaver sub(w_.sub(key));
        T::state_fields(member, sub);
    }
    /// A vector of structs: f(row, col) names each member once with col(name, member); each
    /// member becomes one column (key/name), with the row count in key/rows.
    template <class T, class F>
    void rows(const std::string& key, const std::vector<T>& v, F&& f) {
        Columns c;
        for (const T& row : v) f(row, c);
        StateWriter g = w_.sub(key);
        g.put_int("rows", static_cast<std::int64_t>(v.size()));
        for (const auto& [name, col] : c.reals) g.put(name, col);
        for (const auto& [name, col] : c.ints) g.put(name, col);
        for (const auto& [name, col] : c.strings) g.put(name, col);
    }

private:
    struct Columns {
        std::map<std::string, std::vector<Real>> reals;
        std::map<std::string, std::vector<std::int64_t>> ints;
        std::map<std::string, std::string> strings; // one line per row
        void operator()(const std::string& name, const Real& v) { reals[name].push_back(v); }
        void operator()(const std::string& name, const std::string& v) {
            if (v.find('\n') != std::string::npos)
                throw Error("checkpoint column '" + name + "': a string with a line break");
            strings[name] += v + "\n";
        }
        template <class I>
        requires std::is_integral_v<I>
        void operator()(const std::string& name, const I& v) {
            ints[name].push_back(static_cast<std::int64_t>(v));
        }
    };
    StateWriter w_;
};

/// Reads fields back from a StateReader (each getter names the file and key when a record is
/// missing, of another type, or out of range).
class StateLoader {
public:
    explicit StateLoader(StateReader r) : r_(std::move(r)) {}
    static constexpr bool saving = false;

    void operator()(const std::string& key, Real& v) { v = r_.real(key); }
    void operator()(const std::string& key, std::string& v) { v = r_.string(key); }
    void operator()(const std::string& key, Vec3& v) {
        const auto x = r_.reals(key);
        if (x.size() != 3) r_.fail(key, "expected 3 values");
        v = Vec3(x[0], x[1], x[2]);
    }
    template <class I>
    requires std::is_integral_v<I>
    void operator()(const std::string& key, I& v) { v = narrow<I>(key, r_.integer(key)); }
    template <class T>
    requires(std::is_arithmetic_v<T> || std::is_same_v<T, Vec3>) void
    operator()(const std::string& key, std::vector<T>& v) {
        if constexpr (std::is_same_v<T, Real>)
            v = r_.reals(key);
        else if constexpr (std::is_same_v<T, float>)
            v = r_.floats(key);
        else if constexpr (std::is_same_v<T, Vec3>)
            v = r_.vec3s(key);
        else if constexpr (std::is_same_v<T, bool>) {
            const auto w = r_.ints(key);
            v.assign(w.size(), false);
            for (std::size_t k = 0; k < w.size(); ++k) v[k] = narrow<bool>(key, w[k]);
        } else
            v = r_.ints_as<T>(key);
    }
    void operator()(const std::string& key, std::vector<std::vector<Real>>& v) {
        const auto flat = r_.reals(key + "/values");
        const auto len = r_.ints(key + "/lengths");
        v.clear();
        std::size_t at = 0;
        for (const std::int64_t n : len) {
            if (n < 0 || at + static_cast<std::size_t>(n) > flat.size())
                r_.fail(key + "/lengths", "row lengths exceed the values");
            v.emplace_back(flat.begin() + static_cast<std::ptrdiff_t>(at),
                           flat.begin() + static_cast<std::ptrdiff_t>(at + n));
            at += static_cast<std::size_t>(n);
        }
        if (at != flat.size()) r_.fail(key + "/lengths", "row lengths do not add up to the values");
    }
    template <class T>
    void group(const std::string& key, T& member) {
        StateLoader sub(r_.sub(key));
        T::state_fields(member, sub);
    }
    template <class T, class F>
    void rows(const std::string& key, std::vector<T>& v, F&& f) {
        Columns c{r_.sub(key), {}, {}, 0, {}};
        const std::int64_t n = c.r.integer("rows");
        if (n < 0) c.r.fail("rows", "a negative row count");
        v.assign(static_cast<std::size_t>(n), T{});
        for (T& row : v) {
            f(row, c);
            ++c.k;
        }
    }

private:
    template <class I>
    I narrow(const std::string& key, std::int64_t x) const {
        const I v = static_cast<I>(x);
        if (static_cast<std::int64_t>(v) != x) r_.fail(key, "an integer out of range");
        return v;
    }
    struct Columns {
        StateReader r;
        std::map<std::string, std::vector<Real>> reals;
        std::map<std::string, std::vector<std::int64_t>> ints;
        std::size_t k = 0;
        template <class V>
        const V& column(std::map<std::string, V>& cache, const std::string& name) {
            auto it = cache.find(name);
            if (it == cache.end()) {
                V col;
                if constexpr (std::is_same_v<V, std::vector<Real>>)
                    col = r.reals(name);
                else
                    col = r.ints(name);
                if (static_cast<std::int64_t>(col.size()) != r.integer("rows"))
                    r.fail(name, "the column length differs from the row count");
                it = cache.emplace(name, std::move(col)).first;
            }
            return it->second;
        }
        std::map<std::string, std::vector<std::string>> strings;
        void operator()(const std::string& name, Real& v) { v = column(reals, name)[k]; }
        void operator()(const std::string& name, std::string& v) {
            auto it = strings.find(name);
            if (it == strings.end()) {
                std::vector<std::string> col;
                const std::string all = r.string(name);
                for (std::size_t a = 0, b; a < all.size(); a = b + 1) {
                    b = all.find('\n', a);
                    if (b == std::string::npos) b = all.size();
                    col.push_back(all.substr(a, b - a));
                }
                if (static_cast<std::int64_t>(col.size()) != r.integer("rows"))
                    r.fail(name, "the column length differs from the row count");
                it = strings.emplace(name, std::move(col)).first;
            }
            v = it->second[k];
        }
        template <class I>
        requires std::is_integral_v<I>
        void operator()(const std::string& name, I& v) {
            const std::int64_t x = column(ints, name)[k];
            v = static_cast<I>(x);
            if (static_cast<std::int64_t>(v) != x) r.fail(name, "an integer out of range");
        }
    };
    StateReader r_;
};

} // namespace gmix
