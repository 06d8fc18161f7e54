# imav_detector/Detector's private parameters, every one with its default (DetectorOptions,
# detector_options.h; options_and_quad_test.cc checks that this file and the code agree).
# Lengths and areas in pixels are for an image 640 wide and scale with the width (x2 at 1280x720).
# Colour thresholds are fractions of a pixel's brightest channel (one value from dim to bright).

# Coarse search on the image binned by this factor; 0: width / 320 (2 at 640x360, 4 at 1280x720).
coarse_scale: 0

# Colour filter on the coarse image: red when R is the brightest channel and the hue is within
# red_max_hue_deg of pure red; blue when B is brightest and the hue lies in [blue_min, blue_max].
red_max_hue_deg: 25.0
blue_min_hue_deg: 190.0
blue_max_hue_deg: 255.0
# Chroma (max - min) / max: at least min_chroma_seed for a blob's seeds, min_chroma_grow for the
# pixels joined to them (hysteresis: blurred thin bars are paler than their paint).
min_chroma_seed: 0.40
min_chroma_grow: 0.26
# ... or, over 3 x 3 coarse pixels, at least min_chroma_local and local_chroma_margin above the
# mean chroma of a local_window_px wide neighbourhood.
min_chroma_local: 0.14
local_chroma_margin: 0.05
local_window_px: 30.0
min_value: 20.0          # grey levels: darker pixels have no colour
min_span: 12.0           # grey levels: a smaller max - min is noise
min_blob_area_px: 80.0   # coloured area of a candidate

# Frame structure: a coloured band around an opening of another colour.
max_band_fill: 0.75        # colour area / outer quadrilateral area (a filled rectangle is ~1)
max_centre_fill: 0.12      # colour fraction of the quadrilateral's central half
poly_epsilon_ratio: 0.04   # approxPolyDP tolerance, fraction of the outline's perimeter
min_corner_angle_deg: 45.0
max_corner_angle_deg: 135.0
max_aspect: 10.0           # longest / shortest side

# Subpixel edges on linear intensity (the tone curve undone).
gamma: 2.2                 # the camera's tone curve; 1.0 for imav_sim's linear pixels
max_samples_per_side: 48
profile_radius_px: 8.0     # each edge profile reaches this far either side of the expected edge
min_edge_contrast: 0.03    # linear-intensity step that counts as an edge ...
edge_contrast_ratio: 0.4   # ... and at least this fraction of the frame's own contrast
max_line_residual_px: 1.0  # edge points farther from their side's line are dropped
min_side_support: 0.5      # a side's inliers must span this fraction of it
corner_support_px: 10.0    # a corner is valid when both its sides have edge points this near it
border_margin_px: 2.0      # blobs this close to the border are cut by it (partial)

# Corner sigma^2 = (line fit)^2 + (corner_sigma_floor_px + corner_sigma_blur_ratio * blur)^2.
edge_point_sigma_px: 0.05     # floor of the edge points' scatter about their line
corner_sigma_floor_px: 0.08
corner_sigma_blur_ratio: 0.15

# Partial frames (cut by the border or hidden in part): their visible corners, flagged valid.
report_partial: true
min_partial_side_bars: 2.5    # an outer side must be this many bar widths long
