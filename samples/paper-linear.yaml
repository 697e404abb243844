# After the source paper's figure: a 16-slice 90° joint with the linear bias
# (every slice's tangent as long as the slice itself), radius-10 tubes.
name: paper-linear
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end:   {center: [25, 0, 25], direction: [-1, 0, 0], radius: 10}
segments: 16
samples: 24
bias: {kind: linear}
