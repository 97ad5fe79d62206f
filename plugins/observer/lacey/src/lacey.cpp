// lacey: the Lacey mixing index M(t') with equal-mass bins, axial or cross-sectional, and in
// finish() the Ceres fit of M = 1 - exp(-(t' - t0)/tm) with one-sigma errors.
#include "lacey_index.hpp"

#include <gmix/analysis/labels.hpp>
#include <gmix/fit/fit.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

namespace {
using namespace gmix;

int axis_of(const std::string& a) {
    return a == "x" ? 0 : a == "y" ? 1 : 2;
}

class Lacey final : public CheckpointFields<Lacey> {
public:
    /// Over every particle on the first process of a distributed run.
    Distribution distribution() const override { return Distribution::gathered; }
    explicit Lacey(Params& p) : sched_(parse_schedule(p, 1000)) {
        mode_ =
            p.choice("mode", "axial", {"axial", "cross_section"},
                     "axial: bins along the axis; cross_section: cells in the plane normal to it");
        axis_ = axis_of(p.choice("axis", "z", {"x", "y", "z"}, "the vessel axis"));
        bins_ = p.get<int>("bins", 10, Bound{Bound::Kind::range, 2, 1000000},
                           "axial: S bins; cross_section: bins per direction (S = bins^2, at most "
                           "1000)");
        source_ = p.choice(
            "label_source", "species", {"species", "column", "axial_split", "radial_split"},
            "which particles are 'red': a species, a positive integer column (mixing_labels' "
            "label_axial or label_radial: 1 red, 0 blue, -1 not labelled and not sampled), or "
            "labels set at t_label: axial_split (red below the split along the axis), "
            "radial_split (red outside the mass-median distance from the axis)");
        const std::string split_word = p.word_or_real(
            "split", "midplane", {"midplane", "mass_median"}, split_value_, any(),
            "axial_split: 'midplane' (of split_range), 'mass_median', or a coordinate (m)");
        split_ = split_word.empty() ? fmt::format("{:g} m", split_value_) : split_word;
        split_range_ =
            p.get<std::vector<Real>>("split_range", {0.0, 0.15}, any(),
                                     "axial_split midplane: [z_min, z_max] of the vessel (m)");
        if (!p.describing()) {
            if (split_range_.size() != 2 || !(split_range_[0] < split_range_[1]))
                p.fail_key("split_range", "expected [z_min, z_max] in m with z_min < z_max");
            if (split_word.empty() &&
                (split_value_ <= split_range_[0] || split_value_ >= split_range_[1]))
                p.fail_key("split", fmt::format("split = {} m lies outside split_range [{}, "
                                                "{}] m: every particle would get one label",
                                                split_value_, split_range_[0], split_range_[1]));
        }
        red_species_ = p.get<std::string>("red_species", "", any(),
                                          "label_source species: the red species name");
        column_ = p.get<std::string>("label_column", "", any(),
                                     "label_source column: the per-particle integer column "
                                     "(> 0: red)");
        den_ = p.choice("denominator", "S-1", {"S-1", "S"},
                        "sigma^2 denominator (S-1: the paper)") == "S"
                   ? lacey::Denominator::s
                   : lacey::Denominator::s_minus_1;
        den_.random =
            p.choice("random_variance", "effective_count", {"effective_count", "count"},
                     "sigma_r^2: effective_count = f(1-f) mean_b(sum m^2 / (sum m)^2) (right for "
                     "polydisperse, mass-weighted bins); count = f(1-f)/n_mean (monodisperse)") ==
                    "count"
                ? lacey::RandomVariance::count
                : lacey::RandomVariance::effective_count;
        frozen_ =
            p.choice("bin_mode", "dynamic", {"dynamic", "frozen"},
                     "equal-mass bins recomputed at every sample, or edges frozen at the first") ==
            "frozen";
        t_label_key_.read(p, "labelling time t_L (s): samples from t_L on, time t' = t - t_L");
        t_label_ = t_label_key_.value;
        sched_.from = t_label_;
        do_fit_ = p.get<bool>("fit", true, any(), "fit the mixing time in finish()");
        fopt_.threshold =
            p.get<Real>("fit_threshold", 0.99, in_range_open_lo(0, 1), "threshold for t99");
        fopt_.fit_end_factor = p.get<Real>("fit_end_factor", 0.0, ge(0),
                                           "> 0: fit only t' <= factor x t'(M >= threshold)");
        if (auto lo = p.maybe<Real>("fit_start_m", any(), "fit from the first t' with M >= this"))
            fopt_.fit_start_m = *lo;
        if (p.describing()) return;
        if (mode_ == "cross_section" && bins_ > 1000)
            p.fail_key("bins", "cross_section takes at most 1000 bins per direction (10^6 cells)");
        if (source_ == "species" && red_species_.empty())
            p.fail_key("red_species", "label_source species needs red_species: <species name>");
        if (source_ == "column" && column_.empty())
            p.fail_key("label_column", "label_source column needs label_column: <column name>");
        where_ = p.where();
    }
    Schedule schedule() const override { return sched_; }
    void bind(const BindContext& ctx) override {
        t_label_key_.bind(ctx);
        t_label_ = t_label_key_.value;
        sched_.from = t_label_;
        if (source_ == "axial_split" || source_ == "radial_split") {
            return;
        } else if (source_ == "species") {
            red_id_ = ctx.species_id(red_species_);
            if (red_id_ < 0)
                throw ConfigError(
                    fmt::format("lacey: unknown red_species '{}' in {}", red_species_, where_));
        } else if (!ctx.particles->column(column_)) {
            throw ConfigError(fmt::format(
                "lacey: no per-particle column '{}' (declared by a labelling component) "
                "for {}",
                column_, where_));
        }
    }
    void sample(const SceneView& s, const StepInfo& info) override {
        if (info.t + 1e-12 < t_label_) return;
        const ParticleStore& P = s.particles();
        // particles in order of id: the result does not depend on the storage order (spatial
        // sorting) and an offline analysis of the trajectory gives the same bits
        labels::id_order(P, order_);
        if (source_ == "column") { // not labelled (-1: created after the labelling): not sampled
            const ExtraColumn* c = P.column(column_);
            std::erase_if(order_, [c](std::size_t k) { return c->integer[k] < 0; });
        }
        const std::size_t n = order_.size();
        mass_.resize(n);
        for (std::size_t k = 0; k < n; ++k) mass_[k] = P.mass[order_[k]];
        red_.resize(n);
        if (source_ == "axial_split" || source_ == "radial_split") {
            if (by_id_.empty()) make_labels(P);
            for (std::size_t k = 0; k < n; ++k) {
                const auto id = static_cast<std::size_t>(P.id[order_[k]]);
                red_[k] = id < by_id_.size() ? by_id_[id] : 0;
            }
        } else if (source_ == "species")
            for (std::size_t k = 0; k < n; ++k) red_[k] = P.species[order_[k]] == red_id_;
        else {
            const ExtraColumn* c = P.column(column_);
            for (std::size_t k = 0; k < n; ++k) red_[k] = c->integer[order_[k]] > 0;
            if (std::isnan(label_f_)) { // the red mass fraction at the first sample, in id order
                Real mt = 0, mr = 0;
                for (std::size_t k = 0; k < n; ++k) {
                    mt += mass_[k];
                    if (red_[k]) mr += mass_[k];
                }
                label_f_ = mt > 0 ? mr / mt : NAN;
                label_time_ = t_label_;
            }
        }
        lacey::Result r;
        if (mode_ == "axial") {
            a_.resize(n);
            for (std::size_t k = 0; k < n; ++k) a_[k] = P.x[order_[k]][axis_];
            if (frozen_)
                r = frozen_axial();
            else
                r = lacey::axial(a_, mass_, red_, bins_, den_);
        } else {
            const int u = axis_ == 0 ? 1 : 0, v = axis_ == 2 ? 1 : 2;
            a_.resize(n);
            b_.resize(n);
            for (std::size_t k = 0; k < n; ++k) {
                a_[k] = P.x[order_[k]][u];
                b_[k] = P.x[order_[k]][v];
            }
            if (frozen_)
                r = frozen_cross();
            else
                r = lacey::cross_section(a_, b_, mass_, red_, bins_, bins_, den_);
        }
        t_.push_back(info.t - t_label_);
        m_.push_back(r.M);
        s2_.push_back(r.sigma2);
        nm_.push_back(r.n_mean);
        ne_.push_back(r.n_eff);
        se_.push_back(r.s_eff);
        f_.push_back(r.f);
    }
    void finish(ResultSink& out) override {
        out.write_table("", {"t", "M", "sigma2", "n_mean", "n_eff", "S_eff", "f"},
                        {t_, m_, s2_, nm_, ne_, se_, f_});
        out.attr("", "mode", mode_);
        out.attr("", "axis", std::string(1, "xyz"[axis_]));
        out.attr("", "bins", static_cast<Real>(mode_ == "axial" ? bins_ : bins_ * bins_));
        out.attr("", "denominator", std::string(den_.den == lacey::Denominator::s ? "S" : "S-1"));
        const bool eff = den_.random == lacey::RandomVariance::effective_count;
        out.attr("", "random_variance", std::string(eff ? "effective_count" : "count"));
        out.attr("", "bin_mode", std::string(frozen_ ? "frozen" : "dynamic"));
        out.attr("", "weighting",
                 std::string(eff ? "mass: equal-mass bins, mass fractions; sigma0^2 = f(1-f), "
                                   "sigma_r^2 = f(1-f) mean_b(sum m^2/(sum m)^2) = f(1-f)/n_eff, "
                                   "f from the same particles"
                                 : "mass: equal-mass bins, mass fractions; sigma0^2 = f(1-f), "
                                   "sigma_r^2 = f(1-f)/n_mean, f from the same particles"));
        out.attr("", "labels",
                 source_ == "species" ? "species " + red_species_
                 : source_ == "column"
                     ? "column " + column_
                     : source_ + (source_ == "axial_split" ? " (" + split_ + ")" : ""));
        if (!by_id_.empty()) out.attr("", "label_split", label_split_);
        if (!by_id_.empty() || (source_ == "column" && !std::isnan(label_time_))) {
            out.attr("", "label_red_mass_fraction", label_f_);
            out.attr("", "label_time", label_time_);
        }
        out.attr("", "t_label", t_label_);
        out.attr("", "units",
                 std::string("t: s since t_label; M, sigma2, f: -; n_mean: particles per bin"));
        if (!do_fit_) return;
        const fit::MixingFit f = fit::fit_mixing(t_, m_, fopt_);
        out.attr("fit", "model", std::string("M = 1 - exp(-(t - t0) / tm)"));
        out.attr("fit", "status", std::string(fit::status_name(f.status)));
        out.attr("fit", "message", f.message);
        for (auto [k, v] : {std::pair<const char*, Real>{"tm", f.tm},
                            {"sigma_tm", f.sigma_tm},
                            {"t0", f.t0},
                            {"sigma_t0", f.sigma_t0},
                            {"rho", f.rho},
                            {"s2", f.s2},
                            {"R2", f.r2},
                            {"t99_fit", f.t99},
                            {"n_points", static_cast<Real>(f.n)},
                            {"dropped", static_cast<Real>(f.dropped)},
                            {"t_start", f.t_start},
                            {"t_end", f.t_end},
                            {"threshold", fopt_.threshold}})
            out.attr("fit", k, v);
        out.attr("fit", "t_threshold", fit::first_crossing(t_, m_, fopt_.threshold));
    }

    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("t", s.t_);
        io("M", s.m_);
        io("sigma2", s.s2_);
        io("n_mean", s.nm_);
        io("n_eff", s.ne_);
        io("S_eff", s.se_);
        io("f", s.f_);
        io("labels_by_id", s.by_id_);
        io("label_split", s.label_split_);
        io("label_f", s.label_f_);
        io("label_time", s.label_time_);
        io("edges", s.edges_);
        io("cell_edges", s.cell_edges_);
    }

private:
    /// Labels at the first sample at or after t_label, kept per particle id (docs/methods.md,
    /// Definitions).
    void make_labels(const ParticleStore& P) {
        const labels::SplitLabels L =
            labels::split(P, source_ == "axial_split", axis_,
                          split_ == "midplane" || split_ == "mass_median" ? split_ : "value",
                          split_value_, split_range_.at(0), split_range_.at(1));
        by_id_ = L.by_id;
        label_split_ = L.split;
        label_f_ = L.red_fraction;
        label_time_ = t_label_;
    }

