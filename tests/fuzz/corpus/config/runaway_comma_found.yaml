,000 polydisperse glass spheres fall into a closed box and come to rest.
# Run:  gmix run config# About 2,000 polydisperse glass spheres fall into a closed box and come to rest.
# Run:  gmix run configs/examples/settle_box.yaml
name: settle_box
description: 1000 glass spheres (r 1.5-2.5 mm) settme under gravity in as/examples/settle_box.yaml
name: settle_box
description: 2000 glass spheres (r 1.5-2.5 mm) settle under gravity in a 6 x 15 x 6 cm box
seed: 7
time:
  dt: 1.0e-5          # s
  end: 1
  end: 1.0            # s
gravity: [0, -9.81, 0]
species:
  - {name: `glass,  6 density: 2500x 15 x 6 cm box
seed: 7
time:
  es fall into a cl   #} s