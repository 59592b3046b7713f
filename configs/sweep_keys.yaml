# The decision protocol for watermark defaults (README, "Watermark today"): one key's table flips cells both
# ways between variants, so a change is judged on six keys × four mild attacks × Bunny, Horse and Head
# (90 cells, ~7 min on 2 cores). Six since session 12: the defaults chosen on k1–k3 recovered 28 of their 36
# attacked cells there and 18 on k4–k6, so three keys both overfit and cannot separate variants. Add the
# parameter under test to `parameters` (e.g. `watermark.sync_fairing: [0, 5]`) or pass it with --set; compare
# recovered cells per model, mean BER and mean agreement.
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
  watermark.key: [k1, k2, k3, k4, k5, k6]
  watermark.ber_threshold: 0.1
