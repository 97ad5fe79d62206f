// Params: typed, path-aware configuration access on top of yaml-cpp (private to the kernel).
#include <gmix/config/params.hpp>

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace gmix {

Error::~Error() = default;
ConfigError::~ConfigError() = default;
PluginError::~PluginError() = default;
RuntimeError::~RuntimeError() = default;

bool Bound::ok(Real v) const {
    switch (kind) {
    case Kind::none:
        return true;
    case Kind::ge:
        return v >= lo;
    case Kind::gt:
        return v > lo;
    case Kind::le:
        return v <= hi;
    case Kind::lt:
        return v < hi;
    case Kind::range:
        return v >= lo && v <= hi;
    case Kind::range_open_lo:
        return v > lo && v <= hi;
    }
    return true;
}

std::string Bound::text() const {
    switch (kind) {
    case Kind::none:
        return "";
    case Kind::ge:
        return fmt::format(">= {}", lo);
    case Kind::gt:
        return fmt::format("> {}", lo);
    case Kind::le:
        return fmt::format("<= {}", hi);
    case Kind::lt:
        return fmt::format("< {}", hi);
    case Kind::range:
        return fmt::format("in [{}, {}]", lo, hi);
    case Kind::range_open_lo:
        return fmt::format("in ({}, {}]", lo, hi);
    }
    return "";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string nearest(std::string_view word, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t best_d = std::string::npos;
    for (const auto& c : candidates) {
        const std::size_t d = edit_distance(word, c);
        if (d < best_d) {
            best_d = d;
            best = c;
        }
    }
    const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
    return best_d <= limit ? best : std::string{};
}

// ---------------------------------------------------------------------------------------------

struct Document {
    std::string file;
    std::string text;
    YAML::Node root;
    YAML::Node resolved;
    std::vector<KeyDoc> docs;
    /// values put in by --set, with their assignment: errors name the --set, not the file
    std::vector<std::pair<YAML::Node, std::string>> overrides;
};

struct Params::Impl {
    std::shared_ptr<Document> doc;
    YAML::Node node;     // original (may be undefined/null: all defaults)
    YAML::Node resolved; // mirror in the resolved document
    std::string path;    // dotted path from the root ("" = root)
    std::string component;
    std::string doc_prefix; // describe mode: path relative to the component
    bool describe = false;
    YAML::Mark mark = YAML::Mark::null_mark();
    std::set<std::string> read;
    std::vector<std::shared_ptr<Impl>> children;
};

namespace {

std::string join_path(const std::string& a, std::string_view b) {
    if (a.empty()) return std::string(b);
    return a + "." + std::string(b);
}

YAML::Node lookup(const YAML::Node& n, std::string_view key) {
    if (!n.IsDefined() || !n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& c = n;
    YAML::Node v = c[std::string(key)]; // a zombie node when absent: never hand that out
    if (!v.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    return v;
}

bool present(const YAML::Node& n) {
    return n.IsDefined() && !n.IsNull();
}

std::string fmt_real(Real v) {
    return fmt::format("{}", v);
}

template <class T>
struct Traits;
template <>
struct Traits<Real> {
    static constexpr const char* name = "real";
    static std::string text(Real v) { return fmt_real(v); }
};
template <>
struct Traits<std::int64_t> {
    static constexpr const char* name = "int";
    static std::string text(std::int64_t v) { return std::to_string(v); }
};
template <>
struct Traits<int> {
    static constexpr const char* name = "int";
    static std::string text(int v) { return std::to_string(v); }
};
template <>
struct Traits<bool> {
    static constexpr const char* name = "bool";
    static std::string text(bool v) { return v ? "true" : "false"; }
};
template <>
struct Traits<std::string> {
    static constexpr const char* name = "string";
    static std::string text(const std::string& v) { return "'" + v + "'"; }
};
template <>
struct Traits<Vec3> {
    static constexpr const char* name = "vec3";
    static std::string text(const Vec3& v) {
        return fmt::format("[{}, {}, {}]", fmt_real(v.x()), fmt_real(v.y()), fmt_real(v.z()));
    }
};
template <>
struct Traits<std::vector<Real>> {
    static constexpr const char* name = "list<real>";
    static std::string text(const std::vector<Real>& v) {
        std::string s = "[";
        for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + fmt_real(v[k]);
        return s + "]";
    }
};
template <>
struct Traits<std::vector<Vec3>> {
    static constexpr const char* name = "list<vec3>";
    static std::string text(const std::vector<Vec3>& v) {
        return v.empty() ? "[]" : fmt::format("[{} entries]", v.size());
    }
};
template <>
struct Traits<std::vector<std::string>> {
    static constexpr const char* name = "list<string>";
    static std::string text(const std::vector<std::string>& v) {
        std::string s = "[";
        for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + v[k];
        return s + "]";
    }
};

YAML::Node to_node(Real v) {
    return YAML::Node(v);
}
YAML::Node to_node(std::int64_t v) {
    return YAML::Node(static_cast<long long>(v));
}
YAML::Node to_node(int v) {
    return YAML::Node(v);
}
YAML::Node to_node(bool v) {
    return YAML::Node(v);
}
YAML::Node to_node(const std::string& v) {
    return YAML::Node(v);
}
YAML::Node to_node(const Vec3& v) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (int k = 0; k < 3; ++k) n.push_back(v[k]);
    n.SetStyle(YAML::EmitterStyle::Flow);
    return n;
}
YAML::Node to_node(const std::vector<Real>& v) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (Real x : v) n.push_back(x);
    n.SetStyle(YAML::EmitterStyle::Flow);
    return n;
}
YAML::Node to_node(const std::vector<Vec3>& v) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (const auto& x : v) n.push_back(to_node(x));
    return n;
}
YAML::Node to_node(const std::vector<std::string>& v) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (const auto& x : v) n.push_back(x);
    n.SetStyle(YAML::EmitterStyle::Flow);
    return n;
}

bool looks_like_unit(const std::string& s) {
    // "5 mm", "1e-3m", "20 rpm": a number followed by letters.
    std::size_t k = 0;
    while (k < s.size() && (std::isdigit(static_cast<unsigned char>(s[k])) || s[k] == '.' ||
                            s[k] == '-' || s[k] == '+' || s[k] == 'e' || s[k] == 'E'))
        ++k;
    if (k == 0) return false;
    while (k < s.size() && s[k] == ' ') ++k;
    return k < s.size() && std::isalpha(static_cast<unsigned char>(s[k]));
}

} // namespace

