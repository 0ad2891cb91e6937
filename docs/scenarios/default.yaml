# The embedded default scene, spelled out (drivers::sim::world::Scenario{} holds the same values;
# tests/unit/sim/scenario_file_test.cpp checks that this file loads to an equal Scenario).
# Frames: world = the lab floor, z up, the base starting at its origin. Lengths in metres,
# angles in radians. Any key left out keeps the value below; unknown keys are errors.
name: default
seed: 1            # the noise seed when `labmm sim` is given no --seed
duration_s: 30.0

# The table in front of the robot (planners' lab scene: its front edge 0.50 m ahead of the arm).
table: {x_m: 0.85, y_m: -0.10, size_x_m: 0.70, size_y_m: 1.20, height_m: 0.75, top_thickness_m: 0.04}

# Lab instruments on the table, as boxes (centre, yaw, size).
instruments:
  - {name: balance, x_m: 0.62, y_m: -0.38, z_m: 0.82, yaw_rad: 0.0, size_x_m: 0.22, size_y_m: 0.20, size_z_m: 0.14}
  - {name: hotplate_stirrer, x_m: 0.66, y_m: 0.34, z_m: 0.80, yaw_rad: 0.0, size_x_m: 0.18, size_y_m: 0.18, size_z_m: 0.10}
  - {name: vial_rack, x_m: 0.95, y_m: 0.05, z_m: 0.78, yaw_rad: 0.0, size_x_m: 0.12, size_y_m: 0.30, size_z_m: 0.06}

# The book: cover texture (an opencv-doc photo, cropped to the cover's aspect; also the
# controller's template), size, mass (0.3..1 kg), friction, and its rest pose on the table top.
# Rest pose: the cover's centre; yaw of its x axis. At yaw -pi/2 its height (0.17 m) runs along
# world x and its near long edge overhangs the table's front edge by 6 cm, so the fingers can
# close on its thickness while the table supports it.
object:
  texture: graf1.png
  width_m: 0.24
  height_m: 0.17
  thickness_m: 0.03
  mass_kg: 0.6
  friction: 0.6
  x_m: 0.525
  y_m: -0.10
  yaw_rad: -1.5707963267948966

# The book's scripted path (follow task): offsets from the rest pose at times, blended smoothly;
# it stays at the last one, and the script lets go once the fingers touch the book.
motion:
  waypoints:
    - {t_s: 0.0, dx_m: 0.0, dy_m: 0.15, dyaw_rad: 0.2}
    - {t_s: 2.0, dx_m: 0.0, dy_m: 0.15, dyaw_rad: 0.2}
    - {t_s: 5.0, dx_m: 0.0, dy_m: 0.05, dyaw_rad: -0.1}
    - {t_s: 8.0, dx_m: 0.0, dy_m: 0.0, dyaw_rad: 0.0}

# Flat photos lying on the table (clutter).
distractors:
  - {texture: messi5.jpg, x_m: 0.80, y_m: -0.15, yaw_rad: 0.3, width_m: 0.16, height_m: 0.10}
  - {texture: fruits.jpg, x_m: 0.75, y_m: 0.15, yaw_rad: -0.2, width_m: 0.14, height_m: 0.11}

# A sheet held over the cover's -x side between start_s and end_s (end_s <= start_s: none).
occluder: {start_s: 0.0, end_s: 0.0, fraction: 0.3, height_above_m: 0.06, texture: pic1.png}

# The wrist RGB-D camera (D435-class): intrinsics, rate, mount on the flange (the optical axis
# along the flange's z tilted by tilt_rad towards the tool axis; image x = flange y), colour
# samples per pixel, and the noise models (core/vision's photometric and depth models).
camera:
  fx_px: 615.0
  fy_px: 615.0
  cx_px: 320.0
  cy_px: 240.0
  width_px: 640
  height_px: 480
  fps: 30.0
  mount_x_m: 0.055
  mount_y_m: 0.0
  mount_z_m: 0.03
  tilt_rad: 0.21
  supersample: 1
  blur_sigma_px: 0.6
  gain: 1.0
  bias: 0.0
  vignetting: 0.15
  read_noise_dn: 2.0
  shot_noise_gain: 0.05
  depth_noise: true
  depth_subpixel: 0.08
  depth_dropout: 0.01
  depth_edge_band_px: 1
  depth_scale_bias: 0.0

# The robot at the start: base pose, the arm's mount on the top plate, start joints, power.
robot:
  base_x_m: 0.0
  base_y_m: 0.0
  base_yaw_rad: 0.0
  mount_x_m: 0.0
  mount_y_m: 0.0
  mount_z_m: 0.45
  arm_q_rad: [2.7811, -1.4135, 0.5678, -0.9220, -1.4972, -1.9240]
  arm_powered: true
  gripper_opening_m: 0.05

# kinematic (stand-in bodies) or bullet; the lock-step sub-step; solver iterations.
physics: {engine: bullet, dt_s: 0.001, solver_iterations: 50, gravity_mps2: 9.81}

# What a campaign's trial draws (sample_trial): offsets, scales and ranges, each [min, max].
randomization:
  object_dx_m: [-0.02, 0.02]
  object_dy_m: [-0.10, 0.10]
  object_dyaw_rad: [-0.35, 0.35]
  mass_kg: [0.3, 1.0]
  friction: [0.4, 0.8]
  motion_scale: [0.5, 1.5]
  motion_time_scale: [0.8, 1.5]
  gain: [0.7, 1.3]
  bias: [-20.0, 20.0]
  blur_sigma_px: [0.3, 1.2]
  read_noise_dn: [1.0, 4.0]
  depth_dropout: [0.0, 0.03]
  max_distractors: 3
  occlusion_probability: 0.25
  occlusion_fraction: [0.1, 0.3]
