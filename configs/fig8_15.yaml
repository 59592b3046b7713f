# Fig 8.15: the blind watermark (robust umbilics as seeds, one geodesic disk per seed marked in rotation-invariant
# Zernike features: the default patches since session 20) against each attack, on the chapter's three models.
# configs/fig8_15_triangles.yaml is the same table with the chapter's curved triangles. Needs the shared
# collection as a data root (./umbi sets it when ../shared exists).
#   ./umbi run configs/fig8_15.yaml  →  results/fig8_15/fig8_15.csv (largest strength with the payload
#   recovered exactly), fig8_15_ber10.csv (BER <= 0.1) and cells.csv (BER curves, distortion per embedding)
name: fig8_15
seed: 815
output: results/fig8_15
pipeline: watermark
datasets:
  - {name: Bunny, path: bunny00.off}                 # Stanford bunny, closed (Debian libcgal-demo)
  - {name: Horse, path: horse.off}                   # shared collection (stored inside-out; the loader flips it)
  - {name: Head, path: max-planck-remesh10k.obj}     # Max Planck head, shared collection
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
