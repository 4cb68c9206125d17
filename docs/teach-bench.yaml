# wsort teach bench: teach then sort --rules, per robot and seed (physics-scored)
version: 1
command: python -m wsort.teach.bench --robots wx250s,iiwa14 --seeds 0-19 --jobs 2 --out /tmp/teachtmp/teach-bench.yaml
summary:
  wx250s:
    runs: 20
    taught_within_1cm: 20
    drop_error_mm: {mean: 0.58, max: 1.2, drops: 60}
    sorted_all_in_taught_container: 20
    yellow_skipped_and_reported: 20
    runs_with_collisions: 0
  iiwa14:
    runs: 20
    taught_within_1cm: 20
    drop_error_mm: {mean: 0.554, max: 0.934, drops: 60}
    sorted_all_in_taught_container: 20
    yellow_skipped_and_reported: 20
    runs_with_collisions: 0
trials:
- robot: wx250s
  seed: 0
  teach_success: true
  frames: 215
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.426, in_container: true}
  - {color: red, shape: cube, error_mm: 0.831, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.183, in_container: true}
  max_drop_error_mm: 0.831
  sort_success: true
  cubes:
  - color: green
    final: [0.3018, 0.2472]
    box: green cube
    sorted: true
  - color: red
    final: [-0.0392, 0.2582]
    box: red cube
    sorted: true
  - color: blue
    final: [0.3901, 0.0132]
    box: blue cube
    sorted: true
  - color: yellow
    final: [0.1722, 0.068]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.172, 0.068)']
  unknown_untouched: true
  collisions: []
  wall_s: 127.9
- robot: wx250s
  seed: 1
  teach_success: true
  frames: 201
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.826, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.234, in_container: true}
  - {color: red, shape: cube, error_mm: 0.754, in_container: true}
  max_drop_error_mm: 0.826
  sort_success: true
  cubes:
  - color: red
    final: [-0.0168, -0.2347]
    box: red cube
    sorted: true
  - color: blue
    final: [0.3775, -0.1975]
    box: blue cube
    sorted: true
  - color: green
    final: [-0.0217, 0.2103]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.2378, 0.0676]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.238, 0.068)']
  unknown_untouched: true
  collisions: []
  wall_s: 111.1
- robot: wx250s
  seed: 2
  teach_success: true
  frames: 193
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.606, in_container: true}
  - {color: red, shape: cube, error_mm: 0.325, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.764, in_container: true}
  max_drop_error_mm: 0.764
  sort_success: true
  cubes:
  - color: blue
    final: [0.1905, -0.2017]
    box: blue cube
    sorted: true
  - color: green
    final: [0.1281, 0.2458]
    box: green cube
    sorted: true
  - color: red
    final: [0.3483, -0.2024]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.1819, -0.0365]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.182, -0.037)']
  unknown_untouched: true
  collisions: []
  wall_s: 93.2
- robot: wx250s
  seed: 3
  teach_success: true
  frames: 198
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.299, in_container: true}
  - {color: red, shape: cube, error_mm: 0.784, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.942, in_container: true}
  max_drop_error_mm: 0.942
  sort_success: true
  cubes:
  - color: green
    final: [0.2182, -0.2323]
    box: green cube
    sorted: true
  - color: blue
    final: [0.102, -0.2413]
    box: blue cube
    sorted: true
  - color: red
    final: [0.0449, 0.2326]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.2123, 0.015]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.212, 0.015)']
  unknown_untouched: true
  collisions: []
  wall_s: 94.6
- robot: wx250s
  seed: 4
  teach_success: true
  frames: 198
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.896, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.399, in_container: true}
  - {color: green, shape: cube, error_mm: 0.415, in_container: true}
  max_drop_error_mm: 0.896
  sort_success: true
  cubes:
  - color: red
    final: [-0.0297, -0.239]
    box: red cube
    sorted: true
  - color: blue
    final: [0.2461, -0.2096]
    box: blue cube
    sorted: true
  - color: green
    final: [0.1423, 0.2043]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.2607, 0.102]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.261, 0.102)']
  unknown_untouched: true
  collisions: []
  wall_s: 94.6
