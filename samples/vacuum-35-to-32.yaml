# A vacuum-hose adapter: a 35 mm hose cuff goes into the socket at the bottom, the spigot at the
# top goes into a 32 mm tool port. A 0.3 mm clearance, a stop the cuff seats against and a 1 mm
# lead-in at the socket; a 0.5° taper at the spigot for a press fit. Genus 1.
name: vacuum-35-to-32
start:
  center: [0, 0, 0]
  direction: [0, 0, 1]
  fit: {socket: 35, clearance: 0.3, depth: 30, stop: 1.5, chamfer: 1}
end:
  center: [0, 0, 30]
  direction: [0, 0, -1]
  fit: {spigot: 32, depth: 30, chamfer: 1, taper: 0.5}
wall: 2
segments: 96
samples: 16
