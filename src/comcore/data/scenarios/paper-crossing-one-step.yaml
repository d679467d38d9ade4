# The paper's "collide one step away" crossing (its Fig. 6b, reconstructed from the
# text: "the blue vessel takes a detour while the red vessel continues"): blue
# heading east and red heading north would meet at (3, 3) at t = 1. Blue has red
# on her starboard side and gives way; red stands on.
name: paper-crossing-one-step
grid: {width: 7, height: 7, cell_size: 10}
vessels:
  - {id: red, start: [3, 2], goal: [3, 6], heading: N}
  - {id: blue, start: [2, 3], goal: [6, 3], heading: E}