    lacey::Result frozen_axial() {
        if (edges_.empty()) {
            std::vector<int> bin(a_.size());
            std::vector<std::size_t> idx(a_.size());
            std::iota(idx.begin(), idx.end(), 0);
            lacey::equal_mass_bins(a_, mass_, idx, bins_, bin);
            edges_.assign(static_cast<std::size_t>(bins_), -kInf);
            for (std::size_t i = 0; i < a_.size(); ++i)
                edges_[static_cast<std::size_t>(bin[i])] =
                    std::max(edges_[static_cast<std::size_t>(bin[i])], a_[i]);
            for (std::size_t b = 1; b < edges_.size(); ++b)
                edges_[b] = std::max(edges_[b], edges_[b - 1]);
            edges_.back() = kInf;
        }
        std::vector<int> bin(a_.size());
        for (std::size_t i = 0; i < a_.size(); ++i) bin[i] = lacey::bin_by_edges(a_[i], edges_);
        return lacey::index(bin, mass_, red_, bins_, den_);
    }
    lacey::Result frozen_cross() {
        const std::size_t S = static_cast<std::size_t>(bins_);
        if (edges_.empty()) {
            std::vector<int> cells;
            lacey::cross_section(a_, b_, mass_, red_, bins_, bins_, den_, &cells);
            edges_.assign(S, -kInf);
            cell_edges_.assign(S, std::vector<Real>(S, -kInf));
            for (std::size_t i = 0; i < a_.size(); ++i) {
                const std::size_t s = static_cast<std::size_t>(cells[i]) / S,
                                  c = static_cast<std::size_t>(cells[i]) % S;
                edges_[s] = std::max(edges_[s], a_[i]);
                cell_edges_[s][c] = std::max(cell_edges_[s][c], b_[i]);
            }
            for (std::size_t s = 0; s < S; ++s) {
                if (s > 0) edges_[s] = std::max(edges_[s], edges_[s - 1]);
                for (std::size_t c = 1; c < S; ++c)
                    cell_edges_[s][c] = std::max(cell_edges_[s][c], cell_edges_[s][c - 1]);
                cell_edges_[s].back() = kInf;
            }
            edges_.back() = kInf;
        }
        std::vector<int> bin(a_.size());
        for (std::size_t i = 0; i < a_.size(); ++i) {
            const int s = lacey::bin_by_edges(a_[i], edges_);
            bin[i] =
                s * bins_ + lacey::bin_by_edges(b_[i], cell_edges_[static_cast<std::size_t>(s)]);
        }
        return lacey::index(bin, mass_, red_, bins_ * bins_, den_);
    }

    Schedule sched_;
    LabelTime t_label_key_;
    std::string mode_, source_, red_species_, column_, where_;
    int axis_ = 2, bins_ = 10, red_id_ = -1;
    lacey::Variance den_;
    bool frozen_ = false, do_fit_ = true;
    Real t_label_ = 0;
    fit::MixingFitOptions fopt_;
    std::vector<Real> a_, b_, mass_, edges_;
    std::vector<std::vector<Real>> cell_edges_;
    std::vector<int> red_;
    std::vector<Real> t_, m_, s2_, nm_, ne_, se_, f_;
    std::string split_;
    std::vector<Real> split_range_;
    Real split_value_ = NAN, label_split_ = NAN, label_f_ = NAN, label_time_ = NAN;
    std::vector<std::int8_t> by_id_;
    std::vector<std::size_t> order_;
};
} // namespace

GMIX_PLUGIN("lacey", "0.1.0",
            GMIX_OBSERVER(Lacey, "lacey",
                          "Lacey mixing index (axial or cross-section, equal-mass bins) and the "
                          "mixing-time fit with one-sigma errors"))
