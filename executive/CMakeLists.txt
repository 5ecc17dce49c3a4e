asv_module(executive DEPS asv_planning)
