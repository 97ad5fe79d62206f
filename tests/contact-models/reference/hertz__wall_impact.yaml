# gmix contact-model reference: hertz on wall_impact after 5 steps. Regenerate: test_reference -u
law: hertz
fixture: wall_impact
steps: 5
particles:
  - {f: [0, 0.015144400003161744, 0]}
contacts:
  - {key: 9223372036854775808, history: []}
