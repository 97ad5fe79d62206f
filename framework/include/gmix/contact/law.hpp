#pragma once
// Contact laws as plain structs, turned into contact plugins at compile time.
//
// A law is a struct with its parameters and a force() on one contact:
//
//   struct Hooke {
//       static constexpr const char* name = "hooke";      // the law's name in the registry
//       static constexpr unsigned slots = gmix::slot_normal;
//       Hooke(gmix::Params& p, const gmix::LawSetup&)
//           : k(p.get<gmix::Real>("k", gmix::gt(0), "spring stiffness (N/m)")) {}
//       void force(gmix::ContactBatch& b, const gmix::Contact& c) const {
//           b.fn[c.k] += k * b.overlap[c.k];
//       }
//       // the time scales for the time-step advisor, or instead a stated reason for none:
//       // static constexpr const char* no_time_scales = "why";
//       gmix::TimeScales time_scales(gmix::Real v) const;
//       gmix::Real k;
//   };
//   GMIX_PLUGIN("hooke", "1.0.0", GMIX_LAWS("hooke", "linear spring", Hooke));
//
// GMIX_LAWS(NAME, SUMMARY, Law1, Law2, ...) composes several laws into one plugin: one pass over
// the batch, the laws called in the order given for every contact, so a fused model equals the
// same laws composed as separate slot plugins bit for bit. The registry knows which laws a model
// is made of (ComponentInfo::parts: the laws' names).
//
// Optional members a law may have (detected at compile time):
//   // c.root = sqrt(R* delta) and c.rootm = sqrt(c.root m*), computed once per contact:
//   static constexpr bool needs_root = true;
//   static std::vector<gmix::PairKey> pair_keys();  // its keys in the shared 'pairs:' list
//   bool active() const;   // false: the law is off in this config (its slots, requirements and
//                          // force are skipped; decided after construction, pairs included)
//   void declare(gmix::Requirements&) const;   // rotation, history, published pair tables
//   void bind(const gmix::BindContext&);       // build per-pair tables
//   gmix::Real energy(const gmix::ContactBatch&, const gmix::Contact&) const;  // stored energy (J)
//   std::string report() const;                // one line in the start-up report
//
// A model may derive from LawModel to add a fused particle-pair pass (ContactModel::fuses_pairs,
// compute_pairs): the hertz_mindlin plugin's hertz_mindlin_rolling is the example.
#include <gmix/config/params.hpp>
#include <gmix/contact/batch.hpp>
#include <gmix/core/exact_sum.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/component.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace gmix {

// ------------------------------------------------------------------ per species-pair values

/// One key a law accepts in the 'pairs:' list, with its bound and doc.
struct PairKey {
    const char* key;
    const char* doc;
    Bound bound;
};

/// A real-valued key of a law, declared once: get() reads it from the law's block, pair() is the
/// same key in the 'pairs:' list, and pair_table() below builds its per-pair table from it.
struct LawKey {
    const char* key;
    Real def;
    Bound bound;
    const char* doc;      // in the law's block
    const char* pair_doc; // in a 'pairs:' entry (nullptr: not a per-pair key)
    Real get(Params& p) const { return p.get<Real>(key, def, bound, doc); }
    PairKey pair() const { return {key, pair_doc, bound}; }
};

/// One entry of 'pairs:': two species and the values given for them.
struct PairOverride {
    std::vector<std::string> species;
    std::vector<std::pair<std::string, Real>> values;
    std::string where;
};

/// Reads 'pairs: [{species: [a, b], <key>: value, ...}]' for the given keys.
inline std::vector<PairOverride> parse_pairs(Params& p, const std::vector<PairKey>& keys) {
    std::vector<PairOverride> out;
    for (Params q : p.list("pairs", "per species-pair overrides")) {
        PairOverride o;
        o.species = q.get<std::vector<std::string>>("species", any(), "[species_a, species_b]");
        if (!q.describing() && o.species.size() != 2)
            q.fail_key("species", "expected two species names [a, b]");
        for (const auto& k : keys)
            if (auto v = q.maybe<Real>(k.key, k.bound, k.doc)) o.values.push_back({k.key, *v});
        o.where = q.where();
        out.push_back(o);
    }
    return out;
}

