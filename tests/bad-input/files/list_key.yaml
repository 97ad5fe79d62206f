name: x
time:
  dt: 1e-5
  [end, steps]: 1