Params::Params() = default;
Params::Params(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
Params::~Params() = default;
Params::Params(const Params&) = default;
Params& Params::operator=(const Params&) = default;

std::string Params::path() const {
    return impl_->path.empty() ? "<root>" : impl_->path;
}
std::string Params::file() const {
    return impl_->doc->file;
}
bool Params::describing() const {
    return impl_->describe;
}
const std::vector<KeyDoc>& Params::docs() const {
    return impl_->doc->docs;
}
void Params::set_component(std::string_view name) {
    impl_->component = std::string(name);
}

/// The --set assignment that put node n (or a node inside its value) into the document.
static const std::string* set_of(const Document& d, const YAML::Node& n) {
    if (!n.IsDefined()) return nullptr;
    for (const auto& [node, assignment] : d.overrides)
        if (node.is(n)) return &assignment;
    return nullptr;
}

/// "path (component) at file:line:col", or "... from --set '...'" for a value from --set
/// (its marks count within the --set text, not the file).
static std::string where_of(const Params::Impl& im, const YAML::Mark& m, const YAML::Node& n) {
    std::string s = im.path.empty() ? std::string("the top level") : im.path;
    if (!im.component.empty()) s += " (" + im.component + ")";
    const std::string* a = set_of(*im.doc, n);
    if (!a) a = set_of(*im.doc, im.node);
    if (a)
        s += fmt::format(" from --set '{}'", *a);
    else if (m.line >= 0)
        s += fmt::format(" at {}:{}:{}", im.doc->file, m.line + 1, m.column + 1);
    else
        s += fmt::format(" in {}", im.doc->file);
    return s;
}

std::string Params::where() const {
    return where_of(*impl_, impl_->mark, impl_->node);
}

void Params::fail(std::string_view msg) const {
    throw ConfigError(fmt::format("{} in {}", msg, where()));
}

void Params::fail_key(std::string_view key, std::string_view msg) const {
    YAML::Node v = lookup(impl_->node, key);
    YAML::Mark m = v.IsDefined() ? v.Mark() : impl_->mark;
    if (const std::string* a = set_of(*impl_->doc, v)) {
        std::string s = impl_->path.empty() ? std::string("the top level") : impl_->path;
        if (!impl_->component.empty()) s += " (" + impl_->component + ")";
        throw ConfigError(fmt::format("'{}' in {} from --set '{}': {}", key, s, *a, msg));
    }
    throw ConfigError(fmt::format("'{}' in {}: {}", key, where_of(*impl_, m, v), msg));
}

bool Params::has(std::string_view key) const {
    return present(lookup(impl_->node, key));
}
bool Params::is_sequence() const {
    return impl_->node.IsDefined() && impl_->node.IsSequence();
}
bool Params::is_map() const {
    return impl_->node.IsDefined() && impl_->node.IsMap();
}
bool Params::is_scalar() const {
    return impl_->node.IsDefined() && impl_->node.IsScalar();
}
std::string Params::scalar() const {
    return is_scalar() ? impl_->node.Scalar() : std::string();
}

std::vector<std::string> Params::keys() const {
    std::vector<std::string> out;
    if (!is_map()) return out;
    for (auto it = impl_->node.begin(); it != impl_->node.end(); ++it)
        out.push_back(it->first.as<std::string>());
    return out;
}

void Params::consume(std::string_view key) {
    impl_->read.insert(std::string(key));
}

namespace {
void record(Params::Impl& im, std::string_view key, const char* type, const std::string& def,
            const std::string& check, std::string_view doc) {
    if (!im.describe) return;
    KeyDoc d{join_path(im.doc_prefix, key), type, def, check, std::string(doc)};
    for (auto& e : im.doc->docs)
        if (e.path == d.path) return;
    im.doc->docs.push_back(std::move(d));
}

void require_map(const Params& p, const Params::Impl& im) {
    if (present(im.node) && !im.node.IsMap())
        p.fail("expected a map of keys (key: value), got a " +
               std::string(im.node.IsSequence() ? "list" : "single value"));
}

template <class T>
T convert(const Params& p, const YAML::Node& v, std::string_view key);

Real to_real(const Params& p, const YAML::Node& v, std::string_view key) {
    if (!v.IsScalar()) p.fail_key(key, "expected a number (SI units)");
    const std::string s = v.Scalar();
    Real r = 0;
    try {
        r = v.as<double>();
    } catch (const YAML::Exception&) {
        if (looks_like_unit(s))
            p.fail_key(key, fmt::format("expected a plain number in SI units, got '{}' (gmix "
                                        "takes SI units only: write e.g. 0.005 for 5 mm)",
                                        s));
        p.fail_key(key, fmt::format("expected a number, got '{}'", s));
    }
    if (!std::isfinite(r)) p.fail_key(key, fmt::format("expected a finite number, got '{}'", s));
    return r;
}

template <>
Real convert<Real>(const Params& p, const YAML::Node& v, std::string_view key) {
    return to_real(p, v, key);
}
template <>
std::int64_t convert<std::int64_t>(const Params& p, const YAML::Node& v, std::string_view key) {
    if (!v.IsScalar()) p.fail_key(key, "expected an integer");
    try {
        return v.as<long long>();
    } catch (const YAML::Exception&) {
    }
    Real r = 0;
    try {
        r = v.as<double>();
    } catch (const YAML::Exception&) {
        p.fail_key(key, fmt::format("expected an integer, got '{}'", v.Scalar()));
    }
    if (!std::isfinite(r) || r != std::floor(r) || std::fabs(r) > 9.0e15)
        p.fail_key(key, fmt::format("expected an integer, got '{}'", v.Scalar()));
    return static_cast<std::int64_t>(r);
}
template <>
int convert<int>(const Params& p, const YAML::Node& v, std::string_view key) {
    const std::int64_t x = convert<std::int64_t>(p, v, key);
    if (x > 2147483647 || x < -2147483647) p.fail_key(key, "integer out of range");
    return static_cast<int>(x);
}
template <>
bool convert<bool>(const Params& p, const YAML::Node& v, std::string_view key) {
    if (!v.IsScalar()) p.fail_key(key, "expected true or false");
    try {
        return v.as<bool>();
    } catch (const YAML::Exception&) {
        p.fail_key(key, fmt::format("expected true or false, got '{}'", v.Scalar()));
    }
}
template <>
std::string convert<std::string>(const Params& p, const YAML::Node& v, std::string_view key) {
    if (!v.IsScalar()) p.fail_key(key, "expected a string");
    return v.Scalar();
}
template <>
Vec3 convert<Vec3>(const Params& p, const YAML::Node& v, std::string_view key) {
    if (!v.IsSequence() || v.size() != 3)
        p.fail_key(key, "expected a list of three numbers [x, y, z] (SI units)");
    Vec3 r;
    for (int k = 0; k < 3; ++k) r[k] = to_real(p, v[k], key);
    return r;
}
template <>
std::vector<Real> convert<std::vector<Real>>(const Params& p, const YAML::Node& v,
                                             std::string_view key) {
    if (!v.IsSequence()) p.fail_key(key, "expected a list of numbers [a, b, ...]");
    std::vector<Real> r;
    for (std::size_t k = 0; k < v.size(); ++k) r.push_back(to_real(p, v[k], key));
    return r;
}
template <>
std::vector<Vec3> convert<std::vector<Vec3>>(const Params& p, const YAML::Node& v,
                                             std::string_view key) {
    if (!v.IsSequence()) p.fail_key(key, "expected a list of [x, y, z] triples");
    std::vector<Vec3> r;
    for (std::size_t k = 0; k < v.size(); ++k) r.push_back(convert<Vec3>(p, v[k], key));
    return r;
}
template <>
std::vector<std::string> convert<std::vector<std::string>>(const Params& p, const YAML::Node& v,
                                                           std::string_view key) {
    if (v.IsScalar()) return {v.Scalar()};
    if (!v.IsSequence()) p.fail_key(key, "expected a list of strings");
    std::vector<std::string> r;
    for (std::size_t k = 0; k < v.size(); ++k) {
        if (!v[k].IsScalar()) p.fail_key(key, "expected a list of strings");
        r.push_back(v[k].Scalar());
    }
    return r;
}

template <class T>
void check_bound(const Params& p, std::string_view key, const T& v, const Bound& b) {
    if constexpr (std::is_same_v<T, Real> || std::is_same_v<T, std::int64_t> ||
                  std::is_same_v<T, int>) {
        if (!b.ok(static_cast<Real>(v)))
            p.fail_key(key, fmt::format("must be {}, got {}", b.text(), v));
    } else if constexpr (std::is_same_v<T, Vec3>) {
        for (int k = 0; k < 3; ++k)
            if (!b.ok(v[k]))
                p.fail_key(key, fmt::format("every component must be {}, got {}", b.text(), v[k]));
    } else if constexpr (std::is_same_v<T, std::vector<Vec3>>) {
        for (const auto& x : v)
            for (int k = 0; k < 3; ++k)
                if (!b.ok(x[k]))
                    p.fail_key(key,
                               fmt::format("every component must be {}, got {}", b.text(), x[k]));
    } else if constexpr (std::is_same_v<T, std::vector<Real>>) {
        for (Real x : v)
            if (!b.ok(x))
                p.fail_key(key, fmt::format("every entry must be {}, got {}", b.text(), x));
    }
}

} // namespace

template <class T>
T Params::get(std::string_view key, const T& def, Bound b, std::string_view doc) {
    Impl& im = *impl_;
    record(im, key, Traits<T>::name, Traits<T>::text(def), b.text(), doc);
    im.read.insert(std::string(key));
    if (im.describe) return def;
    require_map(*this, im);
    YAML::Node v = lookup(im.node, key);
    if (!present(v)) {
        im.resolved[std::string(key)] = to_node(def);
        return def;
    }
    T r = convert<T>(*this, v, key);
    check_bound(*this, key, r, b);
    return r;
}

template <class T>
T Params::get(std::string_view key, Bound b, std::string_view doc) {
    Impl& im = *impl_;
    record(im, key, Traits<T>::name, "(required)", b.text(), doc);
    im.read.insert(std::string(key));
    if (im.describe) return T{};
    require_map(*this, im);
    YAML::Node v = lookup(im.node, key);
    if (!present(v)) {
        std::string hint = doc.empty() ? std::string() : fmt::format(" ({})", doc);
        fail(fmt::format("missing required key '{}'{}", key, hint));
    }
    T r = convert<T>(*this, v, key);
    check_bound(*this, key, r, b);
    return r;
}

template <class T>
std::optional<T> Params::maybe(std::string_view key, Bound b, std::string_view doc) {
    Impl& im = *impl_;
    record(im, key, Traits<T>::name, "(none)", b.text(), doc);
    im.read.insert(std::string(key));
    if (im.describe) return std::nullopt;
    require_map(*this, im);
    YAML::Node v = lookup(im.node, key);
    if (!present(v)) return std::nullopt;
    T r = convert<T>(*this, v, key);
    check_bound(*this, key, r, b);
    return r;
}

#define GMIX_INSTANTIATE(T)                                                                        \
    template GMIX_API T Params::get<T>(std::string_view, const T&, Bound, std::string_view);       \
    template GMIX_API T Params::get<T>(std::string_view, Bound, std::string_view);                 \
    template GMIX_API std::optional<T> Params::maybe<T>(std::string_view, Bound, std::string_view);
GMIX_INSTANTIATE(Real)
GMIX_INSTANTIATE(std::int64_t)
GMIX_INSTANTIATE(int)
GMIX_INSTANTIATE(bool)
GMIX_INSTANTIATE(std::string)
GMIX_INSTANTIATE(Vec3)
GMIX_INSTANTIATE(std::vector<Real>)
GMIX_INSTANTIATE(std::vector<std::string>)
GMIX_INSTANTIATE(std::vector<Vec3>)
#undef GMIX_INSTANTIATE

std::string Params::choice(std::string_view key, std::string_view def,
                           const std::vector<std::string>& choices, std::string_view doc) {
    Impl& im = *impl_;
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c;
    const std::string d = def.empty() ? choices.front() : std::string(def);
    record(im, key, "choice", d, list, doc);
    im.read.insert(std::string(key));
    if (im.describe) return d;
    require_map(*this, im);
    YAML::Node v = lookup(im.node, key);
    if (!present(v)) {
        im.resolved[std::string(key)] = d;
        return d;
    }
    const std::string s = convert<std::string>(*this, v, key);
    if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
        const std::string n = nearest(s, choices);
        fail_key(key, fmt::format("'{}' is not one of {}{}", s, list,
                                  n.empty() ? "" : fmt::format("; did you mean '{}'?", n)));
    }
    return s;
}

