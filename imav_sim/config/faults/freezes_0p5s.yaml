# Transient: video freezes of 0.1-0.5 s, one every 5 s on average (through the whole flight).
freeze_rate: 0.2  # per second
freeze_min: 0.1   # seconds
freeze_max: 0.5   # seconds
