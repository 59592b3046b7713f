# Fig 8.14: robustness of the selected umbilics, on the chapter's three models. Needs the shared collection
# as a data root (./umbi sets it when ../shared exists; otherwise --data-root DIR or UMBI_DATA).
#   ./umbi run configs/fig8_14.yaml   →  results/fig8_14/fig8_14.csv (the table) and cells.csv (the curves)
name: fig8_14
seed: 814
output: results/fig8_14
pipeline: features
datasets:
  - {name: Bunny, path: bunny00.off}                 # Stanford bunny, closed (Debian libcgal-demo)
  - {name: Horse, path: horse.off}                   # shared collection (stored inside-out; the loader flips it)
  - {name: Head, path: max-planck-remesh10k.obj}     # Max Planck head, shared collection
attacks:
  - {type: none}
  - {type: noise, strength: [0.05, 0.1, 0.15, 0.25, 0.35, 0.5]}
  - {type: smoothing, iterations: [10, 20, 50, 100, 130, 200], lambda: 0.1}
  - {type: decimation, strength: [5, 10, 15, 20, 30, 50]}
  - {type: rst}
  - {type: subdivision, iterations: [1], scheme: loop}
  - {type: cropping, strength: [1, 5, 10, 20]}
  - {type: quantization, bits: [12, 10, 9, 8]}
  - {type: reorder}
parameters:
  features.threshold: 0.75
  metrics.samples: 100000
