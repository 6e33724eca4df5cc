# One frame of one camera. One unkeyed topic per camera; the bounded payload
# lets Fast DDS use data-sharing between processes.
MessageHeader header  # stamp_ns = exposure time; frame_id "camera:<CHANNEL>"
string<=32 camera_id
string<=16 encoding  # "jpeg" or "bgr8"
uint32 width_px
uint32 height_px
uint8[<=4320000] data  # bgr8: width*height*3 bytes; jpeg: the file
