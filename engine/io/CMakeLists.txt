sgf_add_module(io
    SOURCES
        frame_source.cpp
        frame_files.cpp
        gravity.cpp
        image_io.cpp
        label_set.cpp
        output_files.cpp
        plot.cpp
        ply.cpp
        text_parse.cpp
        rscan_reader.cpp
        scannet_folder_reader.cpp
        scannet_sens_reader.cpp
        seven_scenes_reader.cpp
        tum_reader.cpp
    PUBLIC_DEPS sgf_core
    PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json ZLIB::ZLIB fmt::fmt)
