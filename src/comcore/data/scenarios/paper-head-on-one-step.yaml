# The paper's "collide one step away" head-on (its Fig. 6a, reconstructed from the
# text): the two start two cells apart on reciprocal courses and would meet at
# (3, 3) at t = 1, so they must act at once. Both alter to starboard.
name: paper-head-on-one-step
grid: {width: 7, height: 7, cell_size: 10}
vessels:
  - {id: red, start: [2, 3], goal: [6, 3], heading: E}
  - {id: blue, start: [4, 3], goal: [0, 3], heading: W}
