// ParticleStore and ContactStore.
#include <gmix/data/contact_store.hpp>
#include <gmix/data/particle_store.hpp>
#include <gmix/io/state_fields.hpp>

#include "parallel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace gmix {

void ParticleStore::permute(const std::vector<Index>& order) {
    auto apply = [&](auto& v) {
        if (v.empty()) return;
        using T = typename std::decay_t<decltype(v)>::value_type;
        std::vector<T> t(order.size());
        for (std::size_t k = 0; k < order.size(); ++k) t[k] = v[static_cast<std::size_t>(order[k])];
        v.swap(t);
    };
    apply(id);
    apply(x);
    apply(v);
    apply(f);
    apply(radius);
    apply(mass);
    apply(inv_mass);
    apply(species);
    apply(omega);
    apply(torque);
    apply(inertia);
    apply(inv_inertia);
    for (auto& [name, c] : extra_) {
        apply(c.real);
        apply(c.integer);
        apply(c.vec3);
    }
}

std::size_t ExtraColumn::bytes_per_particle() const {
    switch (type) {
    case ColumnType::real:
        return sizeof(Real);
    case ColumnType::integer:
        return sizeof(std::int64_t);
    case ColumnType::vec3:
        return sizeof(Vec3);
    }
    return 0;
}

void ParticleStore::resize(std::size_t n) {
    id.resize(n);
    x.resize(n, Vec3::Zero());
    v.resize(n, Vec3::Zero());
    f.resize(n, Vec3::Zero());
    radius.resize(n, 0);
    mass.resize(n, 0);
    inv_mass.resize(n, 0);
    species.resize(n, 0);
    if (rotation_) {
        omega.resize(n, Vec3::Zero());
        torque.resize(n, Vec3::Zero());
        inertia.resize(n, 0);
        inv_inertia.resize(n, 0);
    }
    for (auto& [name, c] : extra_) {
        if (c.type == ColumnType::real) c.real.resize(n, 0);
        if (c.type == ColumnType::integer) c.integer.resize(n, c.integer_fill);
        if (c.type == ColumnType::vec3) c.vec3.resize(n, Vec3::Zero());
    }
}

void ParticleStore::enable_rotation() {
    rotation_ = true;
    resize(size());
}

ExtraColumn& ParticleStore::add_column(const std::string& name, ColumnType type,
                                       const std::string& owner, std::int64_t fill) {
    auto it = extra_.find(name);
    if (it != extra_.end()) {
        if (it->second.type != type || it->second.integer_fill != fill)
            throw ConfigError(fmt::format("per-particle column '{}' is declared by '{}' and '{}' "
                                          "with different types",
                                          name, it->second.owner, owner));
        return it->second;
    }
    ExtraColumn& c = extra_[name];
    c.type = type;
    c.owner = owner;
    c.integer_fill = fill;
    resize(size());
    return c;
}

ExtraColumn* ParticleStore::column(const std::string& name) {
    auto it = extra_.find(name);
    return it == extra_.end() ? nullptr : &it->second;
}
const ExtraColumn* ParticleStore::column(const std::string& name) const {
    auto it = extra_.find(name);
    return it == extra_.end() ? nullptr : &it->second;
}

std::vector<std::pair<std::string, std::size_t>> ParticleStore::column_bytes() const {
    std::vector<std::pair<std::string, std::size_t>> out = {
        {"id", sizeof(std::int64_t)}, {"x", sizeof(Vec3)},
        {"v", sizeof(Vec3)},          {"f", sizeof(Vec3)},
        {"radius", sizeof(Real)},     {"mass", sizeof(Real)},
        {"inv_mass", sizeof(Real)},   {"species", sizeof(std::int32_t)}};
    if (rotation_) {
        out.push_back({"omega", sizeof(Vec3)});
        out.push_back({"torque", sizeof(Vec3)});
        out.push_back({"inertia", sizeof(Real)});
        out.push_back({"inv_inertia", sizeof(Real)});
    }
    for (const auto& [name, c] : extra_) out.push_back({name, c.bytes_per_particle()});
    return out;
}

