#!/usr/bin/env bash
# The study workflow end to end on configs/examples/study_tiny.yaml (2 fills x 2 speeds x 2
# seeds of a small stirred bed), through Snakemake, nothing mocked:
#  1. local: gmix study --cores 2 produces the table (8 cases, 4 groups with the seed spread),
#     the figures page and a report per case;
#  1b. with --keep, a new study folder takes the finished cases' answers from the keep folder
#      (also from a summary without the axis columns);
#  2. a second call reruns nothing; a changed override reruns only the cases whose config it
#     changes;
#  3. a case stopped by SIGTERM mid-run is retried by Snakemake and continues from its
#     checkpoint; its results equal an uninterrupted run bitwise;
#  4. Slurm (with slurm=1): a real single-node cluster (munge, slurmctld, slurmd from Debian,
#     started here with a generated slurm.conf) runs the same study through the project's
#     profile; one job is cancelled mid-run (scancel) and resumed from its checkpoint; the
#     tables equal the local ones.
# Usage: study_check.sh GMIX SOURCE_DIR WORK_DIR [slurm]
set -uo pipefail
gmix=$1 src=$2 d=$3 mode=${4:-local}
py=/usr/bin/python3
study="$src/configs/examples/study_tiny.yaml"
rm -rf "$d" && mkdir -p "$d"
pass=0 fail=0
ok() { echo "ok: $1"; pass=$((pass + 1)); }
bad() { echo "FAILED: $1"; fail=$((fail + 1)); }
rows() { $py -c "import csv,sys; print(len(list(csv.DictReader(open(sys.argv[1])))))" "$1"; }
finish() {
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
  exit $?
}
command -v snakemake >/dev/null || { bad "snakemake is not installed (scripts/setup installs it)"; finish; }

# wait (up to $2 s) until the gmix run of case $1 of study folder $3 is past its start, print its pid
running_case() {
  local case=$1 t=$2 dir=$3 pid=""
  for _ in $(seq $((t * 20))); do
    pid=$(pgrep -f "gmix run cases/$case/config.yaml" | head -1)
    if [ -n "$pid" ] && grep -q "time step" "$dir/cases/$case/run.log" 2>/dev/null; then
      echo "$pid"
      return 0
    fi
    sleep 0.05
  done
  return 1
}

if [ "$mode" = local ]; then
  # 1. local run
  A="$d/A"
  "$gmix" study "$study" --out "$A" --cores 2 --keep "$d/kept" >"$d/A.log" 2>&1
  rc=$?
  if [ $rc -eq 0 ] && [ "$(rows "$A/table.csv")" = 8 ] && [ "$(rows "$A/groups.csv")" = 4 ] &&
    [ -f "$A/table.h5" ] && [ -f "$A/figures/index.html" ] && [ -f "$A/figures/tm_xy.png" ] &&
    [ -f "$A/figures/tm_xy_vs_fill.png" ] && [ -f "$A/figures/tm_xy_Fr.png" ] &&
    [ "$(ls "$A"/cases/*/plots/report.html | wc -l)" = 8 ]; then
    ok "local study: 8 cases, 4 groups, table.h5, both sets of figures, 8 reports"
  else
    bad "local study (rc $rc)"
    tail -20 "$d/A.log"
  fi
  # the groups carry the seed spread: 2 replicates and a standard error per group
  if $py - "$A/groups.csv" <<'EOF'; then ok "groups: 2 replicates each, s.e. of tm_xy over seeds > 0"; else bad "groups lack the seed spread"; fi
import csv, math, sys
g = list(csv.DictReader(open(sys.argv[1])))
assert all(r["replicates"] == "2" for r in g), [r["replicates"] for r in g]
assert all(float(r["se_tm_xy"]) > 0 and math.isfinite(float(r["se_tm_xy"])) for r in g)
assert all(float(r["particles"]) > 0 for r in g)
EOF
  # the trend table has both sets: tm_xy against rpm per fill and against fill per rpm,
  # each slope from the group means of its two points
  if $py - "$A/figures/trends.csv" "$A/groups.csv" <<'EOF'; then ok "trends.csv: tm_xy slopes and steps against rpm per fill and against fill per rpm match the group means"; else bad "trends.csv lacks a set or a slope is wrong"; fi
