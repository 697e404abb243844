# A pipe elbow with a constant bend radius: the `arc` bias makes every slice a near-circular
# arc, so this equal-radius 90° bend is a torus section (bend radius 40, tube radius 10).
name: arc-elbow
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end:   {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}
segments: 96
samples: 48
bias: {kind: arc}