- robot: wx250s
  seed: 5
  teach_success: true
  frames: 196
  fps: 10.0
  drops:
  - {color: blue, shape: cube, error_mm: 0.74, in_container: true}
  - {color: green, shape: cube, error_mm: 0.244, in_container: true}
  - {color: red, shape: cube, error_mm: 0.868, in_container: true}
  max_drop_error_mm: 0.868
  sort_success: true
  cubes:
  - color: green
    final: [0.3518, -0.2098]
    box: green cube
    sorted: true
  - color: red
    final: [0.0678, -0.2062]
    box: red cube
    sorted: true
  - color: blue
    final: [0.2933, 0.2064]
    box: blue cube
    sorted: true
  - color: yellow
    final: [0.1811, 0.0619]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.181, 0.062)']
  unknown_untouched: true
  collisions: []
  wall_s: 85.5
- robot: wx250s
  seed: 6
  teach_success: true
  frames: 205
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.717, in_container: true}
  - {color: green, shape: cube, error_mm: 0.304, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.226, in_container: true}
  max_drop_error_mm: 0.717
  sort_success: true
  cubes:
  - color: blue
    final: [0.3634, -0.0308]
    box: blue cube
    sorted: true
  - color: green
    final: [0.2055, 0.2037]
    box: green cube
    sorted: true
  - color: red
    final: [0.0801, -0.2]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.1785, -0.1138]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.178, -0.114)']
  unknown_untouched: true
  collisions: []
  wall_s: 88.9
- robot: wx250s
  seed: 7
  teach_success: true
  frames: 212
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.504, in_container: true}
  - {color: red, shape: cube, error_mm: 0.198, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.308, in_container: true}
  max_drop_error_mm: 0.504
  sort_success: true
  cubes:
  - color: blue
    final: [0.3842, 0.242]
    box: blue cube
    sorted: true
  - color: red
    final: [0.3905, 0.0602]
    box: red cube
    sorted: true
  - color: green
    final: [0.0078, -0.2329]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.1753, 0.098]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.175, 0.098)']
  unknown_untouched: true
  collisions: []
  wall_s: 86.4
- robot: wx250s
  seed: 8
  teach_success: true
  frames: 201
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.34, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.841, in_container: true}
  - {color: green, shape: cube, error_mm: 0.241, in_container: true}
  max_drop_error_mm: 0.841
  sort_success: true
  cubes:
  - color: blue
    final: [-0.0125, -0.2349]
    box: blue cube
    sorted: true
  - color: red
    final: [0.3114, 0.1986]
    box: red cube
    sorted: true
  - color: green
    final: [0.358, -0.0498]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.2158, 0.0796]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.216, 0.080)']
  unknown_untouched: true
  collisions: []
  wall_s: 54.8
- robot: wx250s
  seed: 9
  teach_success: true
  frames: 204
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.661, in_container: true}
  - {color: red, shape: cube, error_mm: 0.4, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.982, in_container: true}
  max_drop_error_mm: 0.982
  sort_success: true
  cubes:
  - color: blue
    final: [0.0071, 0.2037]
    box: blue cube
    sorted: true
  - color: green
    final: [-0.0909, -0.205]
    box: green cube
    sorted: true
  - color: red
    final: [0.3553, 0.1761]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.1687, -0.0403]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.169, -0.040)']
  unknown_untouched: true
  collisions: []
  wall_s: 57.2
- robot: wx250s
  seed: 10
  teach_success: true
  frames: 206
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.303, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.95, in_container: true}
  - {color: green, shape: cube, error_mm: 0.74, in_container: true}
  max_drop_error_mm: 0.95
  sort_success: true
  cubes:
  - color: blue
    final: [-0.0596, 0.1948]
    box: blue cube
    sorted: true
  - color: green
    final: [0.1441, 0.2342]
    box: green cube
    sorted: true
  - color: red
    final: [0.3963, -0.2045]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.235, 0.0289]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.235, 0.029)']
  unknown_untouched: true
  collisions: []
  wall_s: 58.3
