asv_module(planning DEPS asv_mapping PRIVATE_DEPS asv_ompl)
