// The H.264 round trip of the AR.Drone 2.0's video link (imav_codec: libx264 baseline, one IDR
// every 30 frames, 4000 kbit/s by default) for the generator's still images, in a library of its
// own so that the generator itself links no codec.
//
// A still image alone would be coded as an IDR frame, with the bits of a whole keyframe. On the
// drone most frames are P frames predicted from the previous ones while the camera moves, so the
// picture is coded last in a short clip: `kLeadFrames` copies of it shifted by whole pixels
// towards its place (the camera drifting by 1-3 px a frame, a direction drawn from the seed), then
// the image itself, unshifted. The decoded last frame is returned: its truth is the image's.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "imav_imagery/camera_effects.h"

namespace imav::imagery {

constexpr int kLeadFrames = 4;

// rgb: CV_8UC3, even width and height. Throws imav::codec::CodecError when the codec refuses.
cv::Mat H264StillRoundTrip(const cv::Mat& rgb, uint64_t seed, int bitrate_kbps = 4000);

// The same as a generator callback.
H264RoundTrip MakeH264RoundTrip(int bitrate_kbps = 4000);

}  // namespace imav::imagery
