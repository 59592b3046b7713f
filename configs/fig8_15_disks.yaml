# Fig 8.15 with one geodesic disk per seed as the watermark's patches (watermark.patches: disks; README
# "Session 19") instead of the chapter's curved triangles: the same models, attacks and key as
# configs/fig8_15.yaml, with the disks' embedding settings (three transfers a round, rounds until the blind
# detector's mean disk agreement reaches 0.9 within the 0.05 % MRMS budget). Needs the shared collection.
#   ./umbi run configs/fig8_15_disks.yaml  →  results/fig8_15_disks/fig8_15.csv, fig8_15_ber10.csv, cells.csv
name: fig8_15_disks
seed: 815
output: results/fig8_15_disks
pipeline: watermark
datasets:
  - {name: Bunny, path: bunny00.off}
  - {name: Horse, path: horse.off}
  - {name: Head, path: max-planck-remesh10k.obj}
attacks:
  - {type: none}
  - {type: noise, strength: [0.01, 0.02, 0.03, 0.04, 0.05, 0.1, 0.15, 0.25]}
  - {type: smoothing, iterations: [1, 2, 3, 5, 10, 20, 50, 100], lambda: 0.1}
  - {type: decimation, strength: [2, 3, 5, 10, 15, 20, 30, 50]}
  - {type: subdivision, iterations: [1], scheme: loop}
  - {type: rst}
  - {type: cropping, strength: [1, 5, 10, 20]}
  - {type: quantization, bits: [12, 10, 9, 8]}
  - {type: reorder}
parameters:
  watermark.key: fig8.15
  watermark.ber_threshold: 0.1
  watermark.patches: disks
  watermark.target_agreement: 0.9
  watermark.transfer_iterations: 3
