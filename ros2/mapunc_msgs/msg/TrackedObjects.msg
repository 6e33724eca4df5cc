MessageHeader header  # frame_id "global"
TrackedObject[<=1024] objects
