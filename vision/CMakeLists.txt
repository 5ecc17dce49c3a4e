asv_module(vision DEPS asv_core opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d opencv_calib3d PRIVATE_DEPS Ceres::ceres)
