# The decision protocol for watermark defaults (README, "Watermark today"): one key's table flips cells both
# ways between variants, so a change is judged on three keys × four mild attacks × Bunny, Horse and Head
# (45 cells, ~3.5 min on 2 cores). Add the parameter under test to `parameters` (e.g.
# `watermark.sync_fairing: [0, 5]`) or pass it with --set; compare recovered cells per model.
name: sweep_keys
seed: 815
output: results/sweep_keys
pipeline: watermark
datasets:
  - {name: Bunny, path: bunny00.off}
  - {name: Horse, path: horse.off}
  - {name: Head, path: max-planck-remesh10k.obj}
attacks:
  - {type: none}
  - {type: noise, strength: [0.02]}
  - {type: smoothing, iterations: [2], lambda: 0.1}
  - {type: decimation, strength: [5]}
  - {type: cropping, strength: [1]}
parameters:
  watermark.key: [k1, k2, k3]
  watermark.ber_threshold: 0.1
