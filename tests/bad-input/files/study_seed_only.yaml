study: seeds
description: replicates of one case (the seed is the only axis)
base: ../../../configs/examples/study_tiny_scene.yaml
axes: {seed: [1, 2, 3]}
set: {time.end: 0.6}
reports: false