- robot: wx250s
  seed: 11
  teach_success: true
  frames: 196
  fps: 10.0
  drops:
  - {color: blue, shape: cube, error_mm: 0.806, in_container: true}
  - {color: red, shape: cube, error_mm: 0.278, in_container: true}
  - {color: green, shape: cube, error_mm: 0.183, in_container: true}
  max_drop_error_mm: 0.806
  sort_success: true
  cubes:
  - color: blue
    final: [0.0064, -0.2481]
    box: blue cube
    sorted: true
  - color: red
    final: [0.3821, 0.064]
    box: red cube
    sorted: true
  - color: green
    final: [0.2607, -0.2431]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.1955, 0.0121]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.196, 0.012)']
  unknown_untouched: true
  collisions: []
  wall_s: 53.0
- robot: wx250s
  seed: 12
  teach_success: true
  frames: 206
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.746, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.661, in_container: true}
  - {color: red, shape: cube, error_mm: 0.785, in_container: true}
  max_drop_error_mm: 0.785
  sort_success: true
  cubes:
  - color: green
    final: [0.0804, -0.202]
    box: green cube
    sorted: true
  - color: red
    final: [-0.0068, 0.1999]
    box: red cube
    sorted: true
  - color: blue
    final: [0.1638, 0.2084]
    box: blue cube
    sorted: true
  - color: yellow
    final: [0.1814, 0.0016]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.181, 0.002)']
  unknown_untouched: true
  collisions: []
  wall_s: 58.1
- robot: wx250s
  seed: 13
  teach_success: true
  frames: 209
  fps: 10.0
  drops:
  - {color: blue, shape: cube, error_mm: 0.863, in_container: true}
  - {color: red, shape: cube, error_mm: 0.78, in_container: true}
  - {color: green, shape: cube, error_mm: 0.316, in_container: true}
  max_drop_error_mm: 0.863
  sort_success: true
  cubes:
  - color: red
    final: [-0.0585, 0.2108]
    box: red cube
    sorted: true
  - color: blue
    final: [0.0059, -0.1709]
    box: blue cube
    sorted: true
  - color: green
    final: [0.2975, -0.1988]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.2554, -0.0341]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.255, -0.034)']
  unknown_untouched: true
  collisions: []
  wall_s: 63.8
- robot: wx250s
  seed: 14
  teach_success: true
  frames: 205
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.416, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.58, in_container: true}
  - {color: green, shape: cube, error_mm: 0.655, in_container: true}
  max_drop_error_mm: 0.655
  sort_success: true
  cubes:
  - color: green
    final: [0.0713, 0.2237]
    box: green cube
    sorted: true
  - color: blue
    final: [0.3509, 0.2088]
    box: blue cube
    sorted: true
  - color: red
    final: [0.2267, 0.209]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.2256, -0.0905]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.226, -0.090)']
  unknown_untouched: true
  collisions: []
  wall_s: 79.8
- robot: wx250s
  seed: 15
  teach_success: true
  frames: 211
  fps: 10.0
  drops:
  - {color: blue, shape: cube, error_mm: 1.126, in_container: true}
  - {color: red, shape: cube, error_mm: 0.725, in_container: true}
  - {color: green, shape: cube, error_mm: 0.451, in_container: true}
  max_drop_error_mm: 1.126
  sort_success: true
  cubes:
  - color: green
    final: [0.3828, 0.0546]
    box: green cube
    sorted: true
  - color: blue
    final: [-0.0227, -0.2498]
    box: blue cube
    sorted: true
  - color: red
    final: [-0.0487, 0.2012]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.2183, -0.0712]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.218, -0.071)']
  unknown_untouched: true
  collisions: []
  wall_s: 78.7
- robot: wx250s
  seed: 16
  teach_success: true
  frames: 201
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.302, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.854, in_container: true}
  - {color: red, shape: cube, error_mm: 0.754, in_container: true}
  max_drop_error_mm: 0.854
  sort_success: true
  cubes:
  - color: red
    final: [0.0864, 0.2106]
    box: red cube
    sorted: true
  - color: blue
    final: [-0.0271, -0.2708]
    box: blue cube
    sorted: true
  - color: green
    final: [0.3824, 0.0886]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.2738, -0.0626]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.274, -0.063)']
  unknown_untouched: true
  collisions: []
  wall_s: 106.0
