# A fittings file: a small catalogue of pipe fittings for radius-8 tube, built in one go with
#   tubejoin batch samples/batch.yaml -o fittings
# `defaults:` is deep-merged under every joint: mappings (start, end, bias) merge key by key,
# anything else a joint gives replaces the default. Each joint needs its own name.
defaults:
  units: mm
  segments: 48
  samples: 24
  bias: {kind: arc}
  start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 8}
  end: {radius: 8}
joints:
  # Elbows on a bend radius of 30: the end ring sits at (30 - 30 cos θ, 0, 30 sin θ).
  - name: elbow-30
    end: {center: [4.019, 0, 15], direction: [-0.5, 0, -0.866]}
  - name: elbow-45
    end: {center: [8.787, 0, 21.213], direction: [-1, 0, -1]}
  - name: elbow-60
    end: {center: [15, 0, 25.981], direction: [-0.866, 0, -0.5]}
  - name: elbow-90
    end: {center: [30, 0, 30], direction: [-1, 0, 0]}
  # A straight reducer from radius 8 to 5; `bias` replaces the default rule.
  - name: reducer-8-5
    end: {center: [0, 0, 30], direction: [0, 0, -1], radius: 5}
    bias: {kind: linear}
  # A hollow 90° elbow with a 1.5 wall and 5-long sleeves for a printable fitting (genus 1).
  - name: hollow-elbow-90
    start: {extend: 5}
    end: {center: [30, 0, 30], direction: [-1, 0, 0], extend: 5}
    wall: 1.5