/// A symmetric n_species^2 table (index species_i * n + species_j): def everywhere, then the
/// values of key given in the overrides. Unknown species names are a ConfigError.
inline std::vector<Real> pair_table(const BindContext& ctx, Real def,
                                    const std::vector<PairOverride>& overrides,
                                    const std::string& key) {
    const std::size_t ns = ctx.n_species();
    std::vector<Real> t(ns * ns, def);
    for (const auto& o : overrides) {
        const int a = ctx.species_id(o.species[0]), b = ctx.species_id(o.species[1]);
        if (a < 0 || b < 0)
            throw ConfigError("unknown species in pairs: [" + o.species[0] + ", " + o.species[1] +
                              "] in " + o.where);
        for (const auto& [k, v] : o.values)
            if (k == key) {
                t[static_cast<std::size_t>(a) * ns + static_cast<std::size_t>(b)] = v;
                t[static_cast<std::size_t>(b) * ns + static_cast<std::size_t>(a)] = v;
            }
    }
    return t;
}

/// The same for a declared key, its law-wide value def.
inline std::vector<Real> pair_table(const BindContext& ctx, Real def,
                                    const std::vector<PairOverride>& overrides, const LawKey& key) {
    return pair_table(ctx, def, overrides, std::string(key.key));
}

/// Whether any entry of 'pairs:' gives key a value above zero.
inline bool any_pair_positive(const std::vector<PairOverride>& overrides, const LawKey& key) {
    for (const auto& o : overrides)
        for (const auto& [k, v] : o.values)
            if (k == key.key && v > 0) return true;
    return false;
}

// ------------------------------------------------------------------ the law interface

/// What the composing template hands a law's constructor.
struct LawSetup {
    /// The law shares its key block with other laws (a fused model): a law whose key names
    /// collide with another law's reads prefixed names then.
    bool fused = false;
    /// The block's 'pairs:' list, parsed once for all composed laws after their constructors
    /// ran; read it in bind().
    const std::vector<PairOverride>* pairs = nullptr;
};

/// One contact as a law sees it: k indexes the batch arrays, pair the per-pair tables.
struct Contact {
    std::size_t k = 0;
    std::size_t pair = 0;
    Real root = 0;  // sqrt(R* delta) (m) when a composed law declares needs_root, else 0
    Real rootm = 0; // sqrt(root m*) (m kg^1/2), the dashpots' shared root, with root
};

