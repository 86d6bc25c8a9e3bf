# The built-in demo: the FLS experiment of Cerqueira et al. (2017), §5.
# A vehicle 5 m above a flat seabed looks at a subsea manifold 20 m ahead
# with a forward-looking sonar tilted 20° down: 120° × 20°, 256 beams,
# 500 bins, 50 m range. Every key is listed in README.md.
scene: world.sdf
vehicle_pose: {xyz: [0, 0, 5], rpy_deg: [0, 0, 0]}
listen: tcp://127.0.0.1:4750  # loopback only; elsewhere needs allow_remote: true
sonars:
  - name: fls
    type: fls
    mount: {xyz: [0.8, 0, 0.2], rpy_deg: [0, 20, 0]}  # positive pitch = down in FLU
    fov_deg: 120
    aperture_deg: 20
    beams: 256
    bins: 500
    min_range: 0.5
    max_range: 50
    sound_speed: 1500
    frequency: 350000     # Hz; the Cerqueira simulator's FLS example (docs/cerqueira.md)
    max_ping_rate: 15     # Hz; c / 2R allows 15
    dtype: f32
