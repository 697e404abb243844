# A 45° wye: the branch leaves the main run at 45°, then bends back parallel to it (a bend of
# radius 40), hollow with a 1.5 wall, open at its three ports (genus 2).
name: wye-45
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
wall: 1.5
segments: 64
samples: 16
