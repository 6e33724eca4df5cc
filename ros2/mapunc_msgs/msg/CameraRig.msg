# All cameras of the rig at once, so a late joiner gets the whole rig from one
# transient-local sample.
MessageHeader header  # frame_id "ego"
CameraCalibration[<=12] cameras
