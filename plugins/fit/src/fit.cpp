// gmix::fit on Ceres (2.1): Levenberg-Marquardt with analytic Jacobians, covariance from
// ceres::Covariance scaled by the residual variance.
#include <gmix/fit/fit.hpp>

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace gmix::fit {

const char* status_name(Status s) {
    switch (s) {
    case Status::converged:
        return "converged";
    case Status::not_rising:
        return "not_rising";
    case Status::plateau_only:
        return "plateau_only";
    case Status::too_few_points:
        return "too_few_points";
    case Status::failed:
        return "failed";
    }
    return "?";
}

namespace {

struct Quiet {
    Quiet() {
        // Ceres logs through glog; keep library users' stderr clean.
        FLAGS_minloglevel = 2;
        FLAGS_logtostderr = false;
    }
};
void quiet() {
    static Quiet q;
}

/// Residuals r_k = M_k - (1 - exp(-(t_k - t0)/tm)), parameters (tm, t0).
class MixingCost final : public ceres::CostFunction {
public:
    MixingCost(const std::vector<Real>& t, const std::vector<Real>& m) : t_(t), m_(m) {
        set_num_residuals(static_cast<int>(t.size()));
        mutable_parameter_block_sizes()->push_back(2);
    }
    bool Evaluate(double const* const* p, double* r, double** jac) const override {
        const double tm = p[0][0], t0 = p[0][1];
        if (!(tm > 0)) return false;
        for (std::size_t k = 0; k < t_.size(); ++k) {
            const double e = std::exp(-(t_[k] - t0) / tm);
            r[k] = m_[k] - (1 - e);
            if (jac && jac[0]) {
                // d r / d tm = - d M/d tm = + E (t - t0)/tm^2 ... sign: M = 1 - E, dM/dtm = -E
                // (t-t0)/tm^2
                jac[0][2 * k] = e * (t_[k] - t0) / (tm * tm);
                jac[0][2 * k + 1] = e / tm;
            }
        }
        return true;
    }

private:
    const std::vector<Real>& t_;
    const std::vector<Real>& m_;
};

class OneParamCost final : public ceres::CostFunction {
public:
    OneParamCost(const std::function<Real(Real, Real)>& f,
                 const std::function<Real(Real, Real)>& df, const std::vector<Real>& x,
                 const std::vector<Real>& y)
        : f_(f), df_(df), x_(x), y_(y) {
        set_num_residuals(static_cast<int>(x.size()));
        mutable_parameter_block_sizes()->push_back(1);
    }
    bool Evaluate(double const* const* p, double* r, double** jac) const override {
        for (std::size_t k = 0; k < x_.size(); ++k) {
            r[k] = y_[k] - f_(x_[k], p[0][0]);
            if (!std::isfinite(r[k])) return false;
            if (jac && jac[0]) jac[0][k] = -df_(x_[k], p[0][0]);
        }
        return true;
    }

private:
    const std::function<Real(Real, Real)>& f_;
    const std::function<Real(Real, Real)>& df_;
    const std::vector<Real>& x_;
    const std::vector<Real>& y_;
};

ceres::Solver::Options solver_options() {
    ceres::Solver::Options o;
    o.linear_solver_type = ceres::DENSE_QR;
    o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    o.logging_type = ceres::SILENT;
    o.minimizer_progress_to_stdout = false;
    o.max_num_iterations = 200;
    o.function_tolerance = 1e-15;
    o.gradient_tolerance = 1e-15;
    o.parameter_tolerance = 1e-14;
    return o;
}

void finish_stats(MixingFit& f, const std::vector<Real>& t, const std::vector<Real>& m) {
    double ssr = 0, mean = 0, sst = 0;
    for (Real x : m) mean += x;
    mean /= static_cast<double>(m.size());
    for (std::size_t k = 0; k < t.size(); ++k) {
        const double r = m[k] - (1 - std::exp(-(t[k] - f.t0) / f.tm));
        ssr += r * r;
        sst += (m[k] - mean) * (m[k] - mean);
    }
    f.s2 = ssr / static_cast<double>(t.size() - 2);
    f.r2 = sst > 0 ? 1 - ssr / sst : NAN;
}

} // namespace

Real first_crossing(const std::vector<Real>& t, const std::vector<Real>& y, Real threshold) {
    for (std::size_t k = 0; k < t.size(); ++k) {
        if (!std::isfinite(y[k]) || y[k] < threshold) continue;
        if (k == 0 || !std::isfinite(y[k - 1])) return t[k];
        const Real a = y[k - 1], b = y[k];
        if (b == a) return t[k];
        return t[k - 1] + (threshold - a) / (b - a) * (t[k] - t[k - 1]);
    }
    return NAN;
}

namespace {
/// The finite points of (t, M) in the fit window: from the first M >= fit_start_m to
/// fit_end_factor x the first threshold crossing.
void fit_window(const std::vector<Real>& t_in, const std::vector<Real>& m_in,
                const MixingFitOptions& opt, MixingFit& f, std::vector<Real>& tw,
                std::vector<Real>& mw) {
    // finite points, then the window
    std::vector<Real> t, m;
    for (std::size_t k = 0; k < std::min(t_in.size(), m_in.size()); ++k) {
        if (std::isfinite(t_in[k]) && std::isfinite(m_in[k])) {
            t.push_back(t_in[k]);
            m.push_back(m_in[k]);
        } else {
            ++f.dropped;
        }
    }
    const Real tcross = first_crossing(t, m, opt.threshold);
    bool started = !(opt.fit_start_m > -kInf);
    for (std::size_t k = 0; k < t.size(); ++k) {
        if (!started && m[k] >= opt.fit_start_m) started = true;
        if (!started) continue;
        if (opt.fit_end_factor > 0 && std::isfinite(tcross) && t[k] > opt.fit_end_factor * tcross)
            break;
        tw.push_back(t[k]);
        mw.push_back(m[k]);
    }
    f.n = tw.size();
    if (f.n > 0) {
        f.t_start = tw.front();
        f.t_end = tw.back();
    }
}

/// Start values: ln(1 - M) regressed on t over 0.1 < M < 0.9, else a quarter of the window from
/// its start when the series rises at all; false (and the status set) when it does not.
bool start_values(const std::vector<Real>& tw, const std::vector<Real>& mw, MixingFit& f,
                  double& tm0, double& t00) {
    // start: regress ln(1 - M) on t over 0.1 < M < 0.9: slope -1/tm, intercept t0/tm
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int ns = 0;
    for (std::size_t k = 0; k < f.n; ++k)
        if (mw[k] > 0.1 && mw[k] < 0.9) {
            const double y = std::log(1 - mw[k]);
            sx += tw[k];
            sy += y;
            sxx += tw[k] * tw[k];
            sxy += tw[k] * y;
            ++ns;
        }
    if (ns >= 2) {
        const double den = ns * sxx - sx * sx;
        const double slope = den != 0 ? (ns * sxy - sx * sy) / den : 0;
        const double icpt = (sy - slope * sx) / ns;
        if (slope < 0) {
            tm0 = -1 / slope;
            t00 = icpt * tm0;
        }
    }
    if (!std::isfinite(tm0)) {
        // no usable points in (0.1, 0.9): does the series rise at all?
        double mean_first = 0, mean_last = 0;
        const std::size_t q = std::max<std::size_t>(1, f.n / 4);
        for (std::size_t k = 0; k < q; ++k) {
            mean_first += mw[k];
            mean_last += mw[f.n - 1 - k];
        }
        mean_first /= static_cast<double>(q);
        mean_last /= static_cast<double>(q);
        if (!(mean_last > mean_first + 0.05)) {
            f.status = Status::not_rising;
            f.message = "the index does not rise (last quarter not above the first)";
            return false;
        }
        tm0 = std::max(1e-12, 0.25 * (tw.back() - tw.front()));
        t00 = tw.front();
    }
    return true;
}
} // namespace

MixingFit fit_mixing(const std::vector<Real>& t_in, const std::vector<Real>& m_in,
                     const MixingFitOptions& opt) {
    quiet();
    MixingFit f;
    std::vector<Real> tw, mw;
    fit_window(t_in, m_in, opt, f, tw, mw);
    if (f.n < 3) {
        f.status = Status::too_few_points;
        f.message = "need at least 3 finite points in the window, have " + std::to_string(f.n);
        return f;
    }
    if (std::all_of(mw.begin(), mw.end(), [&](Real x) { return x >= opt.threshold; })) {
        f.status = Status::plateau_only;
        f.message = "every point is already at the threshold: no transient to fit";
        return f;
    }
    double tm0 = NAN, t00 = NAN;
    if (!start_values(tw, mw, f, tm0, t00)) return f;
    double p[2] = {tm0, t00};
    ceres::Problem::Options popt;
    popt.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(popt);
    problem.AddResidualBlock(new MixingCost(tw, mw), nullptr, p);
    problem.SetParameterLowerBound(p, 0, 1e-12 * std::max(1.0, std::fabs(tm0)));
    ceres::Solver::Summary sum;
    ceres::Solve(solver_options(), &problem, &sum);
    f.iterations = static_cast<int>(sum.iterations.size());
    f.tm = p[0];
    f.t0 = p[1];
    if (!sum.IsSolutionUsable() || !std::isfinite(f.tm) || !(f.tm > 0)) {
        f.status = Status::failed;
        f.message = sum.BriefReport();
        return f;
    }
    finish_stats(f, tw, mw);
    // covariance: Ceres gives (J^T J)^-1 for unit-variance residuals; scale by s^2
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    copt.null_space_rank = -1;
    ceres::Covariance cov(copt);
    std::vector<std::pair<const double*, const double*>> blocks{{p, p}};
    double c[4] = {NAN, NAN, NAN, NAN};
    if (cov.Compute(blocks, &problem) && cov.GetCovarianceBlock(p, p, c)) {
        f.sigma_tm = std::sqrt(c[0] * f.s2);
        f.sigma_t0 = std::sqrt(c[3] * f.s2);
        f.rho = c[1] / std::sqrt(c[0] * c[3]);
    }
    f.t99 = f.t0 + f.tm * std::log(1 / (1 - opt.threshold));
    // a fit whose curve never rises across the data is not a mixing time
    if (f.tm > 1e6 * (tw.back() - tw.front()) || mw.back() < mw.front()) {
        f.status = Status::not_rising;
        f.message = "the fitted curve does not rise over the data";
        return f;
    }
    f.status = Status::converged;
    return f;
}

MixingFit fit_mixing_nelder_mead(const std::vector<Real>& t, const std::vector<Real>& m, Real tm0,
                                 Real t0_0) {
    auto ssr = [&](const std::array<double, 2>& q) {
        if (!(q[0] > 0)) return 1e300;
        double s = 0;
        for (std::size_t k = 0; k < t.size(); ++k) {
            const double r = m[k] - (1 - std::exp(-(t[k] - q[1]) / q[0]));
            s += r * r;
        }
        return s;
    };
    std::array<std::array<double, 2>, 3> x{
        {{tm0, t0_0}, {tm0 * 1.1, t0_0}, {tm0, t0_0 + 0.1 * tm0}}};
    std::array<double, 3> fx{ssr(x[0]), ssr(x[1]), ssr(x[2])};
    int it = 0;
    for (; it < 20000; ++it) {
        std::array<int, 3> o{0, 1, 2};
        std::sort(o.begin(), o.end(), [&](int a, int b) { return fx[a] < fx[b]; });
        const auto b = x[o[0]], w = x[o[2]];
        const double fb = fx[o[0]], fw = fx[o[2]], fs = fx[o[1]];
        if (std::fabs(fw - fb) <= 1e-16 * (std::fabs(fb) + 1e-300) && it > 50) break;
        std::array<double, 2> c{(x[o[0]][0] + x[o[1]][0]) / 2, (x[o[0]][1] + x[o[1]][1]) / 2};
        auto lerp = [&](double a) {
            return std::array<double, 2>{c[0] + a * (w[0] - c[0]), c[1] + a * (w[1] - c[1])};
        };
        auto xr = lerp(-1);
        const double fr = ssr(xr);
        if (fr < fb) {
            auto xe = lerp(-2);
            const double fe = ssr(xe);
            if (fe < fr) {
                x[o[2]] = xe;
                fx[o[2]] = fe;
            } else {
                x[o[2]] = xr;
                fx[o[2]] = fr;
            }
        } else if (fr < fs) {
            x[o[2]] = xr;
            fx[o[2]] = fr;
        } else {
            auto xc = fr < fw ? lerp(-0.5) : lerp(0.5);
            const double fc = ssr(xc);
            if (fc < std::min(fr, fw)) {
                x[o[2]] = xc;
                fx[o[2]] = fc;
            } else {
                for (int k : {o[1], o[2]}) {
                    x[k] = {b[0] + 0.5 * (x[k][0] - b[0]), b[1] + 0.5 * (x[k][1] - b[1])};
                    fx[k] = ssr(x[k]);
                }
            }
        }
    }
    const int best = static_cast<int>(std::min_element(fx.begin(), fx.end()) - fx.begin());
    MixingFit f;
    f.tm = x[best][0];
    f.t0 = x[best][1];
    f.n = t.size();
    f.iterations = it;
    f.status = Status::converged;
    if (t.size() > 2) finish_stats(f, t, m);
    return f;
}

PowerLawFit fit_power_law(const std::vector<Real>& x, const std::vector<Real>& y) {
    PowerLawFit f;
    std::vector<double> lx, ly;
    for (std::size_t k = 0; k < std::min(x.size(), y.size()); ++k)
        if (x[k] > 0 && y[k] > 0 && std::isfinite(x[k]) && std::isfinite(y[k])) {
            lx.push_back(std::log(x[k]));
            ly.push_back(std::log(y[k]));
        }
    f.n = lx.size();
    if (f.n < 3) {
        f.status = Status::too_few_points;
        return f;
    }
    const double n = static_cast<double>(f.n);
    const double mx = std::accumulate(lx.begin(), lx.end(), 0.0) / n;
    const double my = std::accumulate(ly.begin(), ly.end(), 0.0) / n;
    double sxx = 0, sxy = 0, syy = 0;
    for (std::size_t k = 0; k < f.n; ++k) {
        sxx += (lx[k] - mx) * (lx[k] - mx);
        sxy += (lx[k] - mx) * (ly[k] - my);
        syy += (ly[k] - my) * (ly[k] - my);
    }
    if (sxx <= 0) {
        f.status = Status::failed;
        return f;
    }
    f.alpha = sxy / sxx;
    f.log_a = my - f.alpha * mx;
    double ssr = 0;
    for (std::size_t k = 0; k < f.n; ++k) {
        const double r = ly[k] - (f.log_a + f.alpha * lx[k]);
        ssr += r * r;
    }
    const double s2 = ssr / (n - 2);
    f.sigma_alpha = std::sqrt(s2 / sxx);
    f.sigma_log_a = std::sqrt(s2 * (1 / n + mx * mx / sxx));
    f.r2 = syy > 0 ? 1 - ssr / syy : NAN;
    f.status = Status::converged;
    return f;
}

OneParameterFit fit_one_parameter(const std::function<Real(Real, Real)>& fn,
                                  const std::function<Real(Real, Real)>& dfdp,
                                  const std::vector<Real>& x, const std::vector<Real>& y, Real p0,
                                  Real lower) {
    quiet();
    OneParameterFit f;
    std::vector<Real> xs, ys;
    for (std::size_t k = 0; k < std::min(x.size(), y.size()); ++k)
        if (std::isfinite(x[k]) && std::isfinite(y[k])) {
            xs.push_back(x[k]);
            ys.push_back(y[k]);
        }
    f.n = xs.size();
    if (f.n < 2) {
        f.status = Status::too_few_points;
        return f;
    }
    double p[1] = {p0};
    ceres::Problem::Options popt;
    popt.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(popt);
    problem.AddResidualBlock(new OneParamCost(fn, dfdp, xs, ys), nullptr, p);
    if (lower > -kInf) problem.SetParameterLowerBound(p, 0, lower);
    ceres::Solver::Summary sum;
    ceres::Solve(solver_options(), &problem, &sum);
    f.iterations = static_cast<int>(sum.iterations.size());
    if (!sum.IsSolutionUsable() || !std::isfinite(p[0])) {
        f.status = Status::failed;
        return f;
    }
    f.p = p[0];
    double ssr = 0, mean = 0, sst = 0;
    for (Real v : ys) mean += v;
    mean /= static_cast<double>(f.n);
    for (std::size_t k = 0; k < f.n; ++k) {
        const double r = ys[k] - fn(xs[k], f.p);
        ssr += r * r;
        sst += (ys[k] - mean) * (ys[k] - mean);
    }
    f.s2 = ssr / static_cast<double>(f.n - 1);
    f.r2 = sst > 0 ? 1 - ssr / sst : NAN;
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    copt.null_space_rank = -1;
    ceres::Covariance cov(copt);
    std::vector<std::pair<const double*, const double*>> blocks{{p, p}};
    double c = NAN;
    if (cov.Compute(blocks, &problem) && cov.GetCovarianceBlock(p, p, &c))
        f.sigma_p = std::sqrt(c * f.s2);
    f.status = Status::converged;
    return f;
}

} // namespace gmix::fit