import csv, math, sys
t = [r for r in csv.DictReader(open(sys.argv[1])) if r["answer"].startswith("cross-section")]
g = list(csv.DictReader(open(sys.argv[2])))
assert sorted((r["x"], r["group axis"], r["group"]) for r in t) == [
    ("fill", "rpm", "30"), ("fill", "rpm", "60"), ("rpm", "fill", "0.3"), ("rpm", "fill", "0.5")], t
m = {(float(r["axis:fill"]), float(r["axis:rpm"])): float(r["tm_xy"]) for r in g}
for r in t:
    v = float(r["group"])
    if r["x"] == "rpm":
        want = (m[(v, 60.0)] - m[(v, 30.0)]) / 30.0
    else:
        want = (m[(0.5, v)] - m[(0.3, v)]) / 0.2
    assert abs(float(r["slope per unit of x"]) - want) <= 1e-9 * abs(want), (r, want)
    # one step: its sign is the slope's, in brackets when within twice the combined s.e.
    # (the seeds' own s.e. against rpm, the pooled seed spread against fill: errors: pooled)
    # (the pooled s.e. is never below the fits' error of the mean, mean fit sigma / sqrt(n))
    def err(q):
        if r["x"] == "rpm":
            return float(q["se_tm_xy"])
        return max(float(q["pooled_se_tm_xy"]), float(q["mean_fit_sigma_tm_xy"]) / 2 ** 0.5)
    assert r["errors"] == "seeds" if r["x"] == "rpm" else r["errors"] in ("pooled", "fit",
                                                                         "fit/pooled"), r
    e = {(float(q["axis:fill"]), float(q["axis:rpm"])): err(q) for q in g}
    pair = [(v, 30.0), (v, 60.0)] if r["x"] == "rpm" else [(0.3, v), (0.5, v)]
    sgn = "+" if want > 0 else "-"
    d = abs(m[pair[1]] - m[pair[0]])
    assert r["steps"] == (sgn if d > 2 * math.hypot(e[pair[0]], e[pair[1]]) else f"({sgn})"), r
EOF
  # the trend fit against numpy's weighted polyfit: the unscaled covariance for points on a
  # line within their errors, the chi^2-scaled one for points that scatter more (a curve)
  if PYTHONDONTWRITEBYTECODE=1 $py - "$src/apps/study" <<'EOF'; then ok "trend slopes and s.e. equal numpy's weighted polyfit, widened by chi^2/dof"; else bad "trend fit"; fi
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import gmix_study as g
x = [10.0, 40.0, 60.0, 80.0]
e = [0.3, 0.2, 0.4, 0.3]
for y in ([30.1, 21.0, 15.1, 8.8], [30.0, 18.0, 17.0, 20.0]):
    b, se, chi2 = g.trend(x, y, e)
    p, cs = np.polyfit(x, y, 1, w=[1 / s for s in e], cov="unscaled")
    _, cv = np.polyfit(x, y, 1, w=[1 / s for s in e], cov=True)
    r = np.array(y) - np.polyval(p, x)
    want_chi2 = float(np.sum((r / np.array(e)) ** 2) / 2)
    assert abs(b - p[0]) < 1e-12 * abs(p[0]) and abs(chi2 - want_chi2) < 1e-9 * want_chi2, (b, p, chi2)
    want = np.sqrt(cs[0, 0]) if want_chi2 <= 1 else np.sqrt(cv[0, 0])
    assert abs(se - want) < 1e-9 * want, (y, se, want, chi2)
assert g.steps(x, [30.0, 18.0, 17.9, 20.0], e) == "- (-) +"
assert g.steps(x, [30.0, 18.0, 17.9, 20.0], [0.3, 0.2, 0.0, 0.3]) == "- -? +?"
EOF
  # the seed spread pooled over the groups (seed_spread.csv, pooled_se_* in groups.csv) against
  # numpy from the cases of table.csv, and the reported axial mixing time: the Lacey fit where
  # the production covers two mixing times, else the diffusion model's prediction
  if $py - "$A/table.csv" "$A/groups.csv" "$A/seed_spread.csv" <<'EOF'; then ok "seed_spread.csv and pooled_se_tm_xy equal numpy's pooled relative sd; tm_z_reported follows the 2 tm rule"; else bad "pooled seed spread or tm_z_reported"; fi
