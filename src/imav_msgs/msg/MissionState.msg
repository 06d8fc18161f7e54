std_msgs/Header header
string state              # the state machine's current state
string behaviour          # the mission step being executed
string entry              # "window", "door" or ""
string last_decision      # the latest safety or planning decision, in words
geometry_msgs/Point target   # in world
