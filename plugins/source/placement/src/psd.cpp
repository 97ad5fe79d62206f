#include "psd.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gmix {

namespace {
constexpr Real kPi6 = std::numbers::pi / 6;

Real class_weight(const Psd::Class& c, bool approx) {
    if (c.a == c.b) return c.dq / (c.a * c.a * c.a);
    if (approx) return c.dq / ((c.b * c.b + c.a * c.a) * (c.b + c.a) / 4);
    return c.dq / (c.b - c.a) * (1 / (c.a * c.a) - 1 / (c.b * c.b)) / 2;
}

/// Mean d^3 inside a class for the number density used for sampling.
Real class_mean_d3(const Psd::Class& c, bool approx) {
    if (c.a == c.b) return c.a * c.a * c.a;
    if (approx) return (std::pow(c.b, 4) - std::pow(c.a, 4)) / (4 * (c.b - c.a)); // uniform in d
    return (c.b - c.a) / ((1 / (c.a * c.a) - 1 / (c.b * c.b)) / 2);               // density ~ d^-3
}

Real draw(const Psd::Class& c, bool approx, Real u) {
    if (c.a == c.b) return c.a;
    if (approx) return c.a + u * (c.b - c.a);
    const Real ia = 1 / (c.a * c.a), ib = 1 / (c.b * c.b);
    return 1 / std::sqrt(ia - u * (ia - ib));
}

void normalise(Psd& p) {
    Real w = 0;
    for (auto& c : p.classes) w += class_weight(c, p.mercury_approx);
    for (auto& c : p.classes) c.p = class_weight(c, p.mercury_approx) / w;
}
} // namespace

Psd Psd::from_table(const std::vector<Real>& d_in, const std::vector<Real>& q_in, Real s,
                    const std::string& lower, const std::string& upper, const std::string& conv) {
    if (d_in.size() != q_in.size() || d_in.size() < 2)
        throw ConfigError("psd: d and Q3 need the same number (>= 2) of entries");
    for (std::size_t k = 1; k < d_in.size(); ++k)
        if (!(d_in[k] > d_in[k - 1]) || !(q_in[k] >= q_in[k - 1]))
            throw ConfigError("psd: d must increase and Q3 must not decrease");
    std::vector<Real> d, q;
    for (std::size_t k = 0; k < d_in.size(); ++k) {
        d.push_back(d_in[k] * s);
        q.push_back(q_in[k]);
    }
    if (q.front() > 0) {
        if (lower == "linear") {
            const Real d0 = 2 * d[0] - d[1];
            if (!(d0 > 0))
                throw ConfigError("psd: the linear lower tail 2 d_1 - d_2 is not positive");
            d.insert(d.begin(), d0);
            q.insert(q.begin(), 0.0);
        } else { // clip: rescale so that the first point holds Q3 = 0
            const Real q0 = q.front();
            for (auto& x : q) x = (x - q0) / (1 - q0);
        }
    }
    Psd p;
    p.mercury_approx = conv == "mercury_approx";
    for (std::size_t k = 1; k < d.size(); ++k)
        if (q[k] > q[k - 1]) p.classes.push_back({d[k - 1], d[k], q[k] - q[k - 1], 0});
    if (q.back() < 1) {
        if (upper == "point_mass")
            p.classes.push_back({d.back(), d.back(), 1 - q.back(), 0});
        else
            p.classes.push_back({d.back(), 2 * d.back() - d[d.size() - 2], 1 - q.back(), 0});
    }
    normalise(p);
    return p;
}

Psd Psd::from_classes(const std::vector<Real>& d, const std::vector<Real>& v, Real s) {
    if (d.size() != v.size() || d.empty())
        throw ConfigError("psd classes: diameter and volume_fraction need the same length");
    Real tot = 0;
    for (Real x : v) tot += x;
    if (!(std::fabs(tot - 1) <= 1e-3))
        throw ConfigError(fmt::format("psd classes: the volume fractions add up to {}; give "
                                      "fractions of the solid volume that add up to 1",
                                      tot));
    Psd p;
    for (std::size_t k = 0; k < d.size(); ++k)
        if (v[k] > 0) p.classes.push_back({d[k] * s, d[k] * s, v[k] / tot, 0});
    normalise(p);
    return p;
}

