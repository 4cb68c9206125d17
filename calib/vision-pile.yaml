# calib/vision.yaml with the ROI over the pile container, for the pile (the container fills the iiwa's view)
# produced by: wsort tune-hsv /tmp/x.png --auto --margin 12
# image: simulation capture, scenario ABC, seed 0, neutral light (wsort capture --scenario ABC --seed 0 --lighting neutral)
# ROI from the camera pose in /tmp/x.yaml; hue in degrees (0-360, hmin > hmax wraps through 0), S and V 0-255
version: 1
roi: {x: 0, y: 20, width: 640, height: 440}   # the pile container (it fills the iiwa's view); the pads beside it too thin to count
colors:
  red: {hmin_deg: 347.3, hmax_deg: 12.7, smin: 119, smax: 255, vmin: 41, vmax: 255}
  green: {hmin_deg: 116.67, hmax_deg: 142.08, smin: 114, smax: 255, vmin: 41, vmax: 255}
  blue: {hmin_deg: 216.52, hmax_deg: 241.92, smin: 119, smax: 255, vmin: 41, vmax: 255}
  yellow: {hmin_deg: 38.0, hmax_deg: 62.0, smin: 119, smax: 255, vmin: 41, vmax: 255}   # by hand: rendered hue 50 deg (wsort capture -s ABCY)
cube:
  area_px: 1017.1
  area_ratio: [0.6, 1.45]
  max_aspect: 1.35
  min_solidity: 0.85
  top_face_fraction: 0.85
  corner_fraction: 0.15
morphology: {open_px: 3, close_px: 3}
shapes: [cube, ball, cylinder]   # the cell sorts cubes, balls and cans (data/cell.yaml objects)
