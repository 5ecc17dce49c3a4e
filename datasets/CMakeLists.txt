asv_module(datasets DEPS asv_core opencv_core opencv_imgproc opencv_imgcodecs PRIVATE_DEPS yaml-cpp fmt::fmt)
