# A tee blended: a radius-8 branch on a radius-10 main run, solid, its crease rounded by a
# rolling ball of radius 3 (docs/blends.md). An equal tee blends too: its fillet comes in two
# pieces, ending beside the main tube where the tubes touch.
name: tee-blended
parts:
  - name: main
    path:
      - {center: [-60, 0, 0], tangent: [1, 0, 0], radius: 10}
      - {center: [60, 0, 0], tangent: [1, 0, 0], radius: 10}
  - name: branch
    start: {center: [0, 0, 0], direction: [0, 1, 0], radius: 8}
    steps: [{straight: 50}]
blend: 3
segments: 64
samples: 8
