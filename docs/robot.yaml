# robot.yaml: the robot `labmm run --config robot.yaml` drives (firmware_like/config/robot_config).
# Every key is checked before anything moves: an unknown or missing key, a bad address, a value
# out of range, a transform that is not rigid, or a file/device that does not exist is refused
# with its key path (`robot.arm.host: '300.1.2.3' is not an IPv4 address or host name`), exit 2.
# `labmm run --config robot.yaml --check` prints the resolved configuration and stops; it checks
# the file against this machine (devices, files, CPUs), so run it on the robot PC.
# Relative paths are relative to this file's folder. Poses: 16 numbers, row-major, metres.
robot:
  arm:
    model: ur5e                # ur5e (500 Hz) | ur5 (CB3, 125 Hz)
    host: 192.168.56.101       # the controller (IPv4 or host name)
    port_offset: 0             # added to 29999/30001/30002/30004 and to the PC's 50001-50004;
                               # [0, 15531] so that 50004 + offset is still a port
    pc_host: 192.168.56.1      # this PC as the controller reaches it (the program connects back)
    # listen_host: 0.0.0.0     # the interface the PC's servers bind (default: pc_host; 0.0.0.0
                               # when pc_host is not this PC's own address, e.g. behind NAT)
    # accept_from: any         # the only client address the PC's servers take (default: host)
    headless: true             # upload the program over 30001; false: the URCap fetches it (50002)
    read_timeout_ms: 20        # keepalive of the program's reverse socket [2, 200]
  base:
    backend: socketcan         # socketcan | simulated (the simulated Puma drives, in-process)
    can_interface: can0        # the Ridgeback's drives (Puma protocol), 1-15 characters
  camera:
    backend: v4l2              # v4l2 | recorded
    colour_device: /dev/video0 # v4l2: the colour stream
    depth_device: /dev/video2  # v4l2: the 16-bit depth stream (optional; Z16, or Y16), same
                               # size as the colour and registered to it (docs/camera.md)
    depth_unit_m: 0.001        # metres per depth count (a D4xx's Z16: 1 mm by default); also
                               # the recorded depth PNGs' unit
    max_skew_ms: 16.7          # with depth_device: the largest colour-depth timestamp gap paired
                               # (0.1 to one frame; default half a frame at `fps`)
    depth_registration:        # with depth_device, when the camera does not register the depth
                               # to colour itself (a D4xx over uvcvideo): the depth imager's own
                               # calibration; its frames are reprojected into the colour image.
                               # Figures: `rs-enumerate-devices -c` (Depth intrinsics, and
                               # "Extrinsic from Depth To Color"). Omit for registered depth.
      width_px: 640            # the depth stream's size (asked of the depth device)
      height_px: 480
      intrinsics: {fx_px: 386.0, fy_px: 386.0, cx_px: 321.5, cy_px: 238.9}
      colour_T_depth: [1, 0, 0, 0.0147,   # a depth-frame point in the colour camera's frame
                       0, 1, 0, 0.0001,
                       0, 0, 1, 0.0003,
                       0, 0, 0, 1]
    # recorded_dir: seq/       # recorded: colour_000000.png, depth_000000.png, ... (drivers/camera)
    # loop: false
    fps: 30
    width_px: 640
    height_px: 480
    intrinsics: {fx_px: 615.0, fy_px: 615.0, cx_px: 320.0, cy_px: 240.0}
  gripper:
    backend: modbus            # modbus (Robotiq Hand-E, Modbus RTU) | simulated
    port: /dev/ttyUSB0         # the USB-RS-485 adapter (or the tool-communication pty)
    baud: 115200               # 9600 | 19200 | 38400 | 57600 | 115200
    slave_id: 9                # 1-247; the Hand-E's default is 9
  objects:                     # the planar objects to find; the first is the mission's target
    - name: book
      template: templates/book_cover.png   # the cover as the camera sees it, upright
      width_m: 0.170           # metric size of the template image's full width / height
      height_m: 0.240
  hand_eye:                    # camera optical frame (x right, y down, z forward) in the flange
                               # (at most 0.3 m from it)
    flange_T_camera: [1, 0, 0, 0.0,
                      0, 1, 0, -0.07,
                      0, 0, 1, 0.035,
                      0, 0, 0, 1]
  base_T_arm: [1, 0, 0, 0.28,  # the arm's DH base frame on the Ridgeback's deck (at most 2 m)
               0, 1, 0, 0.0,
               0, 0, 1, 0.42,
               0, 0, 0, 1]
  task_table:
    name: two_core             # the mission's table (ARCHITECTURE.md's rates, two cores)
    cpus: [2, 3]               # CPU of table core 0 (arm, CAN, wheels, gripper) and core 1:
                               # two different CPUs this process may run on (isolcpus=2,3 on
                               # the robot PC keeps them for the executives)
    fifo_priority: 80          # SCHED_FIFO where permitted (1-98)
    lock_memory: true          # mlockall where permitted
  bring_up_timeout_s: 5        # at start each device must answer within this (arm, gripper,
                               # camera, then the base), else exit 1 naming it; 0.1-60 s
  mission:                     # optional; absent keys keep the mission's defaults
    drive_base: true           # drive to the workstation first (false: already there)
    workstation_x_m: 0.30      # workstation pose in the odometry frame (start = origin)
    workstation_y_m: 0.0
    workstation_yaw_rad: 0.0
    observe_target_m: [0.65, 0.0, 0.33]   # table point the observation posture looks at (DH base)
    observe_stand_off_m: 0.45  # camera distance at the observation posture
    stand_off_m: 0.35          # camera distance while following
    timeout_s: 60              # the whole mission
