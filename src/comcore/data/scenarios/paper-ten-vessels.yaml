# A 10-vessel scene on the paper's 7x7 lake grid (its Fig. 8 is missing; this is a
# reconstruction): ten vessels enter from the four shores and cross to the opposite
# one. Generated with seed 3144 and chosen because the paper's literal method solves
# it with a mix of head-on and crossing encounters.
name: paper-ten-vessels
grid: {width: 7, height: 7, cell_size: 10}
vessels:
  - {id: red, start: [5, 6], goal: [5, 0], heading: S}
  - {id: blue, start: [0, 4], goal: [6, 2], heading: E}
  - {id: green, start: [6, 4], goal: [0, 5], heading: W}
  - {id: orange, start: [4, 0], goal: [2, 6], heading: N}
  - {id: purple, start: [6, 2], goal: [0, 2], heading: W}
  - {id: brown, start: [6, 3], goal: [0, 3], heading: W}
  - {id: pink, start: [6, 5], goal: [0, 5], heading: W}
  - {id: olive, start: [0, 2], goal: [6, 2], heading: E}
  - {id: cyan, start: [2, 6], goal: [2, 0], heading: S}
  - {id: grey, start: [3, 6], goal: [5, 0], heading: S}
