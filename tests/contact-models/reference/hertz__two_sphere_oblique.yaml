# gmix contact-model reference: hertz on two_sphere_oblique after 5 steps. Regenerate: test_reference -u
law: hertz
fixture: two_sphere_oblique
steps: 5
particles:
  - {f: [-0.0064401987105978725, -0.0012092649157656764, -0.00037038050666755152]}
  - {f: [0.0064401987105978725, 0.0010539370351498284, 0.00037038050666755152]}
contacts:
  - {key: 1, history: []}
