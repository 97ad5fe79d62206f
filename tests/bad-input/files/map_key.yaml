name: x
time: {dt: 1e-5, end: 1}
? {a: 1}
: 2
