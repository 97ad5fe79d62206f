# gmix contact-model reference: linear on wall_impact after 5 steps. Regenerate: test_reference -u
law: linear
fixture: wall_impact
steps: 5
particles:
  - {f: [-0.0054028283621689764, 0.11110040819278721, -0.001666453827127119], torque: [1.624070811922992e-06, 0, -5.265417920372422e-06]}
contacts:
  - {key: 9223372036854775808, history: [1.5458989961226644e-06, 0, 4.7681054366866369e-07]}