namespace detail {
template <class L>
concept law_declares = requires(const L& l, Requirements& r) {
    l.declare(r);
};
template <class L>
concept law_binds = requires(L& l, const BindContext& c) {
    l.bind(c);
};
template <class L>
concept law_energy = requires(const L& l, const ContactBatch& b, const Contact& c) {
    { l.energy(b, c) } -> std::convertible_to<Real>;
};
template <class L>
concept law_reports = requires(const L& l) {
    { l.report() } -> std::convertible_to<std::string>;
};
template <class L>
concept law_pair_keys = requires {
    { L::pair_keys() } -> std::convertible_to<std::vector<PairKey>>;
};
template <class L>
concept law_time_scales = requires(const L& l, Real v) {
    { l.time_scales(v) } -> std::convertible_to<TimeScales>;
};
template <class L>
concept law_no_time_scales = requires {
    { L::no_time_scales } -> std::convertible_to<const char*>;
};
template <class L>
concept law_switchable = requires(const L& l) {
    { l.active() } -> std::convertible_to<bool>;
};
template <class L>
bool law_active(const L& l) {
    if constexpr (law_switchable<L>)
        return l.active();
    else
        return true;
}
template <class L>
constexpr bool law_needs_root() {
    if constexpr (requires { L::needs_root; })
        return L::needs_root;
    else
        return false;
}
template <class L>
concept contact_law = requires(const L& l, ContactBatch& b, const Contact& c, Params& p,
                               const LawSetup& s) {
    { L::slots } -> std::convertible_to<unsigned>;
    { L::name } -> std::convertible_to<const char*>;
    l.force(b, c);
    L(p, s);
}
&&(law_time_scales<L> || law_no_time_scales<L>);

template <class... L>
constexpr bool disjoint_slots() {
    unsigned seen = 0;
    bool ok = true;
    ((ok = ok && (seen & L::slots) == 0, seen |= L::slots), ...);
    return ok;
}

/// The laws' names joined by spaces, at compile time (a component's parts).
template <class... L>
struct JoinedNames {
    static constexpr std::size_t size() {
        return ((std::char_traits<char>::length(L::name) + 1) + ...);
    }
    static constexpr std::array<char, size()> make() {
        std::array<char, size()> a{};
        std::size_t at = 0;
        auto one = [&](const char* s) {
            if (at > 0) a[at++] = ' ';
            for (; *s; ++s) a[at++] = *s;
        };
        (one(L::name), ...);
        return a; // the last byte stays 0
    }
    static constexpr std::array<char, size()> text = make();
};

/// The time scales of several laws as one: the shortest times, the fastest coupled mode.
inline void merge_time_scales(TimeScales& into, const TimeScales& t) {
    into.rayleigh = std::min(into.rayleigh, t.rayleigh);
    into.coupled_omega = std::max(into.coupled_omega, t.coupled_omega);
    if (t.collision < into.collision) {
        into.collision = t.collision;
        into.overlap_ratio = t.overlap_ratio;
    }
    if (!t.detail.empty()) into.detail += (into.detail.empty() ? "" : "; ") + t.detail;
}
} // namespace detail

