# Long: no navdata, IMU or altitude for 1 s from 10 s of flight (the approach).
fault_navdata_dropout_at: 10.0  # sim seconds
fault_navdata_dropout_s: 1.0    # seconds
