# A low-poly game pipe: a 16-sided tube turning through 90° into a 24-sided one. The slices
# follow a staircase that pairs the two rings by arc length, so the rings keep their own
# vertices (16 and 24) and the joint has between 24 and 40 slices.
name: lowpoly-16-24
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10, segments: 16}
end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10, segments: 24}
samples: 12
bias: arc
