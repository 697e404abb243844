# A handrail meeting a post: the closed loop of samples/handrail.yaml (straights of 300, half
# turns of bend radius 60, radius 15) on a radius-12 post rising from below into its straight,
# the crease rounded by a rolling ball of radius 4 (docs/blends.md); solid, genus 1.
name: handrail-post
parts:
  - name: rail
    path:
      - {center: [0, 0, 0], tangent: [1, 0, 0], radius: 15}
      - {center: [300, 0, 0], tangent: [1, 0, 0], radius: 15, bias: arc}
      - {center: [300, 120, 0], tangent: [-1, 0, 0], radius: 15}
      - {center: [0, 120, 0], tangent: [-1, 0, 0], radius: 15, bias: arc}
    closed: true
  - name: post
    start: {center: [150, 0, -200], direction: [0, 0, 1], radius: 12}
    steps: [{straight: 200}]
blend: 4
segments: 64
samples: 32
