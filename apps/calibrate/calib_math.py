"""The numerics of gmix calibrate (docs/calibration.md), free of files and runs so that they can
be tested on surfaces of known shape:

- designs: a full grid, or a space-filling (maximin Latin hypercube) set of points, in the unit
  coordinates u = 2 (x - lo) / (hi - lo) - 1 in [-1, 1] per parameter;
- a response surface per test output: y = beta . phi(u), phi linear, interaction (linear and the
  cross products) or quadratic (all squares and cross products), fitted by least squares; the surface is linear in beta, so the least-squares
  solution and its covariance s^2 (Phi^T Phi)^-1 are exact (no iteration), with s^2 the residual
  variance (every run is one observation, replicates included);
- the inverse problem: the parameters u* that bring every surface to its target, minimising
  chi^2(u) = sum_t (f_t(u) - y_t)^2 / (sigma_t^2 + var f_t(u)) over the box by Levenberg-Marquardt
  from a grid of starts; the covariance of u* is (J^T W J)^-1 with J = df/du at u* and
  W = diag 1 / (sigma_t^2 + var f_t(u*)) (the target's uncertainty and the surface's, first order);
- identifiability: fewer tests than parameters, a Jacobian of low rank, a solution at the edge of
  the box, several distinct solutions, or a chi^2 no point reaches are reported as warnings.
"""
import itertools
import math

import numpy as np

CHI2_68 = {1: 1.0, 2: 2.2789, 3: 3.5267}   # chi^2 quantiles of the 68.27 % region (1 sigma)
CHI2_95 = {1: 4.0, 2: 6.1801, 3: 8.0249}   # and of the 95.45 % region (2 sigma)


def _axes(lo, hi, log):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    log = np.zeros(lo.shape, bool) if log is None else np.asarray(log, bool)
    return np.where(log, np.log(np.where(log, lo, 1)), lo), \
        np.where(log, np.log(np.where(log, hi, 1)), hi), log


def to_unit(x, lo, hi, log=None):
    """u in [-1, 1] over [lo, hi]; with log (per parameter) over [ln lo, ln hi]: a response that
    bends with the parameter's magnitude (friction that saturates) is nearer a quadratic in
    ln x."""
    a, b, log = _axes(lo, hi, log)
    x = np.asarray(x, float)
    return 2 * (np.where(log, np.log(np.where(log, x, 1)), x) - a) / (b - a) - 1


def from_unit(u, lo, hi, log=None):
    a, b, log = _axes(lo, hi, log)
    v = a + (np.asarray(u, float) + 1) * (b - a) / 2
    return np.where(log, np.exp(v), v)


def dx_du(u, lo, hi, log=None):
    """dx/du per parameter at u (the diagonal that maps a covariance in u to x)."""
    a, b, log = _axes(lo, hi, log)
    return np.where(log, from_unit(u, lo, hi, log), 1.0) * (b - a) / 2


def grid_design(levels):
    """Every combination of len(levels) parameters with levels[k] equally spaced values."""
    axes = [np.linspace(-1, 1, n) if n > 1 else np.zeros(1) for n in levels]
    return np.array(list(itertools.product(*axes)), float)


def space_filling_design(n, dim, seed=1, tries=200):
    """A maximin Latin hypercube: of `tries` random Latin hypercubes of n points the one whose
    smallest pairwise distance is largest (reproducible from seed)."""
    rng = np.random.default_rng(seed)
    best, best_d = None, -1.0
    for _ in range(tries):
        cols = [(rng.permutation(n) + 0.5) / n for _ in range(dim)]
        u = 2 * np.column_stack(cols) - 1
        d = min((np.linalg.norm(a - b) for a, b in itertools.combinations(u, 2)), default=0.0)
        if d > best_d:
            best, best_d = u, d
    return best


def features(u, kind):
    """phi(u) for one point (1-D u) or many (2-D u): [1, u_i, (u_i u_j for i <= j)]."""
    u = np.atleast_2d(np.asarray(u, float))
    cols = [np.ones(len(u))] + [u[:, i] for i in range(u.shape[1])]
    if kind in ("quadratic", "interaction"):
        for i in range(u.shape[1]):
            for j in range(i if kind == "quadratic" else i + 1, u.shape[1]):
                cols.append(u[:, i] * u[:, j])
    elif kind != "linear":
        raise ValueError(f"surface '{kind}': give linear, interaction or quadratic")
    return np.column_stack(cols)