std::string Params::word_or_real(std::string_view key, std::string_view def,
                                 const std::vector<std::string>& words, Real& value, Bound b,
                                 std::string_view doc) {
    Impl& im = *impl_;
    std::string list, text; // list for messages; text for the reference's table (no '|')
    for (const auto& w : words) {
        list += w + " | ";
        text += w + ", ";
    }
    list += "a number";
    text += "or a number";
    record(im, key, "word or real", std::string(def), text, doc);
    im.read.insert(std::string(key));
    if (im.describe) return std::string(def);
    require_map(*this, im);
    YAML::Node v = lookup(im.node, key);
    if (!present(v)) {
        im.resolved[std::string(key)] = std::string(def);
        return std::string(def);
    }
    if (v.IsScalar() && std::find(words.begin(), words.end(), v.Scalar()) != words.end())
        return v.Scalar();
    if (v.IsScalar()) {
        try {
            (void)v.as<double>();
        } catch (const YAML::Exception&) {
            const std::string n = nearest(v.Scalar(), words);
            fail_key(key, fmt::format("expected {}, got '{}'{}", list, v.Scalar(),
                                      n.empty() ? "" : fmt::format("; did you mean '{}'?", n)));
        }
    }
    value = to_real(*this, v, key);
    check_bound(*this, key, value, b);
    return "";
}

