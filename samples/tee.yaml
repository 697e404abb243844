# An equal tee, hollow: the main run and a branch of the same radius leaving it at a right angle,
# joined into one solid and bored through, open at its three ports (genus 2).
name: tee
parts:
  - name: main
    path:
      - {center: [-60, 0, 0], tangent: [1, 0, 0], radius: 10}
      - {center: [60, 0, 0], tangent: [1, 0, 0], radius: 10}
  - name: branch
    start: {center: [0, 0, 0], direction: [0, 1, 0], radius: 10}
    steps: [{straight: 50}]
wall: 2
segments: 64
samples: 8
