# Every configured PnP method run on the same detections of one image.
std_msgs/Header header     # the image's stamp; frame_id world
imav_msgs/PnpEstimate[] estimates