import csv, math, sys
import numpy as np
cases = list(csv.DictReader(open(sys.argv[1])))
groups = list(csv.DictReader(open(sys.argv[2])))
spread = {r["answer"]: r for r in csv.DictReader(open(sys.argv[3]))}
by = {}
for c in cases:
    by.setdefault((c["axis:fill"], c["axis:rpm"]), []).append(float(c["tm_xy"]))
rel = np.concatenate([np.array(v) / np.mean(v) - 1 for v in by.values()])
want = math.sqrt(float(np.sum(rel ** 2)) / sum(len(v) - 1 for v in by.values()))
got = float(spread["tm_xy"]["relative_sd"])
assert abs(got - want) < 1e-12 * want and spread["tm_xy"]["dof"] == "4", (got, want)
for r in groups:
    v = by[(r["axis:fill"], r["axis:rpm"])]
    pse = want * abs(np.mean(v)) / math.sqrt(len(v))
    assert abs(float(r["pooled_se_tm_xy"]) - pse) < 1e-9 * pse, (r["pooled_se_tm_xy"], pse)
for c in cases:
    tm, T = float(c["tm_z"]), float(c["window_z"])
    fitted = c["status_z"] == "converged" and T >= 2 * tm
    assert c["tm_z_source"] == ("fitted" if fitted else "predicted"), c["case"]
    want = tm if fitted else float(c["tm_z_pred_model"])
    assert float(c["tm_z_reported"]) == want and float(c["sigma_tm_z_reported"]) > 0, c["case"]
    assert abs(float(c["window_over_tm_z"]) - T / want) < 1e-12 * T / want
EOF
  # pooled error bars: every point of a figure set with errors: pooled carries the pooled s.e.
  if PYTHONDONTWRITEBYTECODE=1 $py - "$src/apps/study" "$A/groups.csv" <<'EOF'; then ok "error_bar: pooled s.e. (never below the fits' error of the mean) for errors: pooled, the group's own seeds otherwise, fit sigma last"; else bad "error_bar"; fi
import csv, sys
sys.path.insert(0, sys.argv[1])
import gmix_study as g
r = next(csv.DictReader(open(sys.argv[2])))
pse, fit = float(r["pooled_se_tm_xy"]), float(r["mean_fit_sigma_tm_xy"]) / 2 ** 0.5
assert r["n_tm_xy"] == "2"
assert g.error_bar(r, "tm_xy", "pooled") == ((fit, "fit") if fit > pse else (pse, "pooled"))
assert g.error_bar(r, "tm_xy", "seeds") == (float(r["se_tm_xy"]), "seeds")
# the pooled s.e. never below the fits' own error of the mean
low = {"pooled_se_tm_xy": "0.01", "mean_fit_sigma_tm_xy": "0.4", "n_tm_xy": "4"}
assert g.error_bar(low, "tm_xy", "pooled") == (0.2, "fit")
assert g.error_bar(dict(low, pooled_se_tm_xy="0.3"), "tm_xy", "pooled") == (0.3, "pooled")
assert g.error_bar({"mean_fit_sigma_tm_xy": "0.5"}, "tm_xy", "pooled") == (0.5, "fit")
assert g.error_bar({}, "tm_xy", "seeds") == (0.0, "none")
EOF
  # the short-run protocol: the observers again on the first 0.3 and 0.6 s of the 60 rpm cases;
  # over the whole trajectory the offline Lacey fit equals the in-situ one exactly
  if [ -f "$A/protocol.csv" ] && $py - "$A/protocol.csv" <<'EOF'; then ok "protocol.csv: 4 cases x 3 windows, the whole-trajectory tm_z equals the in-situ one"; else bad "protocol.csv"; fi
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 12, len(rows)
assert sorted({r["window"] for r in rows}) == ["T0.3", "T0.6", "all"]
full = [r for r in rows if r["window"] == "all"]
assert all(r["tm_z"] == r["tm_z_full_run"] and math.isfinite(float(r["tm_z"])) for r in full)
assert all(float(r["cost_fraction"]) < 1 for r in rows if r["window"] != "all")
assert all(math.isfinite(float(r["tm_z_pred_einstein"])) for r in rows)
EOF
  # the case table prints the cost of each case
  if grep -q "predicted" "$d/A.log" && grep -q "fill0.5_rpm60_seed2" "$d/A.log"; then
    ok "case table with particles, steps and predicted time"
  else bad "case table missing"; fi

  # 1b. the keep folder: a new study folder takes every answer from it and runs nothing; a
  # kept case whose config differs from the generated one runs again
  K="$d/kept" B="$d/B"
  if [ "$(ls "$K"/cases/*/summary.json | wc -l)" = 8 ] && [ "$(ls "$K"/cases/*/config.yaml | wc -l)" = 8 ] &&
    [ "$(ls "$K"/cases/*/segments.json | wc -l)" = 8 ] && [ "$(ls "$K"/cases/*/short.json | wc -l)" = 4 ]; then
    ok "keep folder: 8 configs, summaries and attempt logs, 4 short-run results"
  else bad "keep folder incomplete"; ls -R "$K" | head -20; fi
  # a case kept by an older version of the study, before its axes were added, has the same
  # config but no axis columns in its summary: the table takes them from the study
  $py -c 'import json, sys; s = json.load(open(sys.argv[1]));
