# A cross: two runs of equal radius through each other at a right angle, hollow, open at its four
# ports (genus 3).
name: cross
parts:
  - name: x-run
    path:
      - {center: [-50, 0, 0], tangent: [1, 0, 0], radius: 10}
      - {center: [50, 0, 0], tangent: [1, 0, 0], radius: 10}
  - name: y-run
    path:
      - {center: [0, -50, 0], tangent: [0, 1, 0], radius: 8}
      - {center: [0, 50, 0], tangent: [0, 1, 0], radius: 8}
wall: 2
segments: 64
samples: 8