namespace {
/// The per-particle columns of a checkpoint, named once for saving, loading and the length check
/// (the rotation columns only with rotation; the extra columns by name under columns/).
template <class S, class IO>
void particle_fields(S& P, IO& io, bool rotation) {
    io("id", P.id);
    io("x", P.x);
    io("v", P.v);
    io("f", P.f);
    io("radius", P.radius);
    io("mass", P.mass);
    io("inv_mass", P.inv_mass);
    io("species", P.species);
    if (rotation) {
        io("omega", P.omega);
        io("torque", P.torque);
        io("inertia", P.inertia);
        io("inv_inertia", P.inv_inertia);
    }
}

template <class Extra, class IO>
void extra_fields(Extra& extra, IO& io) {
    for (auto& [name, c] : extra) {
        const std::string key = "columns/" + name;
        if (c.type == ColumnType::real) io(key, c.real);
        if (c.type == ColumnType::integer) io(key, c.integer);
        if (c.type == ColumnType::vec3) io(key, c.vec3);
    }
}

/// Every loaded column must have one entry per particle.
struct LengthCheck {
    const StateReader& r;
    std::size_t n;
    template <class T>
    void operator()(const std::string& key, const std::vector<T>& v) const {
        if (v.size() != n) r.fail(key, fmt::format("{} entries, expected {}", v.size(), n));
    }
};
} // namespace

void ParticleStore::save(StateWriter& w) const {
    StateSaver io(w);
    particle_fields(*this, io, rotation_);
    w.put_int("rotation", rotation_ ? 1 : 0);
    extra_fields(extra_, io);
}

void ParticleStore::load(const StateReader& r) {
    if ((r.integer("rotation") != 0) != rotation_)
        r.fail("rotation", "the checkpoint and the config differ in rotation (compose the same "
                           "contact models)");
    StateLoader io(r);
    particle_fields(*this, io, rotation_);
    extra_fields(extra_, io);
    const LengthCheck check{r, id.size()};
    particle_fields(*this, check, rotation_);
    extra_fields(extra_, check);
}

// ---------------------------------------------------------------------------------------------

void ContactStore::save(StateWriter& w) const {
    std::vector<std::int64_t> k(key.size());
    for (std::size_t c = 0; c < key.size(); ++c) k[c] = static_cast<std::int64_t>(key[c]);
    w.put("key", k);
    w.put("i", i);
    w.put("j", j);
    w.put("element", element);
    w.put("touching", touching);
    for (std::size_t h = 0; h < specs_.size(); ++h) w.put("history/" + specs_[h].name, hist_[h]);
}

void ContactStore::load(const StateReader& r) {
    const auto k = r.ints("key");
    const std::size_t n = k.size();
    key.resize(n);
    for (std::size_t c = 0; c < n; ++c) key[c] = static_cast<std::uint64_t>(k[c]);
    i = r.ints_as<Index>("i");
    j = r.ints_as<Index>("j");
    element = r.ints_as<Index>("element");
    touching = r.ints_as<std::uint8_t>("touching");
    if (i.size() != n || j.size() != n || touching.size() != n ||
        (!element.empty() && element.size() != n))
        r.fail("key", "candidate columns of different lengths");
    for (std::size_t h = 0; h < specs_.size(); ++h) {
        const std::string nm = "history/" + specs_[h].name;
        hist_[h] = r.reals(nm);
        if (hist_[h].size() != n * static_cast<std::size_t>(specs_[h].width))
            r.fail(nm, fmt::format("{} values for {} contacts of width {}", hist_[h].size(), n,
                                   specs_[h].width));
    }
}

// ---------------------------------------------------------------------------------------------

void ContactStore::set_specs(const std::vector<HistorySpec>& specs) {
    if (specs.size() > static_cast<std::size_t>(kMaxHistory))
        throw ConfigError("too many contact history columns declared");
    specs_ = specs;
    hist_.assign(specs_.size(), {});
    scratch_.assign(specs_.size(), {});
    for (std::size_t h = 0; h < specs_.size(); ++h)
        hist_[h].assign(size() * static_cast<std::size_t>(specs_[h].width), 0.0);
}

std::size_t ContactStore::bytes_per_contact() const {
    std::size_t b = sizeof(std::uint64_t) + 3 * sizeof(Index) + sizeof(std::uint8_t);
    for (const auto& s : specs_) b += static_cast<std::size_t>(s.width) * sizeof(Real);
    return b;
}

void ContactStore::reset(std::size_t n, bool walls) {
    key.assign(n, 0);
    i.assign(n, 0);
    j.assign(n, 0);
    element.assign(n, walls ? 0 : -1);
    touching.assign(n, 0);
    for (std::size_t h = 0; h < specs_.size(); ++h)
        hist_[h].assign(n * static_cast<std::size_t>(specs_[h].width), 0.0);
}

void ContactStore::clear_history(std::size_t c) {
    for (std::size_t h = 0; h < specs_.size(); ++h) {
        const std::size_t w = static_cast<std::size_t>(specs_[h].width);
        std::fill_n(hist_[h].begin() + static_cast<std::ptrdiff_t>(c * w), w, 0.0);
    }
}

