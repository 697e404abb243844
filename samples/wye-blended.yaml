# The 45° wye, solid, blended: a rolling ball of radius 3 rounds the crease where the branch
# leaves the main run (docs/blends.md); on the acute side the fillet's arc turns through 135°.
name: wye-blended
parts:
  - name: main
    path:
      - {center: [-60, 0, 0], tangent: [1, 0, 0], radius: 10}
      - {center: [100, 0, 0], tangent: [1, 0, 0], radius: 10}
  - name: branch
    start: {center: [0, 0, 0], direction: [1, 1, 0], radius: 8}
    steps:
      - straight: 40
      - bend: {angle: 45, radius: 40, toward: [1, -1, 0]}
      - straight: 30
blend: 3
segments: 64
samples: 16
