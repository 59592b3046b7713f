# The wider decision protocol (README "Session 19"): three keys × Bunny, Horse, Head × ten attacks from the mild
# to the ones the curved triangles lose (noise 0.05 %, 10 smoothing iterations, decimation 30 %, Loop
# subdivision, cropping 5 %): 90 attacked cells, one embedding per model and key. It compares the two kinds
# of patches: the default (disks) or `--set watermark.patches=triangles` (and any other parameter under test).
name: sweep_attacks
seed: 818
output: results/sweep_attacks
pipeline: watermark
datasets:
  - {name: Bunny, path: bunny00.off}
  - {name: Horse, path: horse.off}
  - {name: Head, path: max-planck-remesh10k.obj}
attacks:
  - {type: none}
  - {type: noise, strength: [0.02, 0.05]}
  - {type: smoothing, iterations: [3, 10], lambda: 0.1}
  - {type: decimation, strength: [10, 30]}
  - {type: subdivision, iterations: [1], scheme: loop}
  - {type: cropping, strength: [1, 5]}
  - {type: quantization, bits: [10]}
parameters:
  watermark.key: [k1, k2, k3]
  watermark.ber_threshold: 0.1
