sgf_add_module(graph
    SOURCES
        edge_descriptor.cpp
        fusion.cpp
        graph_sample.cpp
        instances.cpp
        label_completion.cpp
        neighbour_graph.cpp
        scene_graph.cpp
        segment_properties.cpp
        update_scheduler.cpp
    PUBLIC_DEPS sgf_core sgf_recon sgf_io)
