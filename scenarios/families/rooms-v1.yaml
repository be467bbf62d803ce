# rooms-v1: procedural rooms for training and for the held-out generalisation benchmark.
# A seed gives one world; the splits below are fixed for this version. Train and choose
# between runs on train and validation; the test split is for the final evaluation of a
# recipe only (orchestrator eval generalization). Changing any range below changes the
# worlds: make a new version (rooms-v2) rather than editing this one.
family: rooms-v1
version: 1
description: >
  Rectangle, L, U and T rooms and two rooms joined by a corridor, 6-16 m across, in
  drawn wall and floor colours and light; 0-8 boxes and cylinders clear of the person's
  path; the person walks a loop (turns of 20-170 degrees either way), an eight, a smooth
  curve, an out-and-back path or a Gazebo-style script that turns on the spot, with
  pauses and changes of speed.
splits:
  train: [0, 9999]
  validation: [10000, 10999]
  test: [20000, 20999]
room:
  shapes: [rectangle, l, u, t, rooms]
  size: [6, 16]
  wall_height: 2.5
  wall_brightness: [0.3, 0.95]
  floor_brightness: [0.2, 0.8]
obstacles:
  count: [0, 8]
  size: [0.3, 1.2]
  path_clearance: 0.7
path:
  kinds: [loop, eight, curve, out_and_back, gazebo_script]
  turn_deg: [20, 170]
  speed: [0.45, 0.75]
  pause_probability: 0.3
  pause_s: [1, 3]
  speed_change: [0.7, 1.3]
  wall_clearance: 0.9
appearance:
  person_height: [1.5, 1.9]
  light_intensity: [0.45, 1.25]
  light_elevation_deg: [30, 80]
episodes: 4
feasibility:
  episodes: 10
  min_success: 0.9
  draws: 25
