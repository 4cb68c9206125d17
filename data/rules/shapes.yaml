# The shapes scene's rule (data/scenarios.yaml shapes, on the iiwa14): red cubes to bin A, red balls to bin B.
# Places are the bins' inner extents of data/cell.yaml (containers: bin_a, bin_b), cell frame [m].
version: 1
rules:
  - color: red
    shape: cube
    place: {center: [0.125, 0.3725], size: [0.19, 0.125]}
    learned: {how: manual, source: data/cell.yaml containers bin_a}
  - color: red
    shape: ball
    place: {center: [0.14, -0.3725], size: [0.19, 0.125]}
    learned: {how: manual, source: data/cell.yaml containers bin_b}
