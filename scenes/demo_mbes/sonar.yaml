# A multibeam echo sounder surveying the subsea manifold of demo_fls (22 m
# east of the origin on a flat seabed): the vehicle 12 m up, 4 m north of
# it, heading east. The R2Sonic Sonic 2024's 256 beams over 130° of its
# 10°–160° opening, 0.5° × 1° at 400 kHz, 1000 bins over 40 m. Each frame
# carries the water column and a sounding per beam (range, depth, quality):
#   sonarsim view --out mbes.png
# draws the fan, with the manifold standing up from the seabed line. Every
# key is listed in README.md.
scene: ../demo_fls/world.sdf
vehicle_pose: {xyz: [18, 4, 12], rpy_deg: [0, 0, 0]}
listen: tcp://127.0.0.1:4750  # loopback only; elsewhere needs allow_remote: true
sonars:
  - name: mbes
    type: mbes
    preset: r2sonic_2024
    mount: {xyz: [0, 0, 0]}
    swath_deg: 130
    bins: 1000
    min_range: 0
    max_range: 40
    dtype: f32
