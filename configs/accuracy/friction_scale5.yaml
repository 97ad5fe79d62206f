# What the scale-5 friction calibration changes in the answers: the HSBR at 40 % fill and 40 rpm
# with the demo's fidelity (size scale 5, no particles below d10, 1 s filling, 0.3 s settling)
# and 8 s of production, at the scale-3 friction (the paper's mu_s 0.8, mu_r 0.4) and at the
# friction calibrated at scale 5 to the same angles of repose (mu_s 0.3731, mu_r 0.5573,
# docs/calibration.md), two seeds each; walls take the particles' friction (the paper's model
# for every contact). The row of the accuracy map (docs/accuracy.md) for the friction.
# Run: gmix study configs/accuracy/friction_scale5.yaml --cores 2
study: friction_scale5
description: HSBR 40 %/40 rpm, scale 5, 8 s of production; scale-3 against calibrated scale-5 friction
base: ../hsbr/demo.yaml
axes:
  mu_s: [0.8, 0.3731]
  mu_r: [0.4, 0.5573]
  seed: [1, 2]
matrix:
  - {mu_s: [0.8], mu_r: [0.4], seed: [1, 2]}
  - {mu_s: [0.3731], mu_r: [0.5573], seed: [1, 2]}
set:
  time.end: 9.3                                     # s = t_L (1.3 s) + 8 s of production
  contact.0.mu_s: "{mu_s}"
  contact.0.mu_r: "{mu_r}"
  checkpoint.wall_minutes: 10
keep: ../../docs/results/friction_scale5
threads: 1
throughput: {particle_steps_per_second: 3.5e6, source: "the accuracy study, one case per core: 3.44e9 particle-steps in 978 s of CPU, 2026-12-17"}
