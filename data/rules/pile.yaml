# The pile scene's rule (data/scenarios.yaml pile, on the iiwa14): one bin per colour, any shape.
# Places are the bins' inner extents of data/cell.yaml (containers: bin_a, bin_b, bin_c), cell frame [m].
version: 1
rules:
  - color: red
    place: {center: [0.125, 0.3725], size: [0.19, 0.125]}
    learned: {how: manual, source: data/cell.yaml containers bin_a}
  - color: green
    place: {center: [0.14, -0.3725], size: [0.19, 0.125]}
    learned: {how: manual, source: data/cell.yaml containers bin_b}
  - color: blue
    place: {center: [-0.05, -0.3725], size: [0.19, 0.125]}
    learned: {how: manual, source: data/cell.yaml containers bin_c}
