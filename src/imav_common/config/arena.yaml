# The IMAV 2016 indoor arena: the one place its numbers live.
#
# World frame: ENU per REP-103, metres. Origin on the floor at the take-off point; +x points from the
# take-off point to the house, +y to the left of a pilot looking at the house, +z up.
# The 2016 rulebook's dimensions are not available to us, so every size below is a plausible choice,
# with its reason beside it. Every consumer (simulator, renderer, detector tests, PnP, mission,
# analysis) reads this file through imav_common::LoadArena; nothing else states a corner.

world_frame: world

ground:
  # Large enough that the camera never sees its edge from any start pose the campaigns use.
  size: [60.0, 60.0]
  centre: [5.0, 0.0]
  colour: [0.42, 0.40, 0.36]      # grey concrete of a drilling platform's deck

sky_colour: [0.62, 0.72, 0.84]

house:
  # An 8 m wide, 3 m high façade (a small single-storey container house, as on the IMAV 2016
  # platform); 6 m deep so the landing zone sits well inside. The façade is the wall at min.x and
  # faces -x, towards the take-off point.
  min: [10.0, -4.0, 0.0]
  max: [16.0, 4.0, 3.0]
  wall_thickness: 0.10             # plywood on studs
  wall_colour: [0.78, 0.76, 0.70]  # light, unsaturated: red and blue frames stand out on it
  interior_colour: [0.10, 0.10, 0.10]

# Entries on the façade. centre_y is the opening's centre along the façade; bottom_z the opening's
# lower edge; width and height are the opening's clear size; the frame is a band of frame_bar width
# painted on the façade around the opening, on the listed sides.
entries:
  door:
    # A standard interior door, 0.9 x 2.0 m, at floor level: the frame has no bottom bar, so its
    # bottom corners are where the side bars meet the floor. Left of the window as seen from outside.
    centre_y: 2.0
    bottom_z: 0.0
    width: 0.9
    height: 2.0
    frame_bar: 0.10
    frame_sides: [left, top, right]
    colour: [0.80, 0.08, 0.08]     # red: the rulebook's door colour
  window:
    # 1.0 x 1.0 m with its sill at 1.0 m: a normal window height, leaving the drone's 0.52 m hull
    # 0.24 m on each side. Its top is level with the door's top.
    centre_y: -1.5
    bottom_z: 1.0
    width: 1.0
    height: 1.0
    frame_bar: 0.10
    frame_sides: [left, top, right, bottom]
    colour: [0.08, 0.20, 0.80]     # blue: the rulebook's window colour

points:
  takeoff: [0.0, 0.0, 0.0]         # 10 m in front of the façade (8-10 m suggested: docs/background/ardrone.md)
  # The camera calibration manoeuvre (imav_mission/config/calibration.yaml, docs/calibration.md):
  # far and near, left and right of the entries, so that their corners cross the whole image.
  calib_far: [2.5, 0.25, 0.0]
  calib_left: [4.0, 3.0, 0.0]
  calib_right: [4.0, -3.0, 0.0]
  calib_near: [6.0, 0.25, 0.0]
  calib_near_right: [6.5, -1.5, 0.0]

landing_zone:
  centre: [12.5, -1.5, 0.0]        # 2.5 m inside, on the window's axis
  radius: 0.75                     # a landing inside this circle counts as "landed inside"