Params Params::child(std::string_view key, std::string_view doc) {
    Impl& im = *impl_;
    record(im, key, "map", "", "", doc);
    im.read.insert(std::string(key));
    auto c = std::make_shared<Impl>();
    c->doc = im.doc;
    c->path = join_path(im.path, key);
    c->component = im.component;
    c->doc_prefix = join_path(im.doc_prefix, key);
    c->describe = im.describe;
    if (!im.describe) {
        require_map(*this, im);
        c->node = lookup(im.node, key);
        c->mark = c->node.IsDefined() ? c->node.Mark() : im.mark;
        c->resolved = im.resolved[std::string(key)];
    }
    im.children.push_back(c);
    return Params(c);
}

std::vector<Params> Params::list(std::string_view key, std::string_view doc) {
    Impl& im = *impl_;
    record(im, key, "list<map>", "[]", "", doc);
    im.read.insert(std::string(key));
    std::vector<Params> out;
    if (im.describe) {
        auto c = std::make_shared<Impl>();
        c->doc = im.doc;
        c->describe = true;
        c->doc_prefix = join_path(im.doc_prefix, key) + "[]";
        c->component = im.component;
        im.children.push_back(c);
        out.emplace_back(c);
        return out;
    }
    require_map(*this, im);
    YAML::Node v = lookup(im.node, key);
    if (!present(v)) return out;
    if (!v.IsSequence()) fail_key(key, "expected a list (- item per line, or [a, b])");
    YAML::Node rv = im.resolved[std::string(key)];
    for (std::size_t k = 0; k < v.size(); ++k) {
        auto c = std::make_shared<Impl>();
        c->doc = im.doc;
        c->path = fmt::format("{}[{}]", join_path(im.path, key), k);
        c->component = im.component;
        c->node = v[k];
        c->mark = v[k].Mark();
        c->resolved = rv[k];
        im.children.push_back(c);
        out.emplace_back(c);
    }
    return out;
}

