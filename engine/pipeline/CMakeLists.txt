sgf_add_module(pipeline
    SOURCES
        pipeline.cpp
        pipeline_params.cpp
        run_outputs.cpp
        scene_snapshot.cpp
        sequence_run.cpp
        stage_timings.cpp
        training_data.cpp
    PUBLIC_DEPS sgf_core sgf_io sgf_recon sgf_graph sgf_eval sgf_gnn
    PRIVATE_DEPS nlohmann_json::nlohmann_json)