- robot: wx250s
  seed: 17
  teach_success: true
  frames: 207
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.223, in_container: true}
  - {color: red, shape: cube, error_mm: 0.418, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.653, in_container: true}
  max_drop_error_mm: 0.653
  sort_success: true
  cubes:
  - color: green
    final: [0.3878, 0.2345]
    box: green cube
    sorted: true
  - color: red
    final: [0.192, 0.2316]
    box: red cube
    sorted: true
  - color: blue
    final: [0.3915, 0.0605]
    box: blue cube
    sorted: true
  - color: yellow
    final: [0.2693, 0.0243]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.269, 0.024)']
  unknown_untouched: true
  collisions: []
  wall_s: 89.1
- robot: wx250s
  seed: 18
  teach_success: true
  frames: 196
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.557, in_container: true}
  - {color: red, shape: cube, error_mm: 0.653, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.641, in_container: true}
  max_drop_error_mm: 0.653
  sort_success: true
  cubes:
  - color: blue
    final: [0.2144, 0.2005]
    box: blue cube
    sorted: true
  - color: green
    final: [0.2279, -0.2372]
    box: green cube
    sorted: true
  - color: red
    final: [0.0622, -0.2464]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.1768, -0.062]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.177, -0.062)']
  unknown_untouched: true
  collisions: []
  wall_s: 95.9
- robot: wx250s
  seed: 19
  teach_success: true
  frames: 205
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.42, in_container: true}
  - {color: green, shape: cube, error_mm: 0.492, in_container: true}
  - {color: blue, shape: cube, error_mm: 1.2, in_container: true}
  max_drop_error_mm: 1.2
  sort_success: true
  cubes:
  - color: red
    final: [0.2698, -0.2368]
    box: red cube
    sorted: true
  - color: green
    final: [0.1633, 0.1995]
    box: green cube
    sorted: true
  - color: blue
    final: [-0.0604, -0.2413]
    box: blue cube
    sorted: true
  - color: yellow
    final: [0.1793, -0.0951]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.179, -0.095)']
  unknown_untouched: true
  collisions: []
  wall_s: 110.4
- robot: iiwa14
  seed: 0
  teach_success: true
  frames: 207
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.484, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.815, in_container: true}
  - {color: green, shape: cube, error_mm: 0.337, in_container: true}
  max_drop_error_mm: 0.815
  sort_success: true
  cubes:
  - color: green
    final: [0.3018, 0.2472]
    box: green cube
    sorted: true
  - color: blue
    final: [0.0756, 0.1945]
    box: blue cube
    sorted: true
  - color: red
    final: [0.0473, -0.1959]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.2429, 0.0477]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.243, 0.048)']
  unknown_untouched: true
  collisions: []
  wall_s: 86.3
- robot: iiwa14
  seed: 1
  teach_success: true
  frames: 191
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.229, in_container: true}
  - {color: green, shape: cube, error_mm: 0.628, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.811, in_container: true}
  max_drop_error_mm: 0.811
  sort_success: true
  cubes:
  - color: blue
    final: [0.0596, 0.141]
    box: blue cube
    sorted: true
  - color: green
    final: [0.0864, 0.0281]
    box: green cube
    sorted: true
  - color: red
    final: [0.3774, -0.1975]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.1643, -0.0963]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.164, -0.096)']
  unknown_untouched: true
  collisions: []
  wall_s: 93.2
- robot: iiwa14
  seed: 2
  teach_success: true
  frames: 208
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.682, in_container: true}
  - {color: green, shape: cube, error_mm: 0.609, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.596, in_container: true}
  max_drop_error_mm: 0.682
  sort_success: true
  cubes:
  - color: green
    final: [0.1282, 0.2458]
    box: green cube
    sorted: true
  - color: blue
    final: [0.3183, -0.2024]
    box: blue cube
    sorted: true
  - color: red
    final: [0.0548, -0.1461]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.1763, -0.0809]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.176, -0.081)']
  unknown_untouched: true
  collisions: []
  wall_s: 86.7
