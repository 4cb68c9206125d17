# Awkward moves for the timing layer (tests/test_motion_timing.py). Joint order: waist, shoulder, elbow,
# forearm_roll, wrist_angle, wrist_rotate [rad]. Limits: vmax/amax scalars or per-joint lists (default 1.5/3.0).
# Every case is timed with time_path (blended) and rest_to_rest and must stay within the limits at every
# 240 Hz sample, start and end at rest on the exact end waypoints, and take at least the lower bound.
version: 1
cases:
  - name: short hop
    waypoints: [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.01, 0.0, 0.0, 0.0, 1.0, 0.0]]
  - name: micro hop (0.1 mrad)
    waypoints: [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0001, 0.0, 0.0, 1.0, 0.0]]
  - name: exact duplicate waypoints
    waypoints: [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.5, 0.2, 0.1, 0.0, 0.8, 0.3],
                [0.5, 0.2, 0.1, 0.0, 0.8, 0.3]]
  - name: near-duplicate (1e-7 rad) before the goal
    waypoints: [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.4, 0.1, 0.2, 0.0, 0.9, 0.0], [0.4, 0.1, 0.2, 0.0, 0.9, 1.0e-7]]
  - name: waypoints a millimetre apart (approach and lift of a pick)
    waypoints: [[0.53, -0.047, 0.927, 0.0, 0.691, -0.114], [0.53, -0.051, 0.925, 0.0, 0.697, -0.114],
                [0.53, -0.055, 0.924, 0.0, 0.702, -0.114], [-1.1, -0.06, 0.92, 0.0, 0.70, -0.114]]
  - name: all waypoints identical (a hold)
    waypoints: [[0.1, 0.2, 0.3, 0.0, 1.0, 0.0], [0.1, 0.2, 0.3, 0.0, 1.0, 0.0]]
    hold: true
  - name: joints at their limits
    waypoints: [[-3.141593, -1.884956, -2.146755, -3.141593, -1.745329, -3.141593],
                [3.141593, 1.989675, 1.605703, 3.141593, 2.146755, 3.141593]]
  - name: wrist flip (forearm roll by pi, wrist angle negated)
    waypoints: [[0.53, -0.047, 0.927, 0.0, 0.691, -0.114], [0.53, -0.047, 0.927, 3.141593, -0.691, 3.027593]]
  - name: reversal (out and back)
    waypoints: [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.8, 0.0, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0]]
  - name: zig-zag with short segments
    waypoints: [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.05, 0.02, 0.0, 0.0, 1.0, 0.0], [0.06, 0.02, 0.03, 0.0, 1.0, 0.0],
                [0.5, 0.02, 0.03, 0.0, 0.6, 0.0], [0.5, 0.4, 0.03, 0.0, 0.6, 0.2], [0.51, 0.4, 0.03, 0.0, 0.6, 0.2]]
  - name: sharp corners (blends 0, stops at every corner)
    waypoints: [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.3, 0.0, 0.0, 0.0, 1.0, 0.0], [0.3, 0.3, 0.0, 0.0, 1.0, 0.0]]
    blends: [0.0]
  - name: full blends (f = 1, neighbours meet)
    waypoints: [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.3, 0.1, 0.0, 0.0, 1.0, 0.0], [0.3, 0.3, 0.2, 0.0, 1.0, 0.0],
                [0.0, 0.3, 0.2, 0.0, 0.5, 0.0]]
    blends: [1.0, 1.0]
  - name: slow wrist, fast waist (per-joint limits)
    waypoints: [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [1.0, 0.2, 0.1, 0.0, 0.5, 1.0], [1.2, 0.3, 0.1, 0.0, 0.4, 1.5]]
    vmax: [3.0, 1.5, 1.5, 1.5, 0.3, 0.3]
    amax: [6.0, 3.0, 3.0, 3.0, 0.5, 0.5]
  - name: MoveIt-default scaling (x0.1)
    waypoints: [[0.0, -0.5, 0.07, 0.0, 2.0, 0.0], [0.53, -0.047, 0.927, 0.0, 0.691, -0.114]]
    vmax: 0.15
    amax: 0.3
  - name: long move, cruise at vmax
    waypoints: [[-2.5, 0.0, 0.0, 0.0, 1.0, 0.0], [2.5, 0.0, 0.0, 0.0, 1.0, 0.0]]
