# Every landmark found in one image (possibly none). Published for every image, so a consumer
# knows a frame was processed even when nothing was seen.
std_msgs/Header header    # the image's stamp and optical frame
uint32 image_width
uint32 image_height
imav_msgs/Landmark[] landmarks
float64 processing_time_ms
