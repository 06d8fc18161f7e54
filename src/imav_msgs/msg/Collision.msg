std_msgs/Header header
uint32 count              # collisions so far in this flight
string with               # what was hit: "ground", "wall", "frame", ...
float64 impact_speed      # m/s along the contact normal
bool crashed              # the impact was hard enough to end the flight
