sgf_add_module(core
    SOURCES camera.cpp error.cpp interrupt.cpp log.cpp point_cloud.cpp
    PUBLIC_DEPS Eigen3::Eigen)
