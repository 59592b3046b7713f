# Cell floor (watermark.step) against the noise and smoothing columns of Fig 8.15: with a fixed count of 32
# cells a triplet of small range has cells below the noise an attack adds to its coefficients; the floor
# keeps every cell at least step × the band's rms coefficient wide (fewer, wider cells on those triplets).
#   ./umbi run configs/sweep_step.yaml  →  results/sweep_step/fig8_15.csv per step value, cells.csv
name: sweep_step
seed: 815
output: results/sweep_step
pipeline: watermark
datasets:
  - {name: Bunny, path: bunny00.off}
  - {name: Horse, path: horse.off}
  - {name: Head, path: max-planck-remesh10k.obj}
attacks:
  - {type: none}
  - {type: noise, strength: [0.01, 0.02, 0.03, 0.05]}
  - {type: smoothing, iterations: [1, 2, 3, 5], lambda: 0.1}
  - {type: quantization, bits: [11, 10]}
parameters:
  watermark.key: fig8.15
  watermark.patches: triangles   # the curved triangles' cell floor (the disks': watermark.disk_step)
  watermark.ber_threshold: 0.1
  watermark.step: [0, 0.05, 0.1]
  watermark.residual_fairing: 0   # the plane's heights, as measured (README); the default reads over a faired copy
