# A printable pipe adapter from Ø32 mm to Ø25 mm pipe (diameters, as pipe sizes are quoted),
# with a 2 mm wall at the large end and 3 mm at the small end, and 15 mm sleeves. Genus 1.
name: adapter-32-25
start: {center: [0, 0, 0], direction: [0, 0, 1], diameter: 32, wall: 2, extend: 15}
end: {center: [0, 0, 40], direction: [0, 0, -1], diameter: 25, wall: 3, extend: 15}
segments: 96
samples: 24
