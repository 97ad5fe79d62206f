# written by apps/tools/accuracy_map.py from the accuracy study; gmix check quotes it
scene: "HSBR 40 %/40 rpm, scale 5, 8 s of production; one setting at a time around the reference"
source: "docs/accuracy.md"
noise: "seed spread (sd of single runs) at the reference: tm_xy 2 %, cycle mean 1 %, cycle median 3 %, CG cycle 0 %, D Einstein 2 %, D cycle 3 %, D model 5 %, tm_z from D 5 %, power 3 %"
entries:
  - {"block": "time", "key": "dt.rayleigh_fraction", "value": 0.1, "setting": "dt 0.1 x Rayleigh", "relative_cost": 1.875, "says": "beyond the seed noise: tm_xy +8 %, CG cycle +0 %; the others within it"}
  - {"block": "time", "key": "dt.rayleigh_fraction", "value": 0.3, "setting": "dt 0.3 x Rayleigh", "relative_cost": 0.673, "says": "beyond the seed noise: tm_xy +6 %, CG cycle -0 %, D cycle +14 %; the others within it"}
  - {"block": "contact", "model": "hertz", "key": "stiffness_scale", "value": 0.0001, "setting": "stiffness_scale 0.0001", "relative_cost": 0.453, "says": "beyond the seed noise: tm_xy +39 %, cycle mean +10 %, cycle median +7 %, CG cycle +29 %, D cycle +8 %, power -34 %; the others within it"}
  - {"block": "contact", "model": "hertz", "key": "stiffness_scale", "value": 0.01, "setting": "stiffness_scale 0.01", "relative_cost": 2.297, "says": "beyond the seed noise: tm_xy -18 %, CG cycle -8 %, D cycle -8 %, power +52 %; the others within it"}
  - {"block": "particles", "key": "radius.psd.size_scale", "value": 7.0, "setting": "size scale 7", "relative_cost": 0.254, "says": "beyond the seed noise: tm_xy -40 %, cycle mean -14 %, cycle median -16 %, CG cycle -27 %, D Einstein +17 %, D cycle +12 %, D model +60 %, tm_z from D -37 %, power +20 %"}
  - {"block": "contact", "model": "rolling", "key": "mu_r", "value": 0.0, "setting": "rolling mu_r 0.0", "relative_cost": 1.006, "says": "beyond the seed noise: tm_xy +64 %, cycle mean +51 %, cycle median +62 %, CG cycle +162 %, D Einstein -16 %, D model -23 %, tm_z from D +30 %, power -68 %; the others within it"}
  - {"block": "contact", "model": "mindlin", "key": "tangential_damping", "value": "false", "setting": "tangential dashpot false", "relative_cost": 0.988, "says": "beyond the seed noise: tm_xy +5 %, CG cycle +2 %; the others within it"}
  - {"block": "contact", "model": "mindlin", "key": "pairs.mu_s", "value": 0.4, "setting": "wall friction 0.4", "relative_cost": 0.998, "says": "beyond the seed noise: tm_xy -36 %, cycle mean +13 %, cycle median +12 %, CG cycle +0 %, D Einstein -8 %, D cycle -6 %, power -33 %; the others within it"}
  - {"block": "time", "key": "dt.rayleigh_fraction", "value": 0.2, "setting": "dt 0.2 x Rayleigh", "relative_cost": 1.0, "says": "the map's reference"}
  - {"block": "contact", "model": "hertz", "key": "stiffness_scale", "value": 0.001, "setting": "stiffness_scale 0.001", "relative_cost": 1.0, "says": "the map's reference"}
  - {"block": "particles", "key": "radius.psd.size_scale", "value": 5.0, "setting": "size scale 5", "relative_cost": 1.0, "says": "the map's reference"}
  - {"block": "contact", "model": "rolling", "key": "mu_r", "value": 0.4, "setting": "rolling mu_r 0.4", "relative_cost": 1.0, "says": "the map's reference"}
  - {"block": "contact", "model": "mindlin", "key": "tangential_damping", "value": true, "setting": "tangential dashpot True", "relative_cost": 1.0, "says": "the map's reference"}
  - {"block": "contact", "model": "mindlin", "key": "pairs.mu_s", "value": 0.8, "setting": "wall friction 0.8", "relative_cost": 1.0, "says": "the map's reference"}