- robot: iiwa14
  seed: 3
  teach_success: true
  frames: 198
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.299, in_container: true}
  - {color: red, shape: cube, error_mm: 0.688, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.934, in_container: true}
  max_drop_error_mm: 0.934
  sort_success: true
  cubes:
  - color: green
    final: [0.2182, -0.2323]
    box: green cube
    sorted: true
  - color: blue
    final: [0.0421, -0.2412]
    box: blue cube
    sorted: true
  - color: red
    final: [0.0449, 0.2325]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.2123, 0.015]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.212, 0.015)']
  unknown_untouched: true
  collisions: []
  wall_s: 99.1
- robot: iiwa14
  seed: 4
  teach_success: true
  frames: 200
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.496, in_container: true}
  - {color: green, shape: cube, error_mm: 0.553, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.517, in_container: true}
  max_drop_error_mm: 0.553
  sort_success: true
  cubes:
  - color: green
    final: [0.1423, 0.2043]
    box: green cube
    sorted: true
  - color: red
    final: [0.2761, -0.2095]
    box: red cube
    sorted: true
  - color: blue
    final: [0.3334, 0.2238]
    box: blue cube
    sorted: true
  - color: yellow
    final: [0.2368, 0.0957]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.237, 0.096)']
  unknown_untouched: true
  collisions: []
  wall_s: 120.3
- robot: iiwa14
  seed: 5
  teach_success: true
  frames: 197
  fps: 10.0
  drops:
  - {color: blue, shape: cube, error_mm: 0.611, in_container: true}
  - {color: green, shape: cube, error_mm: 0.29, in_container: true}
  - {color: red, shape: cube, error_mm: 0.854, in_container: true}
  max_drop_error_mm: 0.854
  sort_success: true
  cubes:
  - color: blue
    final: [0.0579, -0.0886]
    box: blue cube
    sorted: true
  - color: green
    final: [0.3234, 0.2064]
    box: green cube
    sorted: true
  - color: red
    final: [0.0679, -0.2062]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.2649, 0.0266]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.265, 0.027)']
  unknown_untouched: true
  collisions: []
  wall_s: 122.2
- robot: iiwa14
  seed: 6
  teach_success: true
  frames: 205
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.597, in_container: true}
  - {color: green, shape: cube, error_mm: 0.304, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.226, in_container: true}
  max_drop_error_mm: 0.597
  sort_success: true
  cubes:
  - color: blue
    final: [0.3634, -0.0308]
    box: blue cube
    sorted: true
  - color: green
    final: [0.2355, 0.2037]
    box: green cube
    sorted: true
  - color: red
    final: [0.0801, -0.2001]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.1785, -0.1138]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.178, -0.114)']
  unknown_untouched: true
  collisions: []
  wall_s: 111.3
- robot: iiwa14
  seed: 7
  teach_success: true
  frames: 210
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.349, in_container: true}
  - {color: green, shape: cube, error_mm: 0.769, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.32, in_container: true}
  max_drop_error_mm: 0.769
  sort_success: true
  cubes:
  - color: green
    final: [0.0078, -0.2331]
    box: green cube
    sorted: true
  - color: blue
    final: [0.3905, 0.0603]
    box: blue cube
    sorted: true
  - color: red
    final: [0.373, 0.1952]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.2393, 0.0567]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.239, 0.057)']
  unknown_untouched: true
  collisions: []
  wall_s: 116.1
- robot: iiwa14
  seed: 8
  teach_success: true
  frames: 199
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.223, in_container: true}
  - {color: red, shape: cube, error_mm: 0.668, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.804, in_container: true}
  max_drop_error_mm: 0.804
  sort_success: true
  cubes:
  - color: red
    final: [0.0754, 0.158]
    box: red cube
    sorted: true
  - color: green
    final: [0.3579, -0.0499]
    box: green cube
    sorted: true
  - color: blue
    final: [0.0312, -0.1901]
    box: blue cube
    sorted: true
  - color: yellow
    final: [0.2561, -0.0202]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.256, -0.020)']
  unknown_untouched: true
  collisions: []
  wall_s: 121.7