json.dump({k: v for k, v in s.items() if not k.startswith("axis:")}, open(sys.argv[1], "w"))' \
    "$K/cases/fill0.3_rpm60_seed2/summary.json"
  "$gmix" study "$study" --out "$B" --cores 2 --keep "$K" >"$d/B.log" 2>&1
  rc=$?
  if [ $rc -eq 0 ] && [ "$(grep -c "^rule run:" "$d/B.log")" = 0 ] && grep -q "8 kept in" "$d/B.log" &&
    $py "$src/tests/integration/compare_tables.py" "$A" "$B" >"$d/cmpB.log" 2>&1 &&
    cmp -s "$A/protocol.csv" "$B/protocol.csv" && [ -f "$B/figures/index.html" ]; then
    ok "a new study folder with the keep folder runs nothing; same table, protocol and figures"
  else bad "study from the keep folder (rc $rc)"; tail -5 "$d/B.log"; cat "$d/cmpB.log"; fi
  echo "# edited" >>"$K/cases/fill0.3_rpm30_seed1/config.yaml"
  "$gmix" study "$study" --out "$B" --cores 2 --keep "$K" >"$d/B2.log" 2>&1
  rc=$?
  if [ $rc -eq 0 ] && [ "$(grep -c "^rule run:" "$d/B2.log")" = 1 ] &&
    grep -q "case=fill0.3_rpm30_seed1" "$d/B2.log" &&
    [ "$(grep -c "for another config" "$d/B2.log")" = 1 ] &&
    grep -q "^  fill0.3_rpm30_seed1: kept in .* for another config (.* lines kept, .* now): it runs again" "$d/B2.log" &&
    cmp -s "$B/cases/fill0.3_rpm30_seed1/config.yaml" "$K/cases/fill0.3_rpm30_seed1/config.yaml" &&
    $py "$src/tests/integration/compare_tables.py" "$A" "$B" >"$d/cmpB2.log" 2>&1; then
    ok "a kept case with another config ran again (only it, the study said why), and was kept anew; same table"
  else bad "kept case with another config (rc $rc)"; grep "rule run\|case=" "$d/B2.log" | head; cat "$d/cmpB2.log"; fi
  # --interim: the tables and figures of the cases finished so far, nothing run
  rm -rf "$d/K5" && cp -r "$K" "$d/K5" && rm -rf "$d/K5/cases/fill0.5_rpm60_seed1" "$d/K5/cases/fill0.5_rpm60_seed2" "$d/K5/cases/fill0.3_rpm30_seed2"
  "$gmix" study "$study" --out "$d/I" --keep "$d/K5" --interim >"$d/I.log" 2>&1
  rc=$?
  if [ $rc -eq 0 ] && [ "$(rows "$d/I/interim/table.csv")" = 5 ] && [ "$(rows "$d/I/interim/groups.csv")" = 3 ] &&
    [ -f "$d/I/interim/seed_spread.csv" ] && [ -f "$d/I/interim/figures/index.html" ] &&
    ! ls "$d/I/cases/"*/results.h5 >/dev/null 2>&1 && grep -q "interim: 5 of 8 cases" "$d/I.log"; then
    ok "--interim: 5 of 8 cases kept give table, groups, seed spread and figures; nothing ran"
  else bad "--interim (rc $rc)"; tail -5 "$d/I.log"; fi

  # 2. nothing reruns; a changed override reruns only the cases it changes
  stamp() { stat -c %Y "$A"/cases/*/results.h5 | md5sum; }
  before=$(stamp)
  "$gmix" study "$study" --out "$A" --cores 2 >"$d/A2.log" 2>&1
  if grep -q "Nothing to be done" "$d/A2.log" && [ "$(stamp)" = "$before" ]; then
    ok "a second call reruns nothing"
  else bad "a second call reran something"; tail -5 "$d/A2.log"; fi
  # a changed set of figures redraws the figures and nothing else
  mkdir -p "$d/figs"
  cp "$src/configs/examples/study_tiny_scene.yaml" "$d/figs/"
  grep -v "name: vs_fill" "$study" >"$d/figs/study.yaml"
  "$gmix" study "$d/figs/study.yaml" --out "$A" --cores 2 >"$d/A2f.log" 2>&1
  if [ "$(grep -c "^localrule figures:" "$d/A2f.log")" = 1 ] && [ "$(grep -c "^rule run:\|^localrule table:" "$d/A2f.log")" = 0 ] &&
    [ -f "$A/figures/tm_xy.png" ] && [ ! -e "$A/figures/tm_xy_vs_fill.png" ] && [ "$(stamp)" = "$before" ]; then
    ok "a changed set of figures redrew the figures only (and removed the dropped set's PNGs)"
  else bad "changed figure sets"; grep "rule " "$d/A2f.log"; ls "$A/figures" | head -3; fi
  # time.v_check = rpm / 60: 0.5 (unchanged) at 30 rpm, 1.0 at 60 rpm
  mkdir -p "$d/changed"
  cp "$src/configs/examples/study_tiny_scene.yaml" "$d/changed/"
  sed 's|^  geometry.agitator.rpm: "{rpm}"|&\n  time.v_check: "{rpm} / 60"|' "$study" >"$d/changed/study.yaml"
  m30=$(stat -c %Y "$A"/cases/*rpm30*/results.h5 | md5sum)
  "$gmix" study "$d/changed/study.yaml" --out "$A" --cores 2 >"$d/A3.log" 2>&1
  nrun=$(grep -c "^rule run:" "$d/A3.log")
  if [ "$nrun" = 4 ] && [ "$(stat -c %Y "$A"/cases/*rpm30*/results.h5 | md5sum)" = "$m30" ]; then
    ok "a changed override reran the 4 cases it changes (60 rpm) and kept the 30 rpm ones"
  else bad "changed override: $nrun cases reran (expected 4)"; fi
  "$gmix" study "$study" --out "$A" --cores 2 >"$d/A4.log" 2>&1 # back to the original

  # 3. SIGTERM mid-run, retried by Snakemake from the checkpoint
  c=fill0.5_rpm60_seed1
  cp "$A/cases/$c/results.h5" "$d/ref_results.h5"
  rm -rf "$A/cases/$c/results.h5" "$A/cases/$c/segments.json" "$A/cases/$c/summary.json" "$A/cases/$c/plots"
  "$gmix" study "$study" --out "$A" --cores 2 >"$d/A5.log" 2>&1 &
  spid=$!
  if pid=$(running_case $c 60 "$A"); then
    sleep 2
    kill -TERM "$pid"
  else bad "case $c did not start"; fi
  wait $spid
  rc=$?
  if [ $rc -eq 0 ] && $py - "$A/cases/$c/segments.json" <<'EOF'; then ok "SIGTERM mid-run: exit 143, checkpoint, retried with --restart"; else bad "SIGTERM retry (rc $rc)"; cat "$A/cases/$c/segments.json"; tail -20 "$d/A5.log"; fi
