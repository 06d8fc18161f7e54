# A broken arena for the bad-input rostest: the house has no max and the door no width.
world_frame: world
ground: {size: [60.0, 60.0], centre: [5.0, 0.0], colour: [0.4, 0.4, 0.4]}
house:
  min: [10.0, -4.0, 0.0]
entries:
  door: {centre_y: 2.0, bottom_z: 0.0}
