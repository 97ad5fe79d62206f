# Validation by recovery (docs/calibration.md): the scale-5 tests run at a known point off the
# design grid (mu_s 0.55, mu_r 0.22; 5 seeds), their angles fed back as targets; the calibration
# must recover the point within its stated error, and each seed's own angles, used as targets,
# must give regions that hold the point as often as they claim. Same design and kept runs as
# scale5_from_scale3.yaml. gmix calibrate configs/calibration/recovery_scale5.yaml --cores 2
calibration: recovery_scale5
description: recovery of a known friction at size scale 5 from its own angles of repose
parameters:
  mu_s: {key: contact.hertz_mindlin_rolling.mu_s, range: [0.3, 1.0]}
  mu_r: {key: contact.hertz_mindlin_rolling.mu_r, range: [0.05, 0.6]}
tests:
  heap: {config: heap_scale5.yaml, answer: heap_angle}
  drum: {config: drum_scale5.yaml, answer: drum_angle}
design: {grid: [3, 3], seeds: [1, 2]}
surface: quadratic
targets:
  heap: {measure: {seeds: [1, 2, 3, 4, 5], set: {mu_s: 0.55, mu_r: 0.22}}}
  drum: {measure: {seeds: [1, 2, 3, 4, 5], set: {mu_s: 0.55, mu_r: 0.22}}}
truth: {mu_s: 0.55, mu_r: 0.22}
threads: 1
throughput: {particle_steps_per_second: 4.0e6, source: "the HSBR at scale 5, one case per core, fused pass, 2026-12-21"}
keep: ../../docs/results/calibration
