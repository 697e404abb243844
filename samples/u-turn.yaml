# A U-turn: the tube going up +z comes back down beside itself. The end tube lies below its
# ring, so its `direction` (out of the tube, toward the joint) is +z, the same as the start's.
name: u-turn
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 8}
end:   {center: [40, 0, 0], direction: [0, 0, 1], radius: 8}
segments: 64
samples: 48
