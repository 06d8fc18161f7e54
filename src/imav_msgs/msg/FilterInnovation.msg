# One measurement update of the EKF: its innovation, its size against its own covariance, and
# whether the chi-square gate let it in. Published on ekf/innovations for every update.
std_msgs/Header header        # the measurement's stamp; frame_id world
string input                  # "pose", "altitude" or "velocity"
float64[] innovation          # measured - predicted on the fused axes: pose x y z (m) then rotation
                              # about world X Y Z (rad); altitude range (m); velocity body x y z (m/s)
float64[] innovation_sigma    # square roots of the innovation covariance's diagonal, same axes
float64 nis                   # normalised innovation squared, r^T S^-1 r
uint32 dof
float64 gate                  # the chi-square threshold it was held against
bool accepted
