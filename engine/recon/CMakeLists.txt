sgf_add_module(recon
    SOURCES
        frame_geometry.cpp
        frame_segmenter.cpp
        inseg.cpp
        label_propagation.cpp
        surfel_fusion.cpp
        surfel_map.cpp
    PUBLIC_DEPS sgf_core
    PRIVATE_DEPS opencv_core opencv_imgproc)