- robot: iiwa14
  seed: 9
  teach_success: true
  frames: 197
  fps: 10.0
  drops:
  - {color: blue, shape: cube, error_mm: 0.305, in_container: true}
  - {color: red, shape: cube, error_mm: 0.618, in_container: true}
  - {color: green, shape: cube, error_mm: 0.639, in_container: true}
  max_drop_error_mm: 0.639
  sort_success: true
  cubes:
  - color: green
    final: [0.0572, -0.1266]
    box: green cube
    sorted: true
  - color: red
    final: [0.0759, 0.1431]
    box: red cube
    sorted: true
  - color: blue
    final: [0.2624, -0.1951]
    box: blue cube
    sorted: true
  - color: yellow
    final: [0.2615, 0.0992]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.262, 0.099)']
  unknown_untouched: true
  collisions: []
  wall_s: 115.2
- robot: iiwa14
  seed: 10
  teach_success: true
  frames: 198
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.386, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.617, in_container: true}
  - {color: green, shape: cube, error_mm: 0.74, in_container: true}
  max_drop_error_mm: 0.74
  sort_success: true
  cubes:
  - color: blue
    final: [0.0688, -0.1213]
    box: blue cube
    sorted: true
  - color: green
    final: [0.1441, 0.2342]
    box: green cube
    sorted: true
  - color: red
    final: [0.3399, -0.2534]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.235, 0.0289]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.235, 0.029)']
  unknown_untouched: true
  collisions: []
  wall_s: 89.4
- robot: iiwa14
  seed: 11
  teach_success: true
  frames: 194
  fps: 10.0
  drops:
  - {color: blue, shape: cube, error_mm: 0.675, in_container: true}
  - {color: red, shape: cube, error_mm: 0.278, in_container: true}
  - {color: green, shape: cube, error_mm: 0.183, in_container: true}
  max_drop_error_mm: 0.675
  sort_success: true
  cubes:
  - color: blue
    final: [0.0796, 0.0223]
    box: blue cube
    sorted: true
  - color: red
    final: [0.382, 0.064]
    box: red cube
    sorted: true
  - color: green
    final: [0.2608, -0.243]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.1955, 0.0121]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.196, 0.012)']
  unknown_untouched: true
  collisions: []
  wall_s: 108.1
- robot: iiwa14
  seed: 12
  teach_success: true
  frames: 203
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.618, in_container: true}
  - {color: red, shape: cube, error_mm: 0.758, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.849, in_container: true}
  max_drop_error_mm: 0.849
  sort_success: true
  cubes:
  - color: red
    final: [0.0805, -0.2021]
    box: red cube
    sorted: true
  - color: blue
    final: [0.1637, 0.2084]
    box: blue cube
    sorted: true
  - color: green
    final: [0.073, 0.1342]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.1844, -0.0662]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.184, -0.066)']
  unknown_untouched: true
  collisions: []
  wall_s: 121.3
- robot: iiwa14
  seed: 13
  teach_success: true
  frames: 206
  fps: 10.0
  drops:
  - {color: blue, shape: cube, error_mm: 0.863, in_container: true}
  - {color: red, shape: cube, error_mm: 0.672, in_container: true}
  - {color: green, shape: cube, error_mm: 0.416, in_container: true}
  max_drop_error_mm: 0.863
  sort_success: true
  cubes:
  - color: red
    final: [0.0139, 0.1533]
    box: red cube
    sorted: true
  - color: blue
    final: [0.0058, -0.2008]
    box: blue cube
    sorted: true
  - color: green
    final: [0.2675, -0.1989]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.2554, -0.0341]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.255, -0.034)']
  unknown_untouched: true
  collisions: []
  wall_s: 114.7
- robot: iiwa14
  seed: 14
  teach_success: true
  frames: 204
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.766, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.61, in_container: true}
  - {color: green, shape: cube, error_mm: 0.578, in_container: true}
  max_drop_error_mm: 0.766
  sort_success: true
  cubes:
  - color: green
    final: [0.2268, 0.209]
    box: green cube
    sorted: true
  - color: blue
    final: [0.3209, 0.2088]
    box: blue cube
    sorted: true
  - color: red
    final: [0.0572, 0.1456]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.2256, -0.0905]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.226, -0.090)']
  unknown_untouched: true
  collisions: []
  wall_s: 120.1
