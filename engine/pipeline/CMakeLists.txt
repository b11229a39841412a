sgf_add_module(pipeline
    SOURCES
        online_eval.cpp
        pipeline.cpp
        pipeline_params.cpp
        pipeline_runner.cpp
        run_outputs.cpp
        scene_snapshot.cpp
        sequence_run.cpp
        stage_timings.cpp
        training_data.cpp
    PUBLIC_DEPS sgf_core sgf_io sgf_recon sgf_graph sgf_eval sgf_gnn
    PRIVATE_DEPS nlohmann_json::nlohmann_json Threads::Threads)
