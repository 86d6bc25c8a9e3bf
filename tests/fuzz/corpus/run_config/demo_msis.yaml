# The MSIS experiment of Cerqueira et al. (2017), §IV: a vehicle inside a
# grid of posts (README.md here), its mechanical scanning sonar turning a
# full circle: a 3° × 35° beam, 500 bins, a 1.8° motor step, 200 pings a
# turn. Every key is listed in the top-level README.md.
scene: world.sdf
vehicle_pose: {xyz: [0, 0, 2.7], rpy_deg: [0, 0, 0]}
listen: tcp://127.0.0.1:4750  # loopback only; elsewhere needs allow_remote: true
sonars:
  - name: msis
    type: msis
    mount: {xyz: [0, 0, 0.3]}  # on top: the head 3 m above the seabed
    beam_width_deg: 3
    aperture_deg: 35
    bins: 500
    min_range: 0.5
    max_range: 50
    sound_speed: 1500
    frequency: 300000       # Hz; orogen's default (docs/cerqueira.md §5)
    step_deg: 1.8
    mode: continuous        # or sector: sector_start_deg → sector_stop_deg and back
    sector_start_deg: -180  # ping 0 looks astern
    sector_stop_deg: 180
    motor_step_time: 0      # s a step; the paper models none
    max_ping_rate: 15       # Hz; c / 2R allows 15
    dtype: f32
