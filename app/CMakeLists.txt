add_executable(sgfusion
    main.cpp
    bench_command.cpp
    eval_command.cpp
    export_batch.cpp
    export_command.cpp
    frame_log.cpp
    run_command.cpp
    info_command.cpp
    snapshot_command.cpp
    source_options.cpp
    synth_command.cpp
    train_command.cpp
    view_command.cpp)
target_include_directories(sgfusion PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sgfusion PRIVATE sgf_core sgf_eval sgf_export sgf_gnn sgf_graph sgf_io sgf_pipeline sgf_render sgf_synth sgf_ui
    CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
sgf_warnings(sgfusion)
target_compile_definitions(sgfusion PRIVATE SGF_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
