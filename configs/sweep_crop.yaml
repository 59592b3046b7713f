# The cropping column over the decision protocol's six keys: 1 / 5 / 10 % of the area cut off by a plane, on
# Bunny, Horse and Head (72 cells, 54 attacked, ~8 min on 2 cores). README, "Session 15", has the numbers
# (31 of 54 with the defaults); add the variant with --set, e.g. watermark.residual_fairing_pin=true.
name: sweep_crop
seed: 815
output: results/sweep_crop
pipeline: watermark
datasets:
  - {name: Bunny, path: bunny00.off}
  - {name: Horse, path: horse.off}
  - {name: Head, path: max-planck-remesh10k.obj}
attacks:
  - {type: none}
  - {type: cropping, strength: [1, 5, 10]}
parameters:
  watermark.key: [k1, k2, k3, k4, k5, k6]
  watermark.ber_threshold: 0.1
