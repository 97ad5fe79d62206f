observers: [{model: lacey, label_source: axial_split}]
time: {dt: 1e-5, end: 1}
