# Calibration of one undistorted pinhole camera.
string<=32 camera_id  # nuScenes channel, e.g. "CAM_FRONT"
uint32 width_px
uint32 height_px
float64 fx_px
float64 fy_px
float64 cx_px
float64 cy_px
Pose sensor_to_ego  # camera frame (x right, y down, z forward) in the ego frame
