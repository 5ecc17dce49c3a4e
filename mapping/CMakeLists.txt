asv_module(mapping DEPS asv_core PRIVATE_DEPS asv_octomap asv_pcl)