std::vector<Params> Params::elements() {
    Impl& im = *impl_;
    std::vector<Params> out;
    if (!is_sequence()) return out;
    for (std::size_t k = 0; k < im.node.size(); ++k) {
        auto c = std::make_shared<Impl>();
        c->doc = im.doc;
        c->path = fmt::format("{}[{}]", im.path, k);
        c->component = im.component;
        c->node = im.node[k];
        c->mark = im.node[k].Mark();
        c->resolved = im.resolved[k];
        im.children.push_back(c);
        out.emplace_back(c);
    }
    return out;
}

void Params::finish() const {
    const Impl& im = *impl_;
    if (im.describe) return;
    if (im.node.IsDefined() && im.node.IsMap()) {
        std::vector<std::string> known(im.read.begin(), im.read.end());
        for (auto it = im.node.begin(); it != im.node.end(); ++it) {
            const std::string k = it->first.as<std::string>();
            if (im.read.count(k)) continue;
            const std::string n = nearest(k, known);
            std::string hint;
            if (!n.empty())
                hint = fmt::format("; did you mean '{}'?", n);
            else if (!known.empty()) {
                std::string all;
                for (const auto& s : known) all += (all.empty() ? "" : ", ") + s;
                hint = "; valid keys: " + all;
            }
            throw ConfigError(fmt::format("unknown key '{}' in {}{}", k,
                                          where_of(im, it->first.Mark(), it->first), hint));
        }
    }
    for (const auto& c : im.children) Params(c).finish();
}

namespace {
std::shared_ptr<Params::Impl> make_root(std::shared_ptr<Document> d) {
    auto im = std::make_shared<Params::Impl>();
    im->doc = d;
    im->node = d->root;
    im->resolved = d->resolved;
    im->mark = d->root.IsDefined() ? d->root.Mark() : YAML::Mark::null_mark();
    return im;
}

std::string yaml_error(const std::string& file, const YAML::Exception& e) {
    return fmt::format("malformed YAML in {}:{}:{}: {} (check indentation, colons and brackets "
                       "around that place)",
                       file, e.mark.line + 1, e.mark.column + 1, e.msg);
}
} // namespace

namespace {
/// Line and column (1-based) of byte offset k in text.
std::pair<std::size_t, std::size_t> line_col(const std::string& text, std::size_t k) {
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < k && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            col = 1;
        } else {
            ++col;
        }
    }
    return {line, col};
}

