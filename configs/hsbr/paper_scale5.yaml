# The paper's matrix at size scale 5 (docs/paper-study.md): fills 40/50/60/70 % x 10-60 rpm, the
# generated configs unchanged but for 15 s of production; 3 seeds at 40 %/40 rpm and 2 at
# 40 %/10 rpm (slow) and 70 %/60 rpm (fast), so that every figure has a seed spread to read its
# error bars by. Kept in docs/results/paper/scale5: a fresh clone rebuilds the tables and figures
# without running anything. gmix study configs/hsbr/paper_scale5.yaml --cores 2  (--table-only: the cost)
study: paper_scale5
description: the paper's 4 fills x 6 speeds at size scale 5, 15 s of production; seeds at 40/40, 40/10, 70/60
base: "scale5/f{fill}_n{rpm}.yaml"
axes:
  fill: [40, 50, 60, 70]              # % of the vessel volume (the config file's name)
  rpm: [10, 20, 30, 40, 50, 60]
  seed: [1, 2, 3]
matrix:
  - {seed: [1]}
  - {fill: [40], rpm: [40], seed: [2, 3]}
  - {fill: [40], rpm: [10], seed: [2]}
  - {fill: [70], rpm: [60], seed: [2]}
set:
  time.end: 18.0                                   # s = t_L (3 s) + 15 s of production
  observers.einstein.einstein_dt: 2.5              # s: Einstein window for a 15 s run
  observers.einstein.alpha_range: [0.5, 5.0]
  checkpoint.wall_minutes: 10
keep: ../../docs/results/paper/scale5
threads: 1
throughput: {particle_steps_per_second: 4.9e6, source: "scale5/f40_n40 to t_L + 2 s, one core beside two other runs, 2026-12-21 (24515 particles, 243360 steps in 38 min of wall time)"}
figures:
  - {x: rpm, group: fill, froude: {radius: 0.067}, errors: pooled}   # error bars: the seed spread pooled over the replicated groups
  - {x: fill, group: rpm, name: vs_fill, errors: pooled}
reports: false
