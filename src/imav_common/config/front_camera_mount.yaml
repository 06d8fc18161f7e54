# Where the front camera sits on the AR.Drone 2.0 body, as the ardrone_autonomy driver states it:
# 0.21 m ahead of the body origin, optical frame rotated (-90, 0, -90) deg roll-pitch-yaw from the
# body (REP-103: optical z forward, x right, y down). Published as static tf by whoever owns the body.
# Frame names are in imav_common/names.h: base_link -> front_camera_link -> front_camera_optical.
translation: [0.21, 0.0, 0.0]            # metres: camera link origin in base_link
rpy_deg: [0.0, 0.0, 0.0]                 # camera link relative to base_link
optical_rpy_deg: [-90.0, 0.0, -90.0]     # optical frame relative to camera link
