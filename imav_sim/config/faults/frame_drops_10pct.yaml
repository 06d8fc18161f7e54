# Transient: 10 % of the encoded video packets are lost on the link (through the whole flight).
frame_drop_rate: 0.10
