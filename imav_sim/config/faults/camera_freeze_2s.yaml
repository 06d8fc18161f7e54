# Long: no frame for 2 s from 10 s of flight (the approach).
fault_camera_freeze_at: 10.0  # sim seconds
fault_camera_freeze_s: 2.0    # seconds
