# An aquarium airline tee for 4/6 mm tubing: three barbed spigots for a hose of 4 mm inside
# diameter, a 1.2 mm wall (a 1.6 mm bore), a 0.3 mm lead-in, two barbs on each. The main run is one joint with a
# fitted spigot at each end, the branch a joint from the main's axis to its own spigot. Genus 2.
name: aquarium-6mm-tee
parts:
  - name: main
    start: {center: [-12, 0, 0], direction: [1, 0, 0], fit: {spigot: 4, depth: 10, chamfer: 0.3, barbs: {count: 2, height: 0.5, length: 3}}}
    end: {center: [12, 0, 0], direction: [-1, 0, 0], fit: {spigot: 4, depth: 10, chamfer: 0.3, barbs: {count: 2, height: 0.5, length: 3}}}
  - name: branch
    start: {center: [0, 0, 0], direction: [0, 1, 0], radius: 2}
    end: {center: [0, 12, 0], direction: [0, -1, 0], fit: {spigot: 4, depth: 10, chamfer: 0.3, barbs: {count: 2, height: 0.5, length: 3}}}
wall: 1.2
segments: 48
samples: 8
