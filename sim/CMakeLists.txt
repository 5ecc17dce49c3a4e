asv_module(sim DEPS asv_core)
