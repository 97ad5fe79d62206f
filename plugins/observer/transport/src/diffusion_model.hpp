#pragma once
// diffusion_model: the 1-D diffusion model of the axial Lacey curve (a post-processing
// observer: it reads the results of the lacey and dispersion observers listed before it).
#include "transport.hpp"

#include <gmix/analysis/labels.hpp>
#include <gmix/fit/diffusion.hpp>
#include <gmix/fit/fit.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <numeric>

namespace gmix::transport {

/// Uses, in finish(), the results of the axial lacey observer and of dispersion observers that
/// finished before it (list it after them).
/// The mixing time the diffusion model predicts for D (tm of the exponential fit to the model
/// curve, t99 of the model), with sigma_tm = tm sigma_D / D (the model scales as L^2 / D).
void put_prediction(ResultSink& out, const std::string& g, const fit::DiffusionModel& m, Real D,
                    Real sigma_D) {
    const fit::DiffusionPrediction p = fit::predict_mixing(m, D);
    out.attr(g, "tm_pred", p.tm);
    out.attr(g, "sigma_tm_pred", p.tm * sigma_D / D);
    out.attr(g, "t0_pred", p.t0);
    out.attr(g, "t99_pred", p.t99);
}

class DiffusionModelObs final : public PostProcessor {
public:
    explicit DiffusionModelObs(Params& p) : PostProcessor(p) {
        lacey_ = p.get<std::string>("lacey", "lacey_axial", any(),
                                    "name of the axial lacey observer (listed before this one)");
        disp_ = p.get<std::vector<std::string>>(
            "dispersion", {}, any(),
            "names of dispersion observers (einstein_dispersion, cycle_dispersion) whose D is "
            "compared with the DEM curve");
        L_ = p.get<Real>("length", 0.15, gt(0), "bed length L (m)");
        if (auto f = p.maybe<Real>("red_fraction", in_range_open_lo(0, 1),
                                   "f (z_s = f L); default: the lacey observer's "
                                   "label_red_mass_fraction, else 0.5"))
            f_ = *f;
        bin_avg_ = p.choice("model_sampling", "centre", {"centre", "bin_average"},
                            "model f_i at bin centres or averaged over the bin") == "bin_average";
        do_fit_ = p.get<bool>("fit", true, any(), "fit D to the DEM curve");
        t_max_ = p.get<Real>("fit_end", kInf, gt(0), "use t' <= this in the fit and RMS (s)");
    }
    /// The lacey and dispersion observers it reads (checked by the kernel before the run).
    std::vector<ObserverInput> inputs() const override {
        std::vector<ObserverInput> in{{"lacey", lacey_, {"lacey"}, false}};
        for (const auto& d : disp_)
            in.push_back({"dispersion", d, {"einstein_dispersion", "cycle_dispersion"}, true});
        return in;
    }
    void finish(ResultSink& out) override {
        const std::string lg = "/observers/" + lacey_;
        if (!out.has(lg + "/t"))
            throw RuntimeError(fmt::format(
                "{}: no results of the lacey observer '{}' (name it in 'lacey:' and list "
                "diffusion_model after it)",
                where(), lacey_));
        fit::DiffusionModel m;
        m.L = L_;
        m.bins = static_cast<int>(out.read_attr_real(lg, "bins"));
        m.s_minus_1 = out.read_attr_string(lg, "denominator") != "S";
        m.bin_average = bin_avg_;
        m.f = std::isfinite(f_) ? f_
              : out.has(lg, "label_red_mass_fraction")
                  ? out.read_attr_real(lg, "label_red_mass_fraction")
                  : 0.5;
        if (out.read_attr_string(lg, "mode") != "axial")
            throw RuntimeError(
                fmt::format("{}: lacey observer '{}' is not axial", where(), lacey_));
        // the curves cover every sample from t_L on; the fit and the RMS use t' <= fit_end
        std::vector<Real> ta, Ma, t, M;
        {
            const auto t0 = out.read(lg + "/t"), M0 = out.read(lg + "/M");
            for (std::size_t k = 0; k < t0.size(); ++k) {
                if (t0[k] < 0) continue;
                ta.push_back(t0[k]);
                Ma.push_back(M0[k]);
                if (t0[k] <= t_max_) {
                    t.push_back(t0[k]);
                    M.push_back(M0[k]);
                }
            }
        }
        out.attr("", "lacey", lacey_);
        out.attr("", "bins", static_cast<Real>(m.bins));
        out.attr("", "denominator", std::string(m.s_minus_1 ? "S-1" : "S"));
        out.attr("", "red_fraction", m.f);
        out.attr("", "length", m.L);
        out.attr("", "model_sampling", std::string(bin_avg_ ? "bin_average" : "centre"));
        out.attr("", "fit_end", t_max_);
        std::vector<std::string> names{"t", "M_dem"};
        std::vector<std::vector<Real>> cols{ta, Ma};
        for (const auto& d : disp_) {
            const std::string g = "/observers/" + d;
            if (!out.has(g, "D"))
                throw RuntimeError(fmt::format(
                    "{}: no D from the dispersion observer '{}' (list diffusion_model after it)",
                    where(), d));
            const Real D = out.read_attr_real(g, "D");
            std::vector<Real> c(ta.size());
            for (std::size_t k = 0; k < ta.size(); ++k) c[k] = fit::diffusion_lacey(m, ta[k], D);
            names.push_back("M_" + d);
            cols.push_back(c);
            out.attr("predictions/" + d, "D", D);
            out.attr("predictions/" + d, "rms", fit::diffusion_rms(m, t, M, D));
            const Real sD = out.has(g, "sigma_D") ? out.read_attr_real(g, "sigma_D") : NAN;
            put_prediction(out, "predictions/" + d, m, D, sD);
        }
        if (do_fit_) {
            const fit::DiffusionFit f = fit::fit_diffusion(m, t, M);
            out.attr("fit", "status", std::string(fit::status_name(f.status)));
            out.attr("fit", "message", f.message);
            out.attr("fit", "D", f.D);
            out.attr("fit", "sigma_D", f.sigma_D);
            put_prediction(out, "fit", m, f.D, f.sigma_D);
            out.attr("fit", "s2", f.s2);
            out.attr("fit", "rms", f.rms);
            out.attr("fit", "R2", f.r2);
            out.attr("fit", "n_points", static_cast<Real>(f.n));
            if (f.status == fit::Status::converged) {
                std::vector<Real> c(ta.size());
                for (std::size_t k = 0; k < ta.size(); ++k)
                    c[k] = fit::diffusion_lacey(m, ta[k], f.D);
                names.push_back("M_fit");
                cols.push_back(c);
            }
        }
        out.write_table("curves", names, cols);
        out.attr("", "units", std::string("t: s since t_label; D, sigma_D: m^2/s; M: -"));
    }

private:
    std::string lacey_;
    std::vector<std::string> disp_;
    Real L_ = 0.15, f_ = NAN, t_max_ = kInf;
    bool bin_avg_ = false, do_fit_ = true;
};

} // namespace gmix::transport