- robot: iiwa14
  seed: 15
  teach_success: true
  frames: 199
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.851, in_container: true}
  - {color: red, shape: cube, error_mm: 0.462, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.079, in_container: true}
  max_drop_error_mm: 0.851
  sort_success: true
  cubes:
  - color: blue
    final: [0.0563, -0.1811]
    box: blue cube
    sorted: true
  - color: green
    final: [0.0443, 0.1607]
    box: green cube
    sorted: true
  - color: red
    final: [0.3828, 0.0546]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.1906, -0.1111]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.191, -0.111)']
  unknown_untouched: true
  collisions: []
  wall_s: 113.0
- robot: iiwa14
  seed: 16
  teach_success: true
  frames: 214
  fps: 10.0
  drops:
  - {color: green, shape: cube, error_mm: 0.597, in_container: true}
  - {color: red, shape: cube, error_mm: 0.619, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.233, in_container: true}
  max_drop_error_mm: 0.619
  sort_success: true
  cubes:
  - color: blue
    final: [0.3824, 0.0586]
    box: blue cube
    sorted: true
  - color: green
    final: [0.0515, 0.0956]
    box: green cube
    sorted: true
  - color: red
    final: [0.0866, 0.2106]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.2661, 0.0017]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.266, 0.002)']
  unknown_untouched: true
  collisions: []
  wall_s: 126.7
- robot: iiwa14
  seed: 17
  teach_success: true
  frames: 213
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.512, in_container: true}
  - {color: green, shape: cube, error_mm: 0.759, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.675, in_container: true}
  max_drop_error_mm: 0.759
  sort_success: true
  cubes:
  - color: green
    final: [0.0072, -0.2381]
    box: green cube
    sorted: true
  - color: blue
    final: [0.3915, 0.0605]
    box: blue cube
    sorted: true
  - color: red
    final: [0.192, 0.2315]
    box: red cube
    sorted: true
  - color: yellow
    final: [0.2473, -0.0899]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.247, -0.090)']
  unknown_untouched: true
  collisions: []
  wall_s: 122.2
- robot: iiwa14
  seed: 18
  teach_success: true
  frames: 201
  fps: 10.0
  drops:
  - {color: red, shape: cube, error_mm: 0.571, in_container: true}
  - {color: blue, shape: cube, error_mm: 0.647, in_container: true}
  - {color: green, shape: cube, error_mm: 0.303, in_container: true}
  max_drop_error_mm: 0.647
  sort_success: true
  cubes:
  - color: red
    final: [0.0657, 0.1917]
    box: red cube
    sorted: true
  - color: green
    final: [0.2145, 0.2003]
    box: green cube
    sorted: true
  - color: blue
    final: [0.0622, -0.2463]
    box: blue cube
    sorted: true
  - color: yellow
    final: [0.2213, -0.0148]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.221, -0.015)']
  unknown_untouched: true
  collisions: []
  wall_s: 122.6
- robot: iiwa14
  seed: 19
  teach_success: true
  frames: 197
  fps: 10.0
  drops:
  - {color: blue, shape: cube, error_mm: 0.672, in_container: true}
  - {color: red, shape: cube, error_mm: 0.391, in_container: true}
  - {color: green, shape: cube, error_mm: 0.591, in_container: true}
  max_drop_error_mm: 0.672
  sort_success: true
  cubes:
  - color: red
    final: [0.2098, -0.2368]
    box: red cube
    sorted: true
  - color: blue
    final: [0.0375, -0.157]
    box: blue cube
    sorted: true
  - color: green
    final: [0.1633, 0.1995]
    box: green cube
    sorted: true
  - color: yellow
    final: [0.2693, 0.0135]
    box: null
    sorted: false
  unknown: ['yellow cube at (0.269, 0.013)']
  unknown_untouched: true
  collisions: []
  wall_s: 102.6
