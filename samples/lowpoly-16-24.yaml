# A low-poly game pipe: a 16-sided tube turning through 90° into a 24-sided one. Paired by arc
# length, each ring stays its own polygon (16 and 24 sides) and also takes the other's
# fractions on its sides, so the joint has 32 one-to-one slices.
name: lowpoly-16-24
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10, segments: 16}
end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10, segments: 24}
samples: 12
bias: arc
