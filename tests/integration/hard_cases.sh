#!/bin/bash
# Hard cases at the edges of the accuracy map, on the small stirred bed of hard_bed.yaml (HSBR
# material and laws, 60 rpm): (1) the stiffest contacts of the map (stiffness_scale 1e-2) at the
# largest time step the advisor allows (found by asking `gmix check` until it accepts), (2) the
# softest (1e-4) at the study's highest speed, where overlaps are deepest, and (3) a start from a
# state whose overlaps reach 0.9 R* (as the peers' start states do), stirred. None may produce a
# non-finite value, a particle outside the vessel (any frame, every 0.02 s), or an energy gain:
# the dissipated energy D(t) = E(0) + W(t) - E(t), with E the total energy (kinetic, potential,
# elastic, sampled every step) and W the agitator's work (its power, every step, integrated),
# must never decrease (10-step means, to rounding: 1e-12 J). Measured before the squeeze check
# existed: at the collision check's largest step a squeezed stack of stiff particles gained
# 3e-5 J over 10 steps.
# usage: hard_cases.sh GMIX SOURCE_DIR WORK_DIR
set -euo pipefail
gmix=$1 src=$2 work=$3
py=${GMIX_PYTHON:-/usr/bin/python3}
cfg="$src/tests/integration/hard_bed.yaml"
rm -rf "$work" && mkdir -p "$work"
run() { # name, then --set arguments
    local name=$1
    shift
    "$gmix" run "$cfg" --out "$work/$name" "$@" > "$work/$name.log" 2>&1 ||
        { echo "hard_cases: FAILED: case $name stopped:"; tail -5 "$work/$name.log"; exit 1; }
}

# (1) the largest dt the advisor allows at stiffness_scale 1e-2
stiff=(--set contact.0.stiffness_scale=1e-2)
dt=1e-3 squeeze=no
for k in 1 2 3 4 5; do
    if out=$("$gmix" check "$cfg" "${stiff[@]}" --set time.dt=$dt 2>&1); then break; fi
    grep -q 'squeezed by a moving wall' <<< "$out" && squeeze=yes
    next=$(grep -o 'use time.dt <= [0-9.e+-]*' <<< "$out" | head -1 | awk '{print $4}')
    [ -n "$next" ] || { echo "hard_cases: FAILED: no time-step advice in: $out"; exit 1; }
    dt=$next
done
"$gmix" check "$cfg" "${stiff[@]}" --set time.dt=$dt > /dev/null 2>&1 ||
    { echo "hard_cases: FAILED: the advisor refuses its own advice dt = $dt"; exit 1; }
[ $squeeze = yes ] || { echo "hard_cases: FAILED: the squeeze check did not limit dt"; exit 1; }
echo "largest dt the advisor allows at stiffness_scale 1e-2: $dt s (set by the squeeze check)"
run stiff "${stiff[@]}" --set time.dt=$dt

# (2) the softest contacts at the highest speed
run soft --set contact.0.stiffness_scale=1e-4 --set geometry.agitator.rpm=60

# (3) a start from overlaps up to 0.9 R*: settle with the agitator at rest, push pairs together
run settled --set geometry.agitator.start_time=10 --set time.end=0.3
"$py" - "$work/settled/results.h5" "$work/overlapped.data" <<'PYEOF'
import sys
import h5py
import numpy as np
f = h5py.File(sys.argv[1], "r")["final"]
x, r = f["position"][:].reshape(-1, 3).copy(), f["radius"][:]
n = len(r)
d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
rs = r[:, None] * r[None, :] / (r[:, None] + r[None, :])
np.fill_diagonal(d, np.inf)
rng = np.random.default_rng(7)
moved = np.zeros(n, bool)
pairs = np.argwhere(np.triu(d < (r[:, None] + r[None, :]) * 1.02, 1))
rng.shuffle(pairs)
made = 0
for a, b in pairs:
    if moved[a] or moved[b] or made >= 60:
        continue
    target = rng.uniform(0.5, 0.9) * rs[a, b]
    u = (x[b] - x[a]) / d[a, b]
    shift = 0.5 * (d[a, b] - (r[a] + r[b] - target))
    xa, xb = x[a] + shift * u, x[b] - shift * u
    trial = x.copy()
    trial[a], trial[b] = xa, xb
    dd = np.linalg.norm(trial[:, None, :] - trial[None, :, :], axis=2)
    np.fill_diagonal(dd, np.inf)
    if ((r[:, None] + r[None, :] - dd) / rs).max() > 0.9 + 1e-9:
        continue
    x, d = trial, dd
    moved[a] = moved[b] = True
    made += 1