void ContactStore::renumber(const std::vector<Index>& new_of_old, bool walls) {
    const std::size_t n = key.size();
    for (std::size_t c = 0; c < n; ++c) {
        i[c] = new_of_old[static_cast<std::size_t>(i[c])];
        if (walls) {
            key[c] = (key[c] & ~std::uint64_t{0xffffffff}) | static_cast<std::uint64_t>(i[c]);
        } else {
            // the partner's id (the low half) does not change
            j[c] = new_of_old[static_cast<std::size_t>(j[c])];
            key[c] = (static_cast<std::uint64_t>(i[c]) << 32) | (key[c] & 0xffffffffu);
        }
    }
    perm_.resize(n);
    if (walls) {
        for (std::size_t c = 0; c < n; ++c) perm_[c] = c;
        std::sort(perm_.begin(), perm_.end(),
                  [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
    } else {
        // counting sort by i, then insertion sort by key within each i (a few entries): O(n)
        std::size_t np = 0;
        for (std::size_t c = 0; c < n; ++c) np = std::max(np, static_cast<std::size_t>(i[c]) + 1);
        std::vector<std::size_t> start(np + 1, 0);
        for (std::size_t c = 0; c < n; ++c) ++start[static_cast<std::size_t>(i[c]) + 1];
        for (std::size_t a = 0; a < np; ++a) start[a + 1] += start[a];
        std::vector<std::size_t> fill(start.begin(), start.end() - 1);
        for (std::size_t c = 0; c < n; ++c) perm_[fill[static_cast<std::size_t>(i[c])]++] = c;
        for (std::size_t a = 0; a < np; ++a)
            for (std::size_t u = start[a] + 1; u < start[a + 1]; ++u)
                for (std::size_t w = u; w > start[a] && key[perm_[w]] < key[perm_[w - 1]]; --w)
                    std::swap(perm_[w], perm_[w - 1]);
    }
    auto apply = [&](auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        std::vector<T> t(v.size());
        for (std::size_t c = 0; c < v.size(); ++c) t[c] = v[perm_[c]];
        v.swap(t);
    };
    apply(key);
    apply(i);
    apply(j);
    if (!element.empty()) apply(element);
    apply(touching);
    for (std::size_t h = 0; h < specs_.size(); ++h) {
        const std::size_t w = static_cast<std::size_t>(specs_[h].width);
        std::vector<Real> t(hist_[h].size());
        for (std::size_t c = 0; c < n; ++c)
            std::copy_n(hist_[h].begin() + static_cast<std::ptrdiff_t>(perm_[c] * w), w,
                        t.begin() + static_cast<std::ptrdiff_t>(c * w));
        hist_[h].swap(t);
    }
}

void ContactStore::replace(std::vector<std::uint64_t>& new_key, std::vector<Index>& new_i,
                           std::vector<Index>& new_j, std::vector<Index>& new_element) {
    // Keep the old lists to carry history over; both are sorted by key.
    old_key_.swap(key);
    old_i_.swap(i);
    old_j_.swap(j);
    old_e_.swap(element);
    old_touch_.swap(touching);
    key.swap(new_key);
    i.swap(new_i);
    j.swap(new_j);
    element.swap(new_element);
    const std::size_t n = key.size();
    touching.resize(n);
    // each thread merges its chunk of the new keys from the first old key not below the chunk's
    // first; a contact that persists through a rebuild keeps its touching flag (and, if
    // touching, its history)
    for (std::size_t h = 0; h < specs_.size(); ++h)
        scratch_[h].resize(n * static_cast<std::size_t>(specs_[h].width));
#pragma omp parallel if (n > par::kMinWork)
    {
        const auto [b0, b1] = par::chunk(n, par::thread_id(), par::team_size());
        std::size_t a = b0 < b1 ? static_cast<std::size_t>(
                                      std::lower_bound(old_key_.begin(), old_key_.end(), key[b0]) -
                                      old_key_.begin())
                                : 0;
        for (std::size_t b = b0; b < b1; ++b) {
            while (a < old_key_.size() && old_key_[a] < key[b]) ++a;
            const bool same = a < old_key_.size() && old_key_[a] == key[b];
            touching[b] = same ? old_touch_[a] : 0;
            for (std::size_t h = 0; h < specs_.size(); ++h) {
                const std::size_t w = static_cast<std::size_t>(specs_[h].width);
                Real* dst = scratch_[h].data() + b * w;
                if (same && old_touch_[a])
                    std::copy_n(hist_[h].data() + a * w, w, dst);
                else
                    std::fill_n(dst, w, 0.0);
            }
        }
    }
    for (std::size_t h = 0; h < specs_.size(); ++h) hist_[h].swap(scratch_[h]);
}

} // namespace gmix
