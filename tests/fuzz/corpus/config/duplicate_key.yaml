name: x
time: {dt: 1e-5, dt: 1e-2, end: 1}
