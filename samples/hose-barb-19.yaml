# A pipe socket to a barbed hose spigot: a 32 mm pipe goes into a 25 mm deep socket (0.3 mm
# clearance, a 2 mm stop, a 1 mm lead-in, a 0.5° press-fit taper); a 19 mm hose is pushed over
# three barbs, 1.2 mm high and 6 mm long, that keep it from pulling off. Genus 1.
name: hose-barb-19
start:
  center: [0, 0, 0]
  direction: [0, 0, 1]
  fit: {socket: 32, clearance: 0.3, depth: 25, stop: 2, chamfer: 1, taper: 0.5}
end:
  center: [0, 0, 40]
  direction: [0, 0, -1]
  fit: {spigot: 19, depth: 30, barbs: {count: 3, height: 1.2, length: 6}}
wall: 2
segments: 96
samples: 16
