# A reducing tee: a radius-6 branch on a radius-10 main run, hollow with a 1.5 wall (genus 2).
name: reducing-tee
parts:
  - name: main
    path:
      - {center: [-50, 0, 0], tangent: [1, 0, 0], radius: 10}
      - {center: [50, 0, 0], tangent: [1, 0, 0], radius: 10}
  - name: branch
    start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 6}
    steps: [{straight: 40}]
wall: 1.5
segments: 64
samples: 8
