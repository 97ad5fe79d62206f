#pragma once
// Params: a typed, path-aware view of one configuration node. Plugins never see yaml-cpp.
//
//   mu_ = p.get<Real>("mu_s", 0.5, gmix::ge(0.0), "Coulomb sliding friction coefficient (-)");
//
// Every get records the key (so unknown keys can be reported) and, in describe mode, its type,
// default, constraint and doc string. Errors name file:line:col, the key path and the component.
#include <gmix/core/types.hpp>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gmix {

/// Numeric constraint on a value.
struct Bound {
    enum class Kind { none, ge, gt, le, lt, range, range_open_lo };
    Kind kind = Kind::none;
    Real lo = 0, hi = 0;
    GMIX_API bool ok(Real v) const;
    GMIX_API std::string text() const; // e.g. ">= 0", "in (0, 1]"
};
inline Bound any() {
    return {};
}
inline Bound ge(Real v) {
    return {Bound::Kind::ge, v, 0};
}
inline Bound gt(Real v) {
    return {Bound::Kind::gt, v, 0};
}
inline Bound le(Real v) {
    return {Bound::Kind::le, 0, v};
}
inline Bound lt(Real v) {
    return {Bound::Kind::lt, 0, v};
}
/// lo <= v <= hi
inline Bound in_range(Real lo, Real hi) {
    return {Bound::Kind::range, lo, hi};
}
/// lo < v <= hi
inline Bound in_range_open_lo(Real lo, Real hi) {
    return {Bound::Kind::range_open_lo, lo, hi};
}

/// One key as recorded in describe mode (and for the generated reference docs).
struct KeyDoc {
    std::string path;  // dotted path relative to the component node
    std::string type;  // real, int, bool, string, vec3, list<real>, choice, map, list<map>
    std::string def;   // default as YAML text, or "(required)"
    std::string check; // constraint text or choices
    std::string doc;
};

class GMIX_API Params {
public:
    struct Impl;
    Params();
    explicit Params(std::shared_ptr<Impl> impl);
    ~Params();
    Params(const Params&);
    Params& operator=(const Params&);

    /// Optional key with a default.
    template <class T>
    T get(std::string_view key, const T& def, Bound b = {}, std::string_view doc = "");
    /// Required key.
    template <class T>
    T get(std::string_view key, Bound b, std::string_view doc);
    /// Optional key without a default: empty when absent.
    template <class T>
    std::optional<T> maybe(std::string_view key, Bound b = {}, std::string_view doc = "");

    /// A string from a fixed set of choices (first = default when def is empty).
    std::string choice(std::string_view key, std::string_view def,
                       const std::vector<std::string>& choices, std::string_view doc = "");

    /// A key that is one of some words or else a number (SI units), e.g. split: midplane |
    /// mass_median | 0.07. Returns the word, or "" with value set to the number, parsed as every
    /// real-valued key is (finite, no trailing text) and checked against b.
    std::string word_or_real(std::string_view key, std::string_view def,
                             const std::vector<std::string>& words, Real& value, Bound b = {},
                             std::string_view doc = "");

    bool has(std::string_view key) const;
    /// Sub-map (a missing key gives an empty map, so its defaults apply).
    Params child(std::string_view key, std::string_view doc = "");
    /// List of maps under key (missing: empty list).
    std::vector<Params> list(std::string_view key, std::string_view doc = "");
    /// If this node is a sequence: its map elements.
    std::vector<Params> elements();
    bool is_sequence() const;
    bool is_map() const;
    bool is_scalar() const;
    /// Scalar text of this node (for "model: name" style nodes).
    std::string scalar() const;
    /// Keys present in the node (maps only), in file order.
    std::vector<std::string> keys() const;

    /// Mark a key as consumed without reading it (e.g. "model").
    void consume(std::string_view key);
    /// Throws for keys that no get() read, here and in all children created from this node.
    void finish() const;

    /// Error at this node: "<msg> in <path> (<component>) at <file>:<line>:<col>"
    [[noreturn]] void fail(std::string_view msg) const;
    /// Error at a key of this node (falls back to the node's position).
    [[noreturn]] void fail_key(std::string_view key, std::string_view msg) const;
    /// "<path> (<component>) at <file>:<line>:<col>" for this node.
    std::string where() const;
    std::string path() const;
    std::string file() const;
    /// Set the component label used in messages (e.g. "hertz").
    void set_component(std::string_view name);

    bool describing() const;
    /// The keys recorded so far (describe mode records every key with its doc).
    const std::vector<KeyDoc>& docs() const;

    /// Parse a YAML document (from a file or a string). file names the origin in messages.
    static Params from_file(const std::string& path);
    static Params from_string(const std::string& text, const std::string& file = "<string>");
    /// A Params that records keys and returns defaults (gmix describe).
    static Params describe_mode(const std::string& component);
    /// The configuration with every default that was used filled in, as YAML text.
    std::string resolved_yaml() const;
    /// The same without some dotted keys (e.g. "time.end"): what must match for a restart.
    std::string resolved_yaml_without(const std::vector<std::string>& dotted_keys) const;
    /// The original text of the document.
    std::string source_text() const;
    /// The document as given, with the --set overrides applied and no defaults added, as YAML
    /// text (comments are not kept).
    std::string config_yaml() const;
    /// Apply "a.b.c=value" (value parsed as YAML) to the document root. Throws ConfigError.
    void set_override(const std::string& assignment);

    std::shared_ptr<Impl> impl() const { return impl_; }

private:
    std::shared_ptr<Impl> impl_;
};

/// Levenshtein distance, used for "did you mean".
GMIX_API std::size_t edit_distance(std::string_view a, std::string_view b);
/// The closest candidate within a sensible distance, or empty.
GMIX_API std::string nearest(std::string_view word, const std::vector<std::string>& candidates);

} // namespace gmix
