# A hollow 90° pipe elbow (wall 2) with a constant bend radius and 10-long sleeves: the shape
# of a printable pipe fitting. Genus 1.
name: hollow-elbow
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10, extend: 10}
end:   {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10, extend: 10}
segments: 96
samples: 48
bias: {kind: arc}
wall: 2