/// Refuse NUL bytes and invalid UTF-8 (they would be copied into every output).
void check_text(const std::string& text, const std::string& file) {
    const auto* u = reinterpret_cast<const unsigned char*>(text.data());
    const std::size_t n = text.size();
    for (std::size_t k = 0; k < n;) {
        const unsigned char c = u[k];
        if (c == 0) {
            const auto [l, col] = line_col(text, k);
            throw ConfigError(fmt::format("{}:{}:{}: a NUL byte: this is not a text file (a "
                                          "configuration is YAML text)",
                                          file, l, col));
        }
        std::size_t len = c < 0x80           ? 1
                          : (c >> 5) == 0x6  ? 2
                          : (c >> 4) == 0xe  ? 3
                          : (c >> 3) == 0x1e ? 4
                                             : 0;
        bool ok = len > 0 && k + len <= n;
        for (std::size_t j = 1; ok && j < len; ++j) ok = (u[k + j] >> 6) == 0x2;
        if (!ok) {
            const auto [l, col] = line_col(text, k);
            throw ConfigError(fmt::format("{}:{}:{}: invalid UTF-8 byte 0x{:02x}; save the file "
                                          "as UTF-8",
                                          file, l, col, static_cast<unsigned>(c)));
        }
        k += len;
    }
}

/// Refuse duplicate keys in any map (YAML forbids them; yaml-cpp would keep the first). A node
/// reached again through an alias is checked once (nodes are told apart by their position in
/// the text), so alias bombs cost their size in the file, not their expansion.
void check_duplicates(const YAML::Node& n, const std::string& file,
                      std::set<std::pair<int, int>>& done) {
    if (!n.IsMap() && !n.IsSequence()) return;
    if (!done.insert({n.Mark().line, n.Mark().column}).second) return;
    if (n.IsMap()) {
        std::vector<std::pair<std::string, YAML::Mark>> seen;
        for (const auto& kv : n) {
            if (kv.first.IsMap() || kv.first.IsSequence())
                throw ConfigError(fmt::format(
                    "{}:{}:{}: a key is a {} ('? ...' or '{{...}}: ...'); keys are plain names "
                    "such as 'radius'",
                    file, kv.first.Mark().line + 1, kv.first.Mark().column + 1,
                    kv.first.IsMap() ? "map" : "list"));
            if (kv.first.IsScalar()) {
                const std::string k = kv.first.Scalar();
                for (const auto& [s, m] : seen)
                    if (s == k)
                        throw ConfigError(fmt::format(
                            "{}:{}:{}: duplicate key '{}' (first at line {}): YAML keeps one of "
                            "them silently; remove the other",
                            file, kv.first.Mark().line + 1, kv.first.Mark().column + 1, k,
                            m.line + 1));
                seen.push_back({k, kv.first.Mark()});
            }
            check_duplicates(kv.second, file, done);
        }
    } else {
        for (const auto& v : n) check_duplicates(v, file, done);
    }
}
} // namespace

namespace {
/// Counts the parser's events and stops at a budget: yaml-cpp 0.7 never returns on some short
/// inputs (a ',' outside [ ] and { }, e.g. ", a" or "'x',"), emitting null nodes forever. Valid
/// YAML gives fewer events than characters, so 4 per character (+100) is never reached by one.
struct EventBudget final : YAML::EventHandler {
    std::size_t left;
    YAML::Mark last = YAML::Mark::null_mark();
    explicit EventBudget(std::size_t n) : left(n) {}
    void tick(const YAML::Mark& m) {
        if (m.line >= 0) last = m;
        if (left-- == 0) throw std::length_error("budget");
    }
    void OnDocumentStart(const YAML::Mark& m) override { tick(m); }
    void OnDocumentEnd() override { tick(YAML::Mark::null_mark()); }
    void OnNull(const YAML::Mark& m, YAML::anchor_t) override { tick(m); }
    void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { tick(m); }
    void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  const std::string&) override {
        tick(m);
    }
    void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {
        tick(m);
    }
    void OnSequenceEnd() override { tick(YAML::Mark::null_mark()); }
    void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {
        tick(m);
    }
    void OnMapEnd() override { tick(YAML::Mark::null_mark()); }
};

/// Parse text once with the event budget before the real load (which has no such guard).
/// Returns an empty string, or where the parser stopped making progress.
std::string yaml_runaway(const std::string& text) {
    std::istringstream in(text);
    EventBudget b(4 * text.size() + 100);
    try {
        YAML::Parser p(in);
        while (p.HandleNextDocument(b)) {
        }
    } catch (const std::length_error&) {
        return b.last.line >= 0 ? fmt::format("{}:{}", b.last.line + 1, b.last.column + 1) : "?";
    }
    return {};
}
} // namespace

