# gmix contact-model reference: hertz_mindlin_rolling on wall_impact after 5 steps. Regenerate: test_reference -u
law: hertz_mindlin_rolling
fixture: wall_impact
steps: 5
particles:
  - {f: [-0.0049790766159716615, 0.015144400003161744, -0.0015385707704115847], torque: [1.0868211092221938e-06, 0, -3.9904373996679649e-06]}
contacts:
  - {key: 9223372036854775808, history: [1.5486970044609007e-06, 0, 4.7808751826052771e-07, 2.5185410395063876e-07, 0, 1.2323154859171326e-07]}
