#!/usr/bin/python3
"""The numerics of gmix calibrate on surfaces of known shape (apps/calibrate/calib_math.py):

1. a quadratic surface sampled without noise is recovered to round-off;
2. with noise of known sd, the fitted s^2 and the coefficient covariance are honest: over 400
   synthetic designs the true coefficients fall inside the 2-sigma interval 95 % +- 3 % of the time;
3. two crossing planes and their targets give the crossing point, and the stated covariance is
   honest: over 400 noisy replays (targets and runs noisy) the truth lies inside the 1-sigma
   (2-sigma) ellipse 68 % (95 %) +- 6 % of the time;
4. one target for two parameters, and parallel surfaces, are reported as not determining them;
   a target no point reaches, and a solution at the edge of the box, are reported too;
5. the maximin Latin hypercube is a Latin hypercube (one point per row and column).
usage: calibrate_math.py SOURCE_DIR
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(sys.argv[1], "apps", "calibrate"))
import calib_math as cm  # noqa: E402

passed = failed = 0


def check(cond, what):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print(f"FAILED: {what}")


def quad(u, b):
    return cm.features(u, "quadratic") @ b


rng = np.random.default_rng(3)
U = cm.grid_design([4, 4])
b_true = np.array([30.0, 4.0, 2.0, -1.0, 0.5, 0.3])

# 1. exact recovery
s = cm.Surface(U, quad(U, b_true), "quadratic")
check(np.allclose(s.beta, b_true, atol=1e-10), f"exact quadratic recovered: {s.beta}")
check(s.s2 < 1e-20, f"no residual: s2 {s.s2}")
g = s.grad(np.array([0.3, -0.2]))
h = 1e-6
num = [(s(np.array([0.3 + h, -0.2]))[0] - s(np.array([0.3 - h, -0.2]))[0]) / (2 * h),
       (s(np.array([0.3, -0.2 + h]))[0] - s(np.array([0.3, -0.2 - h]))[0]) / (2 * h)]
check(np.allclose(g, num, atol=1e-6), f"gradient {g} against finite differences {num}")

# 2. coefficient coverage
inside, sd = 0, 0.5
for _ in range(400):
    Ur = np.vstack([U, U])  # two replicates per point
    sr = cm.Surface(Ur, quad(Ur, b_true) + rng.normal(0, sd, len(Ur)), "quadratic")
    k = 1  # the u_1 coefficient
    inside += abs(sr.beta[k] - b_true[k]) <= 2 * np.sqrt(sr.cov[k, k])
check(abs(inside / 400 - 0.954) < 0.03, f"2-sigma coefficient coverage {inside / 400:.3f}")
pe, dof = cm.pure_error(Ur, quad(Ur, b_true) + rng.normal(0, sd, len(Ur)))
check(dof == 16 and 0.1 < pe < 0.5, f"pure error {pe:.3f} on {dof} dof (true 0.25)")

# 3. two planes: y1 = 30 + 5 u1 + 1 u2, y2 = 20 - 1 u1 + 4 u2; truth u = (0.2, -0.3)
b1, b2 = np.array([30.0, 5.0, 1.0]), np.array([20.0, -1.0, 4.0])
truth = np.array([0.2, -0.3])
lin = lambda u, b: cm.features(u, "linear") @ b  # noqa: E731
y1, y2 = lin(truth, b1)[0], lin(truth, b2)[0]
S1, S2 = cm.Surface(U, lin(U, b1), "linear"), cm.Surface(U, lin(U, b2), "linear")
sols = cm.solve([S1, S2], np.array([y1, y2]), np.array([0.1, 0.1]))
check(np.allclose(sols[0][0], truth, atol=1e-8), f"crossing point {sols[0][0]}")
check(len(sols) == 1, f"one solution for two planes ({len(sols)})")
cov, sv = cm.covariance([S1, S2], np.array([0.1, 0.1]), sols[0][0])
J = np.array([[5.0, 1.0], [-1.0, 4.0]]) / 0.1
check(np.allclose(cov, np.linalg.inv(J.T @ J), rtol=1e-6), "exact covariance of two planes")
in1 = in2 = 0
n_mc, sig_t, sig_run = 400, 0.3, 0.4
for _ in range(n_mc):
    Ss = [cm.Surface(np.vstack([U, U]), lin(np.vstack([U, U]), b) +
                     rng.normal(0, sig_run, 2 * len(U)), "linear") for b in (b1, b2)]
    yt = np.array([y1, y2]) + rng.normal(0, sig_t, 2)
    u = cm.solve(Ss, yt, np.array([sig_t, sig_t]))[0][0]
    c, _ = cm.covariance(Ss, np.array([sig_t, sig_t]), u)
    d2 = cm.mahalanobis2(truth, u, c)
    in1 += d2 <= cm.CHI2_68[2]
    in2 += d2 <= cm.CHI2_95[2]
check(abs(in1 / n_mc - 0.683) < 0.06, f"1-sigma ellipse coverage {in1 / n_mc:.3f}")
check(abs(in2 / n_mc - 0.954) < 0.06, f"2-sigma ellipse coverage {in2 / n_mc:.3f}")

# 4. identifiability and the other warnings
names = ["mu_s", "mu_r"]
sols1 = cm.solve([S1], np.array([y1]), np.array([0.1]))
c1, sv1 = cm.covariance([S1], np.array([0.1]), sols1[0][0])
w = cm.diagnose(1, names, sols1, c1, sv1)
check(any("cannot determine 2 parameters" in x for x in w), f"one target: {w}")
Sp = cm.Surface(U, lin(U, 2 * b1) - 30, "linear")  # parallel to S1
solsp = cm.solve([S1, Sp], np.array([y1, 2 * y1 - 30]), np.array([0.1, 0.1]))
cp, svp = cm.covariance([S1, Sp], np.array([0.1, 0.1]), solsp[0][0])
w = cm.diagnose(2, names, solsp, cp, svp)
check(any("do not determine" in x for x in w), f"parallel surfaces: {w}")
far = cm.solve([S1, S2], np.array([60.0, 20.0]), np.array([0.1, 0.1]))
cf, svf = cm.covariance([S1, S2], np.array([0.1, 0.1]), far[0][0])
w = cm.diagnose(2, names, far, cf, svf)
check(any("no point of the ranges" in x for x in w), f"unreachable target: {w}")
check(any("upper end of the range of mu_s" in x for x in w), f"edge: {w}")
w = cm.diagnose(2, names, sols, cov, sv)
check(w == [], f"a determined calibration has no warning: {w}")

# 5. Latin hypercube
L = cm.space_filling_design(7, 2, seed=2)
for k in range(2):
    rows = np.floor((L[:, k] + 1) / 2 * 7).astype(int)
    check(sorted(rows) == list(range(7)), f"column {k} of the Latin hypercube: {rows}")
check(np.array_equal(L, cm.space_filling_design(7, 2, seed=2)), "reproducible from its seed")

# 6. a log coordinate: y = 10 + 8 ln(x) is a line in u over [ln lo, ln hi], and u <-> x round-trip
lo_, hi_ = np.array([0.05]), np.array([0.6])
xs = np.array([[0.05], [0.1], [0.2], [0.35], [0.6]])
ul = cm.to_unit(xs, lo_, hi_, [True])
sl = cm.Surface(ul, 10 + 8 * np.log(xs[:, 0]), "linear")
check(sl.s2 < 1e-20, f"a log response is exact on a log coordinate: s2 {sl.s2}")
check(np.allclose(cm.from_unit(ul, lo_, hi_, [True]), xs), "log coordinate round-trip")
h = 1e-7
num = (cm.from_unit(0.3 + h, lo_, hi_, [True]) - cm.from_unit(0.3 - h, lo_, hi_, [True])) / (2 * h)
check(np.allclose(cm.dx_du(0.3, lo_, hi_, [True]), num, rtol=1e-6), "dx/du on a log coordinate")
check(np.allclose(cm.to_unit(xs, lo_, hi_), 2 * (xs - 0.05) / 0.55 - 1), "linear coordinate")

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
