# One frame (door or window) seen in one image: its four outer corners, ordered top-left,
# top-right, bottom-right, bottom-left as the camera sees them.
string DOOR=door
string WINDOW=window

string id
float64 score                  # 0..1, how well colour and shape agree
bool[4] corner_valid           # false: the corner is not trustworthy (outside the image, occluded)
float64[8] corners_raw         # u0 v0 u1 v1 u2 v2 u3 v3: pixels of the image as received
float64[8] corners_undistorted # the same corners with the lens distortion removed, pixels of the same K
float64[4] sigma_px            # one-sigma uncertainty of each corner, pixels
