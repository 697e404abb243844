# A 90° pipe elbow: a tube along +z turns into a tube along +x.
# Each `direction` points out of its own tube toward the joint.
name: elbow
units: mm
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end:   {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}
segments: 64
samples: 32
bias: {kind: linear}