def feature_gradient(u, kind):
    """d phi / d u at one point: (n_features, dim)."""
    u = np.asarray(u, float)
    dim = len(u)
    rows = [np.zeros(dim)] + [np.eye(dim)[i] for i in range(dim)]
    if kind in ("quadratic", "interaction"):
        for i in range(dim):
            for j in range(i if kind == "quadratic" else i + 1, dim):
                g = np.zeros(dim)
                g[i] += u[j]
                g[j] += u[i]
                rows.append(g)
    return np.array(rows)


class Surface:
    """A least-squares response surface y = beta . phi(u) with the covariance of beta."""

    def __init__(self, u, y, kind="quadratic"):
        u, y = np.atleast_2d(np.asarray(u, float)), np.asarray(y, float)
        ok = np.isfinite(y)
        self.kind, self.u, self.y = kind, u[ok], y[ok]
        X = features(self.u, kind)
        self.n, self.p = X.shape
        if self.n <= self.p:
            raise ValueError(f"a {kind} surface in {u.shape[1]} parameters has {self.p} "
                             f"coefficients and needs more than {self.p} finished runs "
                             f"(have {self.n}): add design points or seeds")
        self.beta, *_ = np.linalg.lstsq(X, self.y, rcond=None)
        r = self.y - X @ self.beta
        self.dof = self.n - self.p
        self.s2 = float(r @ r) / self.dof
        self.cov = self.s2 * np.linalg.inv(X.T @ X)
        tss = float(((self.y - self.y.mean()) ** 2).sum())
        self.r2 = 1 - float(r @ r) / tss if tss > 0 else float("nan")
        self.pure_error = pure_error(self.u, self.y)

    def __call__(self, u):
        return features(u, self.kind) @ self.beta

    def var(self, u):
        """Variance of the surface's prediction at u (from the coefficients' covariance)."""
        X = features(u, self.kind)
        return np.einsum("ij,jk,ik->i", X, self.cov, X)

    def grad(self, u):
        return feature_gradient(u, self.kind).T @ self.beta


def lack_of_fit(s):
    """The lack-of-fit F ratio of a surface: the residual variance not explained by the
    replicates' scatter over the replicates' variance, with its degrees of freedom; nan when the
    design has no replicates or no spare points."""
    pe, dof_pe = s.pure_error
    ss_res = s.s2 * s.dof
    dof_lof = s.dof - dof_pe
    if not dof_pe or dof_lof <= 0 or not pe > 0:
        return float("nan"), dof_lof, dof_pe
    return max(0.0, ss_res - pe * dof_pe) / dof_lof / pe, dof_lof, dof_pe


def pure_error(u, y):
    """The replicates' variance: pooled over the design points run more than once, with its
    degrees of freedom (nan, 0 without replicates)."""
    groups = {}
    for ui, yi in zip(map(tuple, np.round(u, 12)), y):
        groups.setdefault(ui, []).append(yi)
    ss, dof = 0.0, 0
    for v in groups.values():
        if len(v) > 1:
            ss += float(((np.array(v) - np.mean(v)) ** 2).sum())
            dof += len(v) - 1
    return (ss / dof if dof else float("nan")), dof


def chi2_terms(surfaces, targets, sigmas, u):
    f = np.array([s(u)[0] for s in surfaces])
    v = np.array([s.var(u)[0] for s in surfaces])
    return (f - targets) / np.sqrt(np.asarray(sigmas) ** 2 + v)


def _lm(surfaces, targets, sigmas, u0, iters=200):
    """Levenberg-Marquardt on the weighted residuals, kept inside the box [-1, 1]^dim (the
    weights use the surface variance at the current point)."""
    u, lam = np.clip(np.asarray(u0, float), -1, 1), 1e-3
    r = chi2_terms(surfaces, targets, sigmas, u)
    for _ in range(iters):
        w = 1 / np.sqrt(np.asarray(sigmas) ** 2 + np.array([s.var(u)[0] for s in surfaces]))
        J = np.array([s.grad(u) for s in surfaces]) * w[:, None]
        A, g = J.T @ J, J.T @ r
        step = -np.linalg.solve(A + lam * np.diag(np.diag(A) + 1e-12), g)
        un = np.clip(u + step, -1, 1)
        rn = chi2_terms(surfaces, targets, sigmas, un)
        if rn @ rn < r @ r:
            done = np.linalg.norm(un - u) < 1e-12
            u, r, lam = un, rn, max(lam / 3, 1e-12)
            if done:
                break
        else:
            lam *= 4
            if lam > 1e12:
                break
    return u, float(r @ r)


