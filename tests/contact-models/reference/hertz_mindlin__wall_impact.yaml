# gmix contact-model reference: hertz_mindlin on wall_impact after 5 steps. Regenerate: test_reference -u
law: hertz_mindlin
fixture: wall_impact
steps: 5
particles:
  - {f: [-0.0049636925184432064, 0.015144400003161744, -0.0015310176212853502], torque: [1.4919904021960652e-06, 0, -4.8371628739009749e-06]}
contacts:
  - {key: 9223372036854775808, history: [1.5464684456648151e-06, 0, 4.7698715243229272e-07]}
