# Keypoint matchers on OpenCV: asift, sift, orb, akaze. One shared pipeline
# (mask, detection, ratio-test matching, depth lifting, rigid RANSAC) and one
# small class per detector.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d calib3d flann)

aom_add_plugin(aom_opencv_features
  SOURCES
    keypoint_detection.cpp
    feature_cache.cpp
    descriptor_matching.cpp
    rigid_ransac.cpp
    opencv_matcher.cpp
    plugins.cpp
  LINK_LIBRARIES opencv_core opencv_imgproc opencv_features2d opencv_flann)
