# The calibration smoke test (CI, about two minutes on 2 cores): mu_s and mu_r of a 3 mm
# material from a tiny heap and a tiny drum, targets measured at a known point (mu_s 0.5,
# mu_r 0.2; truth: turns on the recovery check). A 2 x 2 grid and interaction surfaces (1, mu_s, mu_r, mu_s mu_r): far too
# coarse for an answer, enough to run every step. gmix calibrate configs/calibration/tiny.yaml
calibration: tiny
description: the calibration workflow on seconds-long tests
parameters:
  mu_s: {key: contact.hertz_mindlin_rolling.mu_s, range: [0.2, 0.8]}
  mu_r: {key: contact.hertz_mindlin_rolling.mu_r, range: [0.05, 0.4]}
tests:
  heap: {config: tiny_heap.yaml, answer: heap_angle}
  drum: {config: tiny_drum.yaml, answer: drum_angle}
design: {grid: [2, 2], seeds: [1, 2]}
surface: interaction
targets:
  heap: {measure: {config: tiny_heap.yaml, seeds: [1, 2, 3], set: {mu_s: 0.5, mu_r: 0.2}}}
  drum: {measure: {config: tiny_drum.yaml, seeds: [1, 2, 3], set: {mu_s: 0.5, mu_r: 0.2}}}
truth: {mu_s: 0.5, mu_r: 0.2}
throughput: {particle_steps_per_second: 2.0e6, source: "small scenes on this machine, 2026-12"}