Params Params::from_string(const std::string& text, const std::string& file) {
    auto d = std::make_shared<Document>();
    d->file = file;
    d->text = text;
    check_text(text, file);
    try {
        if (const std::string at = yaml_runaway(text); !at.empty())
            throw ConfigError(fmt::format("{}:{}: the YAML parser makes no progress here (a ',' "
                                          "outside [ ] and {{ }}?); fix the line",
                                          file, at));
        std::vector<YAML::Node> docs = YAML::LoadAll(text);
        if (docs.size() > 1)
            throw ConfigError(fmt::format("{}:{}: a second YAML document ('---'): a "
                                          "configuration is one document; remove it or put it "
                                          "in its own file",
                                          file, docs[1].Mark().line + 1));
        d->root = docs.empty() ? YAML::Node() : docs.front();
        std::set<std::pair<int, int>> done;
        check_duplicates(d->root, file, done);
    } catch (const YAML::DeepRecursion& e) {
        throw ConfigError(fmt::format("{}:{}:{}: the YAML nesting is too deep (more than the "
                                      "parser's limit of about 2000 levels; a configuration "
                                      "needs a few): check the brackets and indentation",
                                      file, e.mark.line + 1, e.mark.column + 1));
    } catch (const YAML::Exception& e) {
        throw ConfigError(yaml_error(file, e));
    }
    if (d->root.IsDefined() && !d->root.IsNull() && !d->root.IsMap())
        throw ConfigError(fmt::format("{}: the configuration must be a map of top-level keys "
                                      "(e.g. 'time:', 'particles:'), not a list or a value",
                                      file));
    if (!d->root.IsDefined() || d->root.IsNull()) d->root = YAML::Node(YAML::NodeType::Map);
    d->resolved = YAML::Clone(d->root);
    return Params(make_root(d));
}

Params Params::from_file(const std::string& path) {
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (!ec && std::filesystem::is_directory(st))
        throw ConfigError(fmt::format("configuration file '{}' is a directory; give the YAML file "
                                      "in it",
                                      path));
    if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) &&
        st.type() != std::filesystem::file_type::fifo)
        throw ConfigError(
            fmt::format("configuration file '{}' is not a regular file (a device?)", path));
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw ConfigError(fmt::format("cannot open configuration file '{}': no such file or not "
                                      "readable (check the path)",
                                      path));
    constexpr std::size_t kMax = 16u << 20; // 16 MiB: far above any scene file
    std::string text;
    char buf[65536];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
        text.append(buf, static_cast<std::size_t>(in.gcount()));
        if (text.size() > kMax)
            throw ConfigError(fmt::format("configuration file '{}' is larger than 16 MiB: not a "
                                          "scene file (particle data belong in a data file, "
                                          "placement: file)",
                                          path));
    }
    return from_string(text, path);
}

Params Params::describe_mode(const std::string& component) {
    auto d = std::make_shared<Document>();
    d->file = "<describe>";
    auto im = std::make_shared<Impl>();
    im->doc = d;
    im->describe = true;
    im->component = component;
    return Params(im);
}

std::string Params::resolved_yaml() const {
    YAML::Emitter e;
    e << impl_->doc->resolved;
    return std::string(e.c_str()) + "\n";
}

std::string Params::resolved_yaml_without(const std::vector<std::string>& dotted_keys) const {
    YAML::Node root = YAML::Clone(impl_->doc->resolved);
    for (const auto& k : dotted_keys) {
        std::vector<std::string> parts;
        std::stringstream ss(k);
        for (std::string s; std::getline(ss, s, '.');) parts.push_back(s);
        if (parts.empty()) continue;
        YAML::Node n = root;
        bool found = true;
        for (std::size_t q = 0; q + 1 < parts.size() && found; ++q) {
            if (!n.IsMap() || !n[parts[q]]) {
                found = false;
                break;
            }
            n.reset(n[parts[q]]);
        }
        if (found && n.IsMap() && n[parts.back()]) n.remove(parts.back());
    }
    YAML::Emitter e;
    e << root;
    return std::string(e.c_str()) + "\n";
}

std::string Params::config_yaml() const {
    YAML::Emitter e;
    e << impl_->doc->root;
    return std::string(e.c_str()) + "\n";
}

std::string Params::source_text() const {
    return impl_->doc->text;
}

