# The default lab scene (the same as planners::collision::default_lab_scene()).
# Frame: the arm's DH base, on the Ridgeback's top plate 0.45 m above the floor, so the 0.75 m
# table top is at z = 0.30. Boxes: centre + full size (metres), optional rpy (rad).
# Frustums (flasks, bottles): base centre, radii, height, as a convex triangle mesh.
name: lab
frame: dh_base
objects:
  - {name: floor, type: box, center: [0.0, 0.0, -0.47], size: [4.0, 4.0, 0.04]}
  - {name: ridgeback, type: box, center: [0.0, 0.0, -0.23], size: [0.96, 0.79, 0.44]}
  # Table in front of the robot (+x), 0.75 m high.
  - {name: table_top, type: box, center: [0.85, -0.10, 0.28], size: [0.70, 1.20, 0.04]}
  - {name: table_leg, type: box, center: [0.53, -0.67, -0.095], size: [0.05, 0.05, 0.71]}
  - {name: table_leg, type: box, center: [0.53, 0.47, -0.095], size: [0.05, 0.05, 0.71]}
  - {name: table_leg, type: box, center: [1.17, -0.67, -0.095], size: [0.05, 0.05, 0.71]}
  - {name: table_leg, type: box, center: [1.17, 0.47, -0.095], size: [0.05, 0.05, 0.71]}
  # Shelf on the robot's left (+y), two compartments open towards the robot.
  - {name: shelf_bottom, type: box, center: [0.20, 0.70, -0.02], size: [0.60, 0.36, 0.04]}
  - {name: shelf_middle, type: box, center: [0.20, 0.70, 0.36], size: [0.60, 0.36, 0.03]}
  - {name: shelf_top, type: box, center: [0.20, 0.70, 0.74], size: [0.60, 0.36, 0.03]}
  - {name: shelf_back, type: box, center: [0.20, 0.895, 0.36], size: [0.60, 0.03, 0.80]}
  - {name: shelf_side_left, type: box, center: [-0.115, 0.70, 0.36], size: [0.03, 0.36, 0.80]}
  - {name: shelf_side_right, type: box, center: [0.515, 0.70, 0.36], size: [0.03, 0.36, 0.80]}
  # Instruments on the table.
  - {name: balance, type: box, center: [0.62, -0.38, 0.37], size: [0.22, 0.20, 0.14]}
  - {name: hotplate_stirrer, type: box, center: [0.66, 0.34, 0.35], size: [0.18, 0.18, 0.10]}
  - {name: vial_rack, type: box, center: [0.95, 0.05, 0.33], size: [0.12, 0.30, 0.06]}
  - {name: flask, type: frustum, base: [0.90, -0.25, 0.30], bottom_radius: 0.07, top_radius: 0.02, height: 0.22, segments: 12}
