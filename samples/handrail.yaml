# A handrail: a closed loop of two straight lengths of 300 and two half turns of bend radius 60,
# the turns drawn with the arc bias (each split on its exact circle), a solid ring (genus 1).
name: handrail
path:
  - {center: [0, 0, 0], tangent: [1, 0, 0], radius: 15}
  - {center: [300, 0, 0], tangent: [1, 0, 0], radius: 15, bias: arc}
  - {center: [300, 120, 0], tangent: [-1, 0, 0], radius: 15}
  - {center: [0, 120, 0], tangent: [-1, 0, 0], radius: 15, bias: arc}
closed: true
segments: 64
samples: 32