namespace {
/// The entry of a list addressed by one --set path component: an index, or the entry whose
/// name: (else, if unique, whose model:) equals it.
std::size_t list_entry(const YAML::Node& list, const std::string& part, const std::string& arg,
                       const std::string& where) {
    const bool digits = !part.empty() && std::all_of(part.begin(), part.end(),
                                                     [](char c) { return c >= '0' && c <= '9'; });
    if (digits) {
        std::size_t idx = 0;
        try {
            idx = std::stoul(part);
        } catch (...) {
            idx = std::numeric_limits<std::size_t>::max();
        }
        if (idx >= list.size())
            throw ConfigError(fmt::format("--set '{}': {} has {} entries (0 to {}), there is no "
                                          "entry {}",
                                          arg, where, list.size(),
                                          list.size() ? list.size() - 1 : 0, part));
        return idx;
    }
    std::vector<std::size_t> by_name, by_model;
    std::vector<std::string> names;
    for (std::size_t k = 0; k < list.size(); ++k) {
        const YAML::Node e = list[k];
        if (!e.IsMap()) continue;
        std::string n, m;
        try {
            if (e["name"] && e["name"].IsScalar()) n = e["name"].as<std::string>();
            if (e["model"] && e["model"].IsScalar()) m = e["model"].as<std::string>();
        } catch (const YAML::Exception&) {
        }
        if (!n.empty()) names.push_back(n);
        if (n == part) by_name.push_back(k);
        if (m == part) by_model.push_back(k);
    }
    if (by_name.size() == 1) return by_name[0];
    if (by_name.empty() && by_model.size() == 1) return by_model[0];
    if (by_name.size() > 1 || by_model.size() > 1)
        throw ConfigError(fmt::format("--set '{}': {} has {} entries named or of model '{}'; "
                                      "address it by its index",
                                      arg, where, std::max(by_name.size(), by_model.size()), part));
    throw ConfigError(fmt::format("--set '{}': {} is a list; give an index (0 to {}){}", arg, where,
                                  list.size() ? list.size() - 1 : 0,
                                  names.empty()
                                      ? std::string(" or a model name")
                                      : fmt::format(" or a name ({})", fmt::join(names, ", "))));
}
} // namespace

/// Record node v of a --set value and every node inside it (keys included); at most 10^5
/// nodes (a --set value with aliases could otherwise expand without bound).
static void remember_override(std::vector<std::pair<YAML::Node, std::string>>& out,
                              const YAML::Node& v, const std::string& assignment,
                              std::size_t& budget) {
    if (budget == 0) return;
    --budget;
    out.emplace_back(v, assignment);
    if (v.IsMap())
        for (const auto& kv : v) {
            out.emplace_back(kv.first, assignment);
            remember_override(out, kv.second, assignment, budget);
        }
    else if (v.IsSequence())
        for (const auto& e : v) remember_override(out, e, assignment, budget);
}

void Params::set_override(const std::string& assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        throw ConfigError(fmt::format("--set '{}': expected key.path=value", assignment));
    const std::string key = assignment.substr(0, eq);
    const std::string value = assignment.substr(eq + 1);
    YAML::Node val;
    try {
        if (!yaml_runaway(value).empty())
            throw ConfigError(fmt::format("--set '{}': the value is not valid YAML (a ',' outside "
                                          "[ ] and {{ }}?)",
                                          assignment));
        val = YAML::Load(value);
        std::set<std::pair<int, int>> done;
        check_duplicates(val, fmt::format("--set '{}'", assignment), done);
    } catch (const YAML::Exception& e) {
        throw ConfigError(
            fmt::format("--set '{}': the value is not valid YAML ({})", assignment, e.msg));
    }
    std::vector<std::string> parts;
    std::stringstream ss(key);
    for (std::string s; std::getline(ss, s, '.');) parts.push_back(s);
    for (const auto& p : parts)
        if (p.empty())
            throw ConfigError(
                fmt::format("--set '{}': empty component in the key path '{}'", assignment, key));
    // resolve list entries once, in the document as given (names do not change)
    std::vector<std::string> path;
    {
        YAML::Node cur = YAML::Clone(impl_->doc->root);
        std::string where = "the top level";
        for (std::size_t k = 0; k < parts.size(); ++k) {
            std::string p = parts[k];
            if (cur && cur.IsSequence()) {
                p = std::to_string(list_entry(cur, parts[k], assignment, where));
                cur.reset(cur[std::stoul(p)]);
            } else if (cur && cur.IsMap()) {
                const YAML::Node next = cur[p];
                cur.reset(next);
            } else if (cur && !cur.IsNull() && k < parts.size()) {
                throw ConfigError(fmt::format("--set '{}': {} is a value, not a block; '{}' "
                                              "cannot be set inside it",
                                              assignment, where, parts[k]));
            } else {
                cur.reset(YAML::Node());
            }
            path.push_back(p);
            where = "'" + fmt::format("{}", fmt::join(path, ".")) + "'";
        }
    }
    for (YAML::Node root : {impl_->doc->root, impl_->doc->resolved}) {
        YAML::Node cur = root;
        for (std::size_t k = 0; k + 1 < path.size(); ++k) {
            if (cur.IsSequence()) {
                const std::size_t idx = std::stoul(path[k]);
                if (idx >= cur.size()) break; // resolved document not built yet
                YAML::Node next = cur[idx];
                cur.reset(next);
            } else {
                YAML::Node next = cur[path[k]];
                cur.reset(next);
            }
        }
        const YAML::Node v = YAML::Clone(val);
        if (cur.IsSequence()) {
            const std::size_t idx = std::stoul(path.back());
            if (idx < cur.size()) cur[idx] = v;
        } else {
            cur[path.back()] = v;
        }
        if (root.is(impl_->doc->root)) {
            std::size_t budget = 100000;
            remember_override(impl_->doc->overrides, v, assignment, budget);
        }
    }
}

} // namespace gmix