Real Psd::d_min() const {
    Real m = kInf;
    for (const auto& c : classes) m = std::min(m, c.a);
    return m;
}
Real Psd::d_max() const {
    Real m = 0;
    for (const auto& c : classes) m = std::max(m, c.b);
    return m;
}
Real Psd::mean_volume() const {
    Real v = 0;
    for (const auto& c : classes) v += c.p * kPi6 * class_mean_d3(c, mercury_approx);
    return v;
}
Real Psd::mean_diameter() const {
    Real m = 0;
    for (const auto& c : classes) {
        if (c.a == c.b) {
            m += c.p * c.a;
        } else if (mercury_approx) {
            m += c.p * 0.5 * (c.a + c.b);
        } else {
            const Real ia = 1 / (c.a * c.a), ib = 1 / (c.b * c.b);
            m += c.p * (1 / c.a - 1 / c.b) / ((ia - ib) / 2); // E[d] for density ~ d^-3
        }
    }
    return m;
}
Real Psd::volume_quantile(Real qv) const {
    Real acc = 0;
    for (const auto& c : classes) {
        if (acc + c.dq >= qv) {
            if (c.a == c.b) return c.a;
            return c.a + (qv - acc) / c.dq * (c.b - c.a); // Q3 linear in d inside a class
        }
        acc += c.dq;
    }
    return d_max();
}

std::vector<Real> Psd::sample(std::size_t n, std::mt19937_64& rng) const {
    std::vector<Real> out;
    out.reserve(n + classes.size());
    std::uniform_real_distribution<Real> u(0, 1);
    std::vector<std::size_t> counts;
    std::size_t tot = 0;
    for (const auto& c : classes) {
        counts.push_back(static_cast<std::size_t>(std::llround(c.p * static_cast<Real>(n))));
        tot += counts.back();
    }
    // fix rounding so that exactly n are drawn: adjust the most populated class
    const std::size_t big = static_cast<std::size_t>(
        std::max_element(classes.begin(), classes.end(),
                         [](const Class& a, const Class& b) { return a.p < b.p; }) -
        classes.begin());
    if (tot > n) counts[big] -= std::min(counts[big], tot - n);
    if (tot < n) counts[big] += n - tot;
    for (std::size_t k = 0; k < classes.size(); ++k)
        for (std::size_t i = 0; i < counts[k]; ++i)
            out.push_back(draw(classes[k], mercury_approx, u(rng)));
    std::shuffle(out.begin(), out.end(), rng);
    return out;
}

std::vector<Real> Psd::sample_volume(Real v_target, std::mt19937_64& rng) const {
    std::size_t n =
        static_cast<std::size_t>(std::max<Real>(1, std::llround(v_target / mean_volume())));
    std::vector<Real> d = sample(n, rng);
    auto vol = [&] {
        Real v = 0;
        for (Real x : d) v += kPi6 * x * x * x;
        return v;
    };
    // iterate once on the count, then trim or extend to within half a particle volume
    const Real v1 = vol();
    n = static_cast<std::size_t>(
        std::max<Real>(1, std::llround(static_cast<Real>(n) * v_target / v1)));
    d = sample(n, rng);
    Real v = vol();
    std::uniform_real_distribution<Real> u(0, 1);
    while (v > v_target && d.size() > 1) {
        const Real last = kPi6 * d.back() * d.back() * d.back();
        if (v - last < v_target - 0.5 * last) break;
        v -= last;
        d.pop_back();
    }
    for (int guard = 0; guard < 1000000 && v < v_target; ++guard) {
        // draw a class by number fraction
        Real r = u(rng), acc = 0;
        std::size_t k = 0;
        for (; k + 1 < classes.size(); ++k) {
            acc += classes[k].p;
            if (r < acc) break;
        }
        const Real x = draw(classes[k], mercury_approx, u(rng));
        const Real vx = kPi6 * x * x * x;
        if (v + vx > v_target + 0.5 * vx) break;
        d.push_back(x);
        v += vx;
    }
    return d;
}

} // namespace gmix
