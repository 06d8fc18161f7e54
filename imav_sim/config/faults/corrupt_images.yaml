# Long: from 10 s of flight, 30 images in a row (1 s of video) come malformed: wrong size, wrong
# encoding or truncated data, in turn.
fault_corrupt_images_at: 10.0  # sim seconds
fault_corrupt_images: 30
