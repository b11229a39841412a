sgf_add_module(eval
    SOURCES
        gt_scene.cpp
        graph_labels.cpp
        graph_metrics.cpp
        segment_quality.cpp
    PUBLIC_DEPS sgf_core sgf_graph sgf_gnn
    PRIVATE_DEPS sgf_io nlohmann_json::nlohmann_json)
