sgf_add_module(eval
    SOURCES
        gt_scene.cpp
        segment_quality.cpp
    PUBLIC_DEPS sgf_core
    PRIVATE_DEPS sgf_io)