/// A contact plugin made of laws, called in the given order for each contact in one pass.
template <class... Laws>
requires(sizeof...(Laws) > 0 && (detail::contact_law<Laws> && ...)) class LawModel
    : public ContactModel {
    static_assert(detail::disjoint_slots<Laws...>(), "two composed laws fill the same slot");
    static constexpr bool kRoot = (detail::law_needs_root<Laws>() || ...);

public:
    static constexpr unsigned kSlots = (Laws::slots | ...);
    /// The laws' names, space-separated (the registry's ComponentInfo::parts).
    static constexpr const char* kParts = detail::JoinedNames<Laws...>::text.data();

    explicit LawModel(Params& p) : laws_{Laws(p, LawSetup{sizeof...(Laws) > 1, &pairs_})...} {
        std::vector<PairKey> keys;
        auto add = [&]<class L>() {
            if constexpr (detail::law_pair_keys<L>)
                for (const PairKey& k : L::pair_keys()) {
                    bool dup = false;
                    for (const PairKey& e : keys) dup = dup || std::string(e.key) == k.key;
                    if (!dup) keys.push_back(k);
                }
        };
        (add.template operator()<Laws>(), ...);
        if (!keys.empty()) pairs_ = parse_pairs(p, keys);
    }

    unsigned slots() const override {
        unsigned s = 0;
        std::apply(
            [&](const Laws&... l) { ((s |= detail::law_active(l) ? Laws::slots : 0u), ...); },
            laws_);
        return s;
    }

    void declare(Requirements& r) const override {
        std::apply(
            [&](const Laws&... l) {
                auto one = [&](const auto& law) {
                    if constexpr (detail::law_declares<std::decay_t<decltype(law)>>)
                        if (detail::law_active(law)) law.declare(r);
                };
                (one(l), ...);
            },
            laws_);
    }

    void bind(const BindContext& ctx) override {
        std::apply(
            [&](Laws&... l) {
                auto one = [&](auto& law) {
                    if constexpr (detail::law_binds<std::decay_t<decltype(law)>>)
                        if (detail::law_active(law)) law.bind(ctx);
                };
                (one(l), ...);
            },
            laws_);
    }

    // flatten: every law's force() and what it calls is inlined into this one loop (the
    // compiler's heuristics otherwise leave helpers such as a Coulomb cap out of line once
    // several laws share the loop: 6 % of the contact phase on the stirred bed)
    [[gnu::flatten]] void compute(ContactBatch& b) const override {
        std::apply(
            [&](const Laws&... l) {
                const std::array<bool, sizeof...(Laws)> on{detail::law_active(l)...};
                auto call = [&]<std::size_t I, class L>(const L& law, const Contact& c) {
                    if constexpr (detail::law_switchable<L>) {
                        if (on[I]) law.force(b, c);
                    } else {
                        law.force(b, c);
                    }
                };
                for_each_contact(b, [&](std::size_t k) {
                    Contact c;
                    c.k = k;
                    c.pair = static_cast<std::size_t>(b.pair[k]);
                    if constexpr (kRoot) {
                        c.root = std::sqrt(b.rstar[k] * b.overlap[k]);
                        c.rootm = std::sqrt(c.root * b.mstar[k]);
                    }
                    [&]<std::size_t... I>(std::index_sequence<I...>) {
                        (call.template operator()<I>(l, c), ...);
                    }
                    (std::index_sequence_for<Laws...>{});
                });
            },
            laws_);
    }

    Real potential_energy(const ContactBatch& b) const override {
        ExactSum e; // exact: independent of the order of the contacts
        add_potential_energy(b, nullptr, e);
        return e.value();
    }
    bool exact_energy() const override { return true; }

    void add_potential_energy(const ContactBatch& b, const std::uint8_t* count,
                              ExactSum& e) const override {
        std::apply(
            [&](const Laws&... l) {
                auto one = [&](const auto& law) {
                    if constexpr (detail::law_energy<std::decay_t<decltype(law)>>)
                        for (std::size_t k = 0; k < b.n && detail::law_active(law); ++k) {
                            if (count && !count[k]) continue;
                            Contact c;
                            c.k = k;
                            c.pair = static_cast<std::size_t>(b.pair[k]);
                            if constexpr (kRoot) c.root = std::sqrt(b.rstar[k] * b.overlap[k]);
                            e.add(law.energy(b, c));
                        }
                };
                (one(l), ...);
            },
            laws_);
    }

    TimeScales time_scales(Real v) const override {
        TimeScales t;
        std::string why;
        std::apply(
            [&](const Laws&... l) {
                auto one = [&](const auto& law) {
                    using L = std::decay_t<decltype(law)>;
                    if constexpr (detail::law_time_scales<L>)
                        detail::merge_time_scales(t, law.time_scales(v));
                    else
                        why += (why.empty() ? "" : "; ") + std::string(L::no_time_scales);
                };
                (one(l), ...);
            },
            laws_);
        if (!t.defined()) t.none_because = why;
        return t;
    }

    std::string report() const override {
        std::string r;
        std::apply(
            [&](const Laws&... l) {
                auto one = [&](const auto& law) {
                    if constexpr (detail::law_reports<std::decay_t<decltype(law)>>) {
                        if (!detail::law_active(law)) return;
                        const std::string s = law.report();
                        if (!s.empty()) r += (r.empty() ? "" : "\n") + s;
                    }
                };
                (one(l), ...);
            },
            laws_);
        return r;
    }

protected:
    /// The composed laws after bind (a model that adds a fused pass reads their tables).
    const std::tuple<Laws...>& laws() const { return laws_; }

private:
    std::vector<PairOverride> pairs_; // constructed before the laws that point at it
    std::tuple<Laws...> laws_;
};

} // namespace gmix

/// A contact plugin component made of laws: GMIX_LAWS("name", "summary", Law1, Law2, ...).
#define GMIX_LAWS(NAME, SUMMARY, ...)                                                              \
    gmix_component_desc {                                                                          \
        (::gmix::detail::check_kind<::gmix::ContactModel, ::gmix::LawModel<__VA_ARGS__>>(),        \
         GMIX_KIND_CONTACT),                                                                       \
            NAME, ::gmix::LawModel<__VA_ARGS__>::kSlots, SUMMARY,                                  \
            &::gmix::detail::create_component<::gmix::LawModel<__VA_ARGS__>>,                      \
            &::gmix::detail::destroy_component<::gmix::LawModel<__VA_ARGS__>>,                     \
            ::gmix::LawModel<__VA_ARGS__>::kParts                                                  \
    }