import json, sys
s = json.load(open(sys.argv[1]))
assert len(s) == 2 and s[0]["exit"] == 143 and not s[0]["restart"], s
assert s[1]["exit"] == 0 and s[1]["restart"], s
EOF
  if $py "$src/tests/integration/compare_h5.py" "$d/ref_results.h5" "$A/cases/$c/results.h5" \
    --only /observers --only /final >"$d/cmp.log" 2>&1; then
    ok "the resumed case equals the uninterrupted one bitwise (observers, final state)"
  else bad "resumed case differs"; head -5 "$d/cmp.log"; fi
  finish
fi

# 4. Slurm
[ "$(id -u)" = 0 ] || { bad "the Slurm test starts munged, slurmctld and slurmd: run it as root"; finish; }
for p in munged slurmctld slurmd sbatch; do
  command -v $p >/dev/null || [ -x /usr/sbin/$p ] || { bad "$p is missing (scripts/setup installs Slurm)"; finish; }
done
S="$d/slurm"
mkdir -p "$S/state" "$S/spool" "$S/log"
host=$(hostname)
cat >"$S/slurm.conf" <<EOF
ClusterName=gmixtest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$((16000 + RANDOM % 2000))
SlurmdPort=$((18000 + RANDOM % 2000))
AuthType=auth/munge
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/log/slurmctld.log
SlurmdLogFile=$S/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
KillWait=30
MinJobAge=600
NodeName=$host CPUs=$(nproc) RealMemory=4000 State=UNKNOWN
PartitionName=gmixtest Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$S/slurm.conf"
cleanup() {
  scancel --partition=gmixtest >/dev/null 2>&1
  [ -f "$S/slurmd.pid" ] && kill "$(cat "$S/slurmd.pid")" 2>/dev/null
  [ -f "$S/slurmctld.pid" ] && kill "$(cat "$S/slurmctld.pid")" 2>/dev/null
  [ -n "${mpid:-}" ] && kill "$mpid" 2>/dev/null
}
trap cleanup EXIT
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  [ -f /etc/munge/munge.key ] || /usr/sbin/mungekey --create 2>/dev/null || { bad "no munge key"; finish; }
  mkdir -p /run/munge && chown munge:munge /run/munge /etc/munge/munge.key 2>/dev/null
  su -s /bin/sh munge -c /usr/sbin/munged 2>/dev/null || /usr/sbin/munged --force
  mpid=$(pgrep -x munged | head -1)
  sleep 1
