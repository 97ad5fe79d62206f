# How much the deep-contact fraction moves the answers (docs/hsbr.md, "How deep is too deep"):
# the small stirred bed of study_tiny_scene.yaml at the paper's stiffness reduction (1e-3) and
# ten times stiffer (1e-2), 4 seeds each, 2.6 s of stirring. The stiffer contact cuts the share
# of contact-steps deeper than 0.5 R*; the answers' change per unit of that share, against their
# seed spread, gives the fraction at which depth moves an answer by more than its seed spread.
# gmix study configs/examples/deep_fraction_tiny.yaml --cores 2   (about 5 minutes)
study: deep_fraction_tiny
description: stiffness 1e-3 vs 1e-2 x 4 seeds on the small stirred bed, 2.6 s of stirring
base: study_tiny_scene.yaml
axes:
  contact.hertz.stiffness_scale: [1.0e-3, 1.0e-2]
  seed: [1, 2, 3, 4]
set:
  time.end: 3.0
  checks.phases: "[{{name: filling, until: 0.4}}, {{name: production}}]"
keep: ../../docs/results/deep_fraction
threads: 1
throughput: {particle_steps_per_second: 3.0e6, source: "study_tiny on the development machine"}
figures: {x: contact.hertz.stiffness_scale, group: null}
reports: false
