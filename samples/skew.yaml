# A skewed, non-planar joint: up +z, then off along +y, displaced along x as well. The
# rotation-minimizing frame keeps the slices untwisted.
name: skew
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 6}
end:   {center: [35, 30, 40], direction: [0, -1, 0], radius: 6}
segments: 64
samples: 48