fi
munge -n | unmunge >/dev/null || { bad "munge does not work"; finish; }
/usr/sbin/slurmctld || { bad "slurmctld did not start"; cat "$S/log/slurmctld.log"; finish; }
/usr/sbin/slurmd || { bad "slurmd did not start"; cat "$S/log/slurmd.log"; finish; }
for _ in $(seq 100); do sinfo -h -o %t 2>/dev/null | grep -q idle && break; sleep 0.2; done
if sinfo -h -o %t | grep -q idle; then ok "single-node Slurm is up ($(sinfo -h -o '%P %D %c'))"
else bad "the Slurm node is not idle"; sinfo; tail "$S/log/slurmd.log"; finish; fi

L="$d/local" C="$d/cluster"
"$gmix" study "$study" --out "$L" --cores 2 >"$d/local.log" 2>&1 || { bad "local reference run"; tail "$d/local.log"; }
"$gmix" study "$study" --out "$C" --slurm >"$d/cluster.log" 2>&1 &
spid=$!
c=fill0.3_rpm30_seed2
job=""
for _ in $(seq 1200); do
  job=$(squeue -h -t R -n "gmix-$c" -o %i 2>/dev/null | head -1)
  [ -n "$job" ] && grep -q "time step" "$C/cases/$c/run.log" 2>/dev/null && break
  job=""
  sleep 0.1
done
if [ -n "$job" ]; then
  sleep 2
  scancel "$job" && ok "cancelled job $job (case $c) mid-run"
else bad "the job of case $c never ran"; fi
wait $spid
rc=$?
if [ $rc -eq 0 ] && [ "$(rows "$C/table.csv")" = 8 ]; then ok "Slurm study finished (8 cases)"
else bad "Slurm study (rc $rc)"; tail -30 "$d/cluster.log"; fi
if $py - "$C/cases/$c/segments.json" <<'EOF'; then ok "the cancelled case was resubmitted and continued from its checkpoint"; else bad "cancelled case"; cat "$C/cases/$c/segments.json"; fi
import json, sys
s = json.load(open(sys.argv[1]))
assert len(s) >= 2 and s[0]["exit"] != 0 and s[-1]["exit"] == 0 and s[-1]["restart"], s
EOF
if $py "$src/tests/integration/compare_tables.py" "$L" "$C" >"$d/cmp.log" 2>&1; then
  ok "the Slurm tables equal the local ones ($(tail -1 "$d/cmp.log"))"
else bad "Slurm and local tables differ"; cat "$d/cmp.log"; fi
finish