ov = ((r[:, None] + r[None, :] - d) / rs).max()
print(f"start state: {made} pairs pushed to 0.5-0.9 R*, deepest particle overlap {ov:.3f} R*")
assert made >= 30 and 0.85 < ov <= 0.9 + 1e-9
with open(sys.argv[2], "w") as out:
    out.write(f"hard_bed settled, {made} pairs pushed to overlaps of 0.5-0.9 R*\n\n{n} atoms\n"
              "1 atom types\n\n-0.031 0.031 xlo xhi\n-0.031 0.031 ylo yhi\n-0.001 0.041 zlo zhi\n\n"
              "Atoms\n\n")
    for k in range(n):
        out.write(f"{k + 1} 1 {2 * r[k]:.17g} 642.9 {x[k, 0]:.17g} {x[k, 1]:.17g} {x[k, 2]:.17g}\n")
PYEOF
run overlapped --set "particles=[{species: pp, placement: file, file: $work/overlapped.data}]" \
    --set "checks.phases=[{name: start, until: 1.0e-4}, {name: stirred}]"

"$py" - "$work" stiff soft overlapped <<'PYEOF'
import sys
import h5py
import numpy as np
work, cases = sys.argv[1], sys.argv[2:]
R_V, L, R_SHAFT = 0.03, 0.04, 0.005
passed = failed = 0
for c in cases:
    res = h5py.File(f"{work}/{c}/results.h5", "r")
    e, p = res["observers/energy"], res["observers/power_draw"]
    t, E, P = e["t"][:], e["total"][:], p["power"][:]
    W = np.concatenate([[0], np.cumsum(0.5 * (P[1:] + P[:-1]) * np.diff(t))])
    D = E[0] + W - E
    Dm = np.convolve(D, np.ones(10) / 10, mode="valid")
    drop = (np.maximum.accumulate(Dm) - Dm).max()
    tr = h5py.File(f"{work}/{c}/trajectory.h5", "r")["particles/all"]
    X = tr["position/value"][:]
    V = tr["velocity/value"][:]
    rxy = np.hypot(X[..., 0], X[..., 1])
    outside = int(((rxy > R_V) | (rxy < R_SHAFT) | (X[..., 2] < 0) | (X[..., 2] > L)).any(axis=0).sum())
    finite = bool(np.isfinite(E).all() and np.isfinite(P).all() and np.isfinite(X).all()
                  and np.isfinite(V).all())
    run = res["run"].attrs
    start = res["run/overlap/start"].attrs["max"] if "start" in res["run/overlap"] else None
    extra = f", {start:.3f} R* at the start" if start is not None else ""
    print(f"{c}: dt {run['dt']:.4g} s, {len(t)} steps, {X.shape[0]} frames, max overlap "
          f"{run['max_overlap']:.3f} R*{extra}; agitator work {W[-1]:.4g} J, dissipated {D[-1]:.4g} J, "
          f"largest decrease of D {drop:.2g} J, {outside} particles outside, finite {finite}")
    ok = finite and outside == 0 and drop <= 1e-12 and D[-1] > 0 and X.shape[0] >= 15
    if c == "overlapped":
        # the first record is after one step, in which the deepest pairs open by ~0.09 R*
        ok = ok and start is not None and start > 0.75
    if ok:
        passed += 1
    else:
        failed += 1
        print(f"hard_cases: FAILED: case {c}")
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
PYEOF