def solve(surfaces, targets, sigmas, starts=5):
    """All distinct minima of chi^2 in the box from a grid of starts, best first:
    a list of (u, chi2)."""
    dim = surfaces[0].u.shape[1]
    found = []
    for u0 in grid_design([starts] * dim) * 0.9:
        u, c = _lm(surfaces, targets, sigmas, u0)
        if not any(np.linalg.norm(u - v) < 0.02 for v, _ in found):
            found.append((u, c))
    found.sort(key=lambda t: t[1])
    return found


def covariance(surfaces, sigmas, u):
    """(J^T W J)^-1 at u, in unit coordinates, and the singular values of W^1/2 J."""
    w = 1 / np.sqrt(np.asarray(sigmas) ** 2 + np.array([s.var(u)[0] for s in surfaces]))
    J = np.array([s.grad(u) for s in surfaces]) * w[:, None]
    sv = np.linalg.svd(J, compute_uv=False)
    A = J.T @ J
    if len(surfaces) < len(u) or sv.min() < 1e-9 * max(sv.max(), 1e-300):
        return np.full((len(u), len(u)), np.inf), sv
    return np.linalg.inv(A), sv


def mahalanobis2(x, mean, cov):
    d = np.asarray(x, float) - np.asarray(mean, float)
    return float(d @ np.linalg.solve(cov, d))


def ellipse(mean, cov, chi2, n=100):
    """Points of the region (x - mean)^T cov^-1 (x - mean) = chi2 (2 parameters)."""
    w, V = np.linalg.eigh(cov)
    t = np.linspace(0, 2 * math.pi, n)
    circle = np.vstack([np.cos(t), np.sin(t)]) * np.sqrt(np.maximum(w, 0) * chi2)[:, None]
    return (V @ circle).T + np.asarray(mean)


def diagnose(n_tests, names, sols, cov_u, sv, chi2_max=9.0, surfaces=(), tests=(),
             f_max=6.0):
    """The warnings of one calibration (a list of sentences). A lack-of-fit F ratio above f_max
    (about the 1 % point of F for a few degrees of freedom) says the surface's shape, not the
    runs' scatter, dominates its residuals: its error bars then understate the error."""
    warn = []
    for s, t in zip(surfaces, tests):
        F, d1, d2 = lack_of_fit(s)
        if d1 <= 0:
            warn.append(f"the {s.kind} surface of {t} has as many coefficients as the design has "
                        f"points: nothing tests its shape between them, and its error bars hold "
                        f"only the runs' scatter; add design points")
        elif F > f_max:
            warn.append(f"the {s.kind} surface of {t} does not fit its runs: lack-of-fit F = "
                        f"{F:.3g} ({d1}, {d2} dof; the residual sd {math.sqrt(s.s2):.3g} against "
                        f"the replicates' {math.sqrt(s.pure_error[0]):.3g}): use a richer surface "
                        f"or a finer design; the stated errors are too small")
    dim = len(names)
    if n_tests < dim:
        warn.append(f"{n_tests} target(s) cannot determine {dim} parameters: the solution is one "
                    f"point of a family that meets the targets equally well; add a test or fix "
                    f"a parameter")
    elif not np.all(np.isfinite(cov_u)):
        warn.append("the targets do not determine the parameters: the surfaces' gradients at "
                    "the solution are parallel (singular values " +
                    ", ".join(f"{s:.3g}" for s in sv) + ")")
    else:
        sd = np.sqrt(np.diag(cov_u))
        for k, nm in enumerate(names):
            if sd[k] > 1.0:
                warn.append(f"{nm} is poorly determined: its standard error is more than half "
                            f"of its range")
    if not sols:
        return warn + ["no solution found"]
    u, c = sols[0]
    for k, nm in enumerate(names):
        if abs(u[k]) > 0.99:
            warn.append(f"the solution lies at the {'upper' if u[k] > 0 else 'lower'} end of the "
                        f"range of {nm}: widen the range")
    if c > chi2_max:
        warn.append(f"no point of the ranges meets the targets: chi^2 = {c:.3g} at the best "
                    f"(> {chi2_max:g}); the tests disagree with each other or the ranges are "
                    f"too narrow")
    others = [(v, cv) for v, cv in sols[1:] if cv <= max(c, 1.0) + 1.0]
    if others:
        warn.append(f"{len(others)} more solution(s) meet the targets as well (chi^2 "
                    + ", ".join(f"{cv:.3g}" for _, cv in others) +
                    "): the answer is not unique in these ranges")
    return warn
