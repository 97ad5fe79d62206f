# The study run on the development machine (2 cores, about 10 machine-hours): the demo's
# fidelity (size scale 5, no particles below d10, 1 s filling, 0.3 s settling) with 30 s of
# production, at 40 % x 10/40/60 rpm, 25/55/70 % x 40 rpm, and 40 %/40 rpm with 3 seeds; and
# 40 %/40 rpm with 60 s of production and frames every 0.1 s, the reference of the short-run
# protocol (docs/study.md).
# Results: docs/results/study/ and docs/study.md. gmix study configs/hsbr/study_here.yaml --cores 2
study: hsbr_here
description: scale 5 (clipped PSD), 30 s of production; 40 % x 10/40/60 rpm, 25/55/70 % x 40 rpm, 40 %/40 rpm x 3 seeds
base: demo.yaml
axes:
  fill: [0.25, 0.40, 0.55, 0.70]
  rpm: [10, 40, 60]
  time.end: [31.3, 61.3]              # s = t_L (1.3 s) + 30 or 60 s of production
  observers.h5md_writer.interval: [1.0, 0.1]    # s between trajectory frames
  seed: [1, 2, 3, 4]
matrix:
  - {fill: [0.40], rpm: [10, 40, 60], time.end: [31.3], observers.h5md_writer.interval: [1.0], seed: [1]}
  - {fill: [0.25, 0.55, 0.70], rpm: [40], time.end: [31.3], observers.h5md_writer.interval: [1.0], seed: [1]}
  - {fill: [0.40], rpm: [40], time.end: [31.3], observers.h5md_writer.interval: [1.0], seed: [2, 3]}
  - {fill: [0.40], rpm: [40], time.end: [61.3], observers.h5md_writer.interval: [0.1], seed: [4]}
set:
  particles.0.mass: "{fill} * 2.11539e-3 * 368.0"   # kg = fill x V_v x rho_b
  geometry.agitator.rpm: "{rpm}"
  observers.einstein.einstein_dt: 5.0                      # s: Einstein window for a 30 s run
  observers.einstein.alpha_range: [1.0, 10.0]
  checkpoint.wall_minutes: 10
  contact.0.mu_s: 0.8                 # the study was run at the scale-3 friction, before the
  contact.0.mu_r: 0.4                 # scale-5 calibration (docs/calibration.md)
keep: ../../docs/results/study       # each finished case's config, summary and attempts
threads: 1
throughput: {particle_steps_per_second: 3.5e6, source: "the accuracy study, one case per core: 3.44e9 particle-steps in 978 s of CPU, 2026-12-17"}
figures:                             # against speed at 40 % fill; against fill at 40 rpm
  - {x: rpm, group: fill, froude: {radius: 0.067}, where: {time.end: 31.3}}
  - {x: fill, group: rpm, where: {time.end: 31.3, rpm: 40}, name: vs_fill}
reports: true
protocol: {windows: [10, 20, 30, 40], where: {time.end: 61.3}}   # short-run protocol on the 60 s reference (30: the other cases' production)
