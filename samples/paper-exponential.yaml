# After the source paper's figure: the same 16-slice 90° joint with the exponential bias.
# With radius-10 tubes the defaults (power 2, mix 0, L = 3 x 10) give the reference code's
# d²/30: outer slices get relatively longer tangents, a squarer elbow.
name: paper-exponential
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end:   {center: [25, 0, 25], direction: [-1, 0, 0], radius: 10}
segments: 16
samples: 24
bias: {kind: exponential}
