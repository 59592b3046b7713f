# Noise beyond the mild protocol's 0.02 % (configs/sweep_keys.yaml), where the chapter's columns are (0.05 % on
# Horse and Head, 0.15 % on Bunny): six keys × Bunny, Horse and Head × noise 0.03 and 0.05 % of the diagonal
# (36 attacked cells, ~7 min on 2 cores). Compare recovered cells and mean BER between variants (--set).
name: sweep_noise
seed: 815
output: results/sweep_noise
pipeline: watermark
datasets:
  - {name: Bunny, path: bunny00.off}
  - {name: Horse, path: horse.off}
  - {name: Head, path: max-planck-remesh10k.obj}
attacks:
  - {type: none}
  - {type: noise, strength: [0.03, 0.05]}
parameters:
  watermark.key: [k1, k2, k3, k4, k5, k6]
  watermark.ber_threshold: 0.1
