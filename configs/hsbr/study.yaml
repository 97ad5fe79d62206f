# The paper's study: fills 40-70 % x 10-60 rpm at size scale 3, 3 seeds per case (72 cases).
# gmix study configs/hsbr/study.yaml --table-only prints what it costs; docs/study.md.
# Each case is the generated paper config of its scale at 40 % and 40 rpm, with the fill
# (mass = fill x V_v x rho_b) and the speed set per case.
study: hsbr_paper
description: fill x speed x seed at the paper's fidelity (size scale 3, full PSD, 200 s of production)
base: "scale{scale}/f40_n40.yaml"
axes:
  fill: [0.40, 0.50, 0.60, 0.70]      # bulk volume / vessel volume
  rpm: [10, 20, 30, 40, 50, 60]
  scale: [3]
  seed: [1, 2, 3]
set:
  particles.0.mass: "{fill} * 2.11539e-3 * 368.0"   # kg = fill x V_v x rho_b
  geometry.agitator.rpm: "{rpm}"
threads: 2
throughput: {particle_steps_per_second: 5.8e6, source: "the HSBR demo (12 832 particles) on the 2 cores of the development machine, 2026-12-16"}
slurm: {time_factor: 1.5, max_minutes: 1440}
figures: {x: rpm, group: fill, froude: {radius: 0.067}}
reports: true
