# Nightly regression, part 2 of the suite configs/nightly*.yaml (see nightly.yaml): pipeline `watermark`,
# embed (umbilics, partition, remesh, spectral basis, height triplets, transfer, rounds) → every attack type
# → blind detection (the attacked mesh's umbilics, partition, remesh, read, vote), on two small closed meshes
# of the shared collection, with both kinds of patches. BER moves in steps of 1/16 (one bit of the payload): regress with
# --absolute-column ber=0.02 lets no bit flip (and one of the Cho peer's 64).
name: nightly_watermark
seed: 2027
output: results/nightly/watermark
pipeline: watermark
datasets:
  - {name: bunny, path: bunny-libigl.off}             # 3485 vertices
  - {name: head, path: max-planck-decimated.obj}      # 5272 vertices
attacks:
  - {type: none}
  - {type: noise, strength: [0.05, 0.1, 0.25]}
  - {type: smoothing, iterations: [10, 30, 100], lambda: 0.1}
  - {type: decimation, strength: [5, 10, 30]}
  - {type: subdivision, iterations: [1], scheme: loop}
  - {type: rst}
  - {type: cropping, strength: [1, 5, 20]}
  - {type: quantization, bits: [12, 10, 8]}
  - {type: reorder}
parameters:
  watermark.key: nightly
  watermark.patches: [disks, triangles]   # the default and the chapter's curved triangles, both kept from regressing
