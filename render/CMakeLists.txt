asv_module(render DEPS asv_core opencv_core opencv_imgproc opencv_imgcodecs PRIVATE_DEPS PkgConfig::OSMESA)
