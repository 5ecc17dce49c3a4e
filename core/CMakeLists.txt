asv_module(core DEPS Eigen3::Eigen yaml-cpp fmt::fmt spdlog::spdlog)
