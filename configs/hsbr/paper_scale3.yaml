# The anchor at the paper's fidelity (docs/paper-study.md): size scale 3, full PSD, 40 %/40 rpm
# with 30 s of production (112 313 particles), and 70 %/10 rpm, the paper's slowest corner
# (about 196 000 particles), if the first leaves time. Periodic checkpoints; continues across
# sessions from a frozen install (docs/study.md). Kept in docs/results/paper/scale3.
# gmix study configs/hsbr/paper_scale3.yaml --cores 1   (--table-only: the cost)
study: paper_scale3
description: the paper's fidelity (size scale 3), 30 s of production, 40 %/40 rpm and 70 %/10 rpm
base: "scale3/f{fill}_n{rpm}.yaml"
axes:
  fill: [40, 70]
  rpm: [40, 10]
matrix:
  - {fill: [40], rpm: [40]}
  - {fill: [70], rpm: [10]}
set:
  time.end: 33.0                                   # s = t_L (3 s) + 30 s of production
  observers.einstein.einstein_dt: 5.0              # s: Einstein window for a 30 s run
  observers.einstein.alpha_range: [1.0, 10.0]
  checkpoint.wall_minutes: 10
keep: ../../docs/results/paper/scale3
threads: 1
throughput: {particle_steps_per_second: 4.9e6, source: "the scale-5 paper config on the fused pass, one core beside two other runs, 2026-12-21"}
figures: {x: rpm, group: fill}
reports: false
